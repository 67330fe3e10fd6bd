#pragma once
// Offscreen export of a skeleton animation (the transition preview, a played trigger script):
// a PNG per frame, or a video. The character is drawn by CharacterScene with the camera fixed
// on the whole animation's bounds. Needs an X display (checkDisplayAvailable()).
//
// Video, by the file's extension: .mp4 is H.264 through FFmpeg's libraries (Debian 12's VTK has
// no FFMPEG writer, so Segue drives libavcodec itself); .ogv is Theora in Ogg through VTK's
// vtkOggTheoraWriter.
// BVH of an animation is core's writeBvh (animation/Bvh.h).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "segue/render/ColorMap.h"
#include "segue/skeleton/JointSet.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

class vtkRenderWindow;

namespace segue::render {

struct AnimationRenderOptions {
  int width = 640;
  int height = 480;
  bool showBody = true;
  bool showSkeleton = true;
  double azimuthDegrees = 25.0;
  Status validate() const;  // 16..8192 pixels; even sizes (video codecs need them)
};

// Frames drawn one at a time into an offscreen window: what a video is written from.
class AnimationFrames {
 public:
  virtual ~AnimationFrames() = default;
  virtual std::int64_t frameCount() const = 0;
  // Draws `frame` (in range) into the offscreen window.
  virtual void draw(std::int64_t frame) = 0;
  virtual vtkRenderWindow* renderWindow() const = 0;
};

// Renders frames of an animation one at a time (a GUI can spread an export over its event
// loop; the functions below loop over every frame).
class AnimationRenderer final : public AnimationFrames {
 public:
  // `positions` holds frames x joints of `set`, in the optical frame (metres).
  static Result<std::unique_ptr<AnimationRenderer>> create(const JointSet& set,
                                                           std::vector<Eigen::Vector3f> positions,
                                                           const AnimationRenderOptions& options);
  ~AnimationRenderer() override;
  AnimationRenderer(const AnimationRenderer&) = delete;
  AnimationRenderer& operator=(const AnimationRenderer&) = delete;

  std::int64_t frameCount() const override { return frames_; }
  // Draws `frame` and writes it as a PNG (atomically).
  Status writeFramePng(std::int64_t frame, const std::filesystem::path& file);
  void draw(std::int64_t frame) override;
  vtkRenderWindow* renderWindow() const override;

 private:
  struct Impl;
  AnimationRenderer() = default;
  std::unique_ptr<Impl> impl_;
  std::int64_t frames_ = 0;
};

// A point-cloud animation (a person's clouds along a walk): each frame's points, from
// `pointsOf`, coloured by `coloursOf` where it gives a colour per point (the camera's), else by
// depth over the z range of the whole animation (so colours keep their meaning), seen by a
// camera framing `low`-`high` that turns `orbitDegrees` about the vertical over the animation,
// starting at the options' azimuth.
class CloudAnimationRenderer final : public AnimationFrames {
 public:
  using PointsOf = std::function<void(std::int64_t frame, std::vector<Eigen::Vector3f>& points)>;
  // False (or fewer colours than points): that frame is coloured by depth.
  using ColoursOf = std::function<bool(std::int64_t frame, std::vector<Rgb>& colours)>;
  static Result<std::unique_ptr<CloudAnimationRenderer>> create(
      std::int64_t frames, PointsOf pointsOf, const Eigen::Vector3f& low,
      const Eigen::Vector3f& high, const AnimationRenderOptions& options, double orbitDegrees,
      ColoursOf coloursOf = {});
  ~CloudAnimationRenderer() override;
  CloudAnimationRenderer(const CloudAnimationRenderer&) = delete;
  CloudAnimationRenderer& operator=(const CloudAnimationRenderer&) = delete;

  std::int64_t frameCount() const override { return frames_; }
  void draw(std::int64_t frame) override;
  vtkRenderWindow* renderWindow() const override;

 private:
  struct Impl;
  CloudAnimationRenderer() = default;
  std::unique_ptr<Impl> impl_;
  std::int64_t frames_ = 0;
};

// A video (.mp4: H.264, .ogv: Theora) written frame by frame from animation frames (which must
// outlive it). Written beside `file` and renamed over it by finish(); abandoned (destroyed
// before finish()) it leaves nothing.
class AnimationVideoWriter {
 public:
  static Result<std::unique_ptr<AnimationVideoWriter>> open(AnimationFrames& frames,
                                                            const std::filesystem::path& file,
                                                            double fps);
  ~AnimationVideoWriter();
  AnimationVideoWriter(const AnimationVideoWriter&) = delete;
  AnimationVideoWriter& operator=(const AnimationVideoWriter&) = delete;

  Status writeFrame(std::int64_t frame);
  Status finish();

 private:
  struct Impl;
  AnimationVideoWriter() = default;
  std::unique_ptr<Impl> impl_;
};

// Draws `frame` of `frames` and writes the window as a PNG (atomically).
Status writeAnimationFramePng(AnimationFrames& frames, std::int64_t frame,
                              const std::filesystem::path& file);

// folder / "<prefix>_00042.png": the name of frame 42 of a sequence.
std::filesystem::path sequenceFramePath(const std::filesystem::path& folder,
                                        const std::string& prefix, std::int64_t frame);

// Writes every frame as folder/<prefix>_NNNNN.png (the folder is created). Cancellable through
// `progress`; a failure names the frame.
Status writeAnimationPngSequence(const JointSet& set, std::vector<Eigen::Vector3f> positions,
                                 const AnimationRenderOptions& options,
                                 const std::filesystem::path& folder,
                                 const std::string& prefix = "frame",
                                 const ProgressReporter& progress = {});

// Writes the animation as a video (.mp4 or .ogv, by the extension) at `fps`.
Status writeAnimationVideo(const JointSet& set, std::vector<Eigen::Vector3f> positions, double fps,
                           const AnimationRenderOptions& options, const std::filesystem::path& file,
                           const ProgressReporter& progress = {});

}  // namespace segue::render
