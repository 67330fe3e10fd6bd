#pragma once
// The 3D scene of a capture frame: a cloud and one skeleton per track role, each toggled and
// coloured distinctly. The GUI's capture views and the offscreen frame export share it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include <vtkSmartPointer.h>

#include "segue/capture/Capture.h"
#include "segue/render/ColorMap.h"
#include "segue/render/ScenePolyData.h"
#include "segue/util/Status.h"

class vtkActor;
class vtkPolyData;
class vtkRenderer;

namespace segue::render {

class CaptureScene {
 public:
  // Adds its actors to `renderer` (which it keeps alive); the caller renders. With an
  // `overlay` renderer (a higher layer of the same window sharing the camera) skeletons are
  // drawn over the cloud, so joints inside or behind the body stay visible.
  explicit CaptureScene(vtkRenderer* renderer, vtkRenderer* overlay = nullptr);
  ~CaptureScene();
  CaptureScene(const CaptureScene&) = delete;
  CaptureScene& operator=(const CaptureScene&) = delete;

  void setCloud(std::span<const Eigen::Vector3f> points, std::span<const Rgb> colours);
  void clearCloud();
  void setSkeleton(TrackRole role, std::span<const Eigen::Vector3f> joints,
                   std::span<const TrackingState> states, const JointSet& set);
  void clearSkeleton(TrackRole role);

  void setCloudVisible(bool visible);
  void setSkeletonVisible(TrackRole role, bool visible);
  bool cloudVisible() const;
  bool skeletonVisible(TrackRole role) const;
  void setPointSize(float pixels);

  // Points currently shown (cloud) and joints of a skeleton layer (0 when cleared).
  std::int64_t cloudPointCount() const;
  std::int64_t skeletonJointCount(TrackRole role) const;

  // The polydata shown (never null; empty when cleared), for inspection and export.
  vtkPolyData* cloudData() const;
  vtkPolyData* skeletonData(TrackRole role) const;

  // Looks along the optical axis (+z) with +y down, framing everything shown.
  void resetCamera();
  // The same direction, framing `focus` (the person) instead; nothing shown is clipped.
  void resetCameraOn(const Eigen::AlignedBox3f& focus);

  static constexpr std::size_t kRoles = kTrackRoles.size();  // one skeleton per TrackRole

 private:
  void placeCamera(const Eigen::AlignedBox3f* focus);

  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkRenderer> overlay_;  // == renderer_ without an overlay
  vtkSmartPointer<vtkActor> cloud_;
  std::array<vtkSmartPointer<vtkActor>, kRoles> skeletons_;
};

struct FrameRenderOptions {
  int width = 800;
  int height = 600;
  CloudColouring colouring = CloudColouring::Depth;
  std::optional<ValueRange> depthRange;  // default: the frame's own range
  float maxDistance = 0.2F;              // metres, for DistanceToSkeleton
  int stride = 1;                        // keep every stride-th depth pixel
  bool showCloud = true;
  bool skeletonsOnTop = true;  // drawn over the cloud (see CaptureScene)
  std::array<bool, kTrackRoles.size()> showTrack = {true, true, true, true, true};  // by TrackRole
  Status validate() const;
};

// Puts `overlay` on layer 1 of `renderer`'s window, sharing its camera, for CaptureScene.
void attachOverlay(vtkRenderer& renderer, vtkRenderer& overlay);

// The dark gradient every 3D view of Segue is drawn on (capture views, previews, exports).
void applySceneBackground(vtkRenderer& renderer);

// Renders frame `frame` of `capture` offscreen to a PNG: its cloud (when it has depth) and the
// skeleton of each track role present. Needs an X display (see checkDisplayAvailable()).
Status writeCaptureFramePng(const Capture& capture, std::int64_t frame,
                            const FrameRenderOptions& options, const std::filesystem::path& path);

}  // namespace segue::render
