#include "segue/render/AnimationExport.h"
#include "segue/util/AtomicFile.h"

#include <vtkActor.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOggTheoraWriter.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "Mp4Encoder.h"
#include "WindowPng.h"
#include "segue/render/CaptureScene.h"
#include "segue/render/CharacterScene.h"
#include "segue/render/Figure.h"
#include "segue/render/ScenePolyData.h"

namespace segue::render {

struct AnimationRenderer::Impl {
  const JointSet set;
  const std::vector<Eigen::Vector3f> positions;
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderer> overlay;
  std::unique_ptr<CharacterScene> scene;

  Impl(const JointSet& joints, std::vector<Eigen::Vector3f> frames)
      : set(joints), positions(std::move(frames)) {}

  void draw(std::int64_t frame) {
    const auto n = static_cast<std::size_t>(set.size());
    scene->setPose(
        std::span<const Eigen::Vector3f>(positions.data() + static_cast<std::size_t>(frame) * n, n),
        set);
    window->Render();
  }
};

Status AnimationRenderOptions::validate() const {
  if (width < 16 || height < 16 || width > 8192 || height > 8192 || width % 2 != 0 ||
      height % 2 != 0) {
    return Status(StatusCode::InvalidArgument, "animation image size " + std::to_string(width) +
                                                   "x" + std::to_string(height) +
                                                   " must be even and within 16..8192 pixels");
  }
  if (!std::isfinite(azimuthDegrees)) {
    return Status(StatusCode::InvalidArgument, "camera azimuth must be finite");
  }
  return Status::ok();
}

Result<std::unique_ptr<AnimationRenderer>> AnimationRenderer::create(
    const JointSet& set, std::vector<Eigen::Vector3f> positions,
    const AnimationRenderOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  const auto n = static_cast<std::size_t>(set.size());
  if (n == 0 || positions.empty() || positions.size() % n != 0) {
    return Status(StatusCode::InvalidArgument, std::to_string(positions.size()) +
                                                   " joint positions are not whole frames of " +
                                                   std::to_string(n) + " joints of " + set.name());
  }
  SEGUE_RETURN_IF_ERROR(checkDisplayAvailable());
  std::unique_ptr<AnimationRenderer> renderer(new AnimationRenderer());
  renderer->frames_ = static_cast<std::int64_t>(positions.size() / n);
  renderer->impl_ = std::make_unique<Impl>(set, std::move(positions));
  Impl& impl = *renderer->impl_;
  impl.window->SetOffScreenRendering(1);
  impl.window->SetSize(options.width, options.height);
  impl.window->AddRenderer(impl.renderer);
  applySceneBackground(*impl.renderer);
  attachOverlay(*impl.renderer, *impl.overlay);
  impl.scene = std::make_unique<CharacterScene>(impl.renderer, impl.overlay);
  impl.scene->setBodyVisible(options.showBody);
  impl.scene->setSkeletonVisible(options.showSkeleton);
  Eigen::Vector3f low;
  Eigen::Vector3f high;
  animationBounds(impl.positions, 0.15F, low, high);
  impl.scene->frame(low, high, options.azimuthDegrees);
  return renderer;
}

AnimationRenderer::~AnimationRenderer() = default;

Status AnimationRenderer::writeFramePng(std::int64_t frame, const std::filesystem::path& file) {
  return writeAnimationFramePng(*this, frame, file);
}

Status writeAnimationFramePng(AnimationFrames& frames, std::int64_t frame,
                              const std::filesystem::path& file) {
  if (frame < 0 || frame >= frames.frameCount()) {
    return Status(StatusCode::InvalidArgument,
                  "frame " + std::to_string(frame) + " is outside 0.." +
                      std::to_string(frames.frameCount() - 1),
                  {.file = file.string(), .frame = frame});
  }
  frames.draw(frame);
  return detail::writeWindowPng(*frames.renderWindow(), file);
}

void AnimationRenderer::draw(std::int64_t frame) {
  impl_->draw(frame);
}

vtkRenderWindow* AnimationRenderer::renderWindow() const {
  return impl_->window;
}

std::filesystem::path sequenceFramePath(const std::filesystem::path& folder,
                                        const std::string& prefix, std::int64_t frame) {
  char number[32];
  std::snprintf(number, sizeof number, "_%05lld.png", static_cast<long long>(frame));
  return folder / (prefix + number);
}

Status writeAnimationPngSequence(const JointSet& set, std::vector<Eigen::Vector3f> positions,
                                 const AnimationRenderOptions& options,
                                 const std::filesystem::path& folder, const std::string& prefix,
                                 const ProgressReporter& progress) {
  auto renderer = AnimationRenderer::create(set, std::move(positions), options);
  if (!renderer) return renderer.status();
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    return Status(StatusCode::IoError, "cannot create the folder: " + error.message(),
                  {.file = folder.string()});
  }
  const std::int64_t frames = (*renderer)->frameCount();
  for (std::int64_t f = 0; f < frames; ++f) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "PNG sequence export cancelled");
    SEGUE_RETURN_IF_ERROR((*renderer)->writeFramePng(f, sequenceFramePath(folder, prefix, f)));
    progress.report(static_cast<double>(f + 1) / static_cast<double>(frames), "PNG frames");
  }
  return Status::ok();
}

struct CloudAnimationRenderer::Impl {
  PointsOf pointsOf;
  ColoursOf coloursOf;
  std::vector<Rgb> colours;
  Eigen::Vector3f low, high;
  ValueRange depth;
  double azimuth = 0.0;
  double orbit = 0.0;
  std::int64_t frames = 0;
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  std::vector<Eigen::Vector3f> points;

  void draw(std::int64_t frame) {
    points.clear();
    pointsOf(frame, points);
    colours.clear();
    if (!coloursOf || !coloursOf(frame, colours) || colours.size() != points.size())
      colours = colourByDepth(points, depth);
    mapper->SetInputData(makeCloudPolyData(points, colours));
    const double share =
        frames > 1 ? static_cast<double>(frame) / static_cast<double>(frames - 1) : 0.0;
    frameCamera(*renderer, low, high, azimuth + orbit * share);
    window->Render();
  }
};

Result<std::unique_ptr<CloudAnimationRenderer>> CloudAnimationRenderer::create(
    std::int64_t frames, PointsOf pointsOf, const Eigen::Vector3f& low, const Eigen::Vector3f& high,
    const AnimationRenderOptions& options, double orbitDegrees, ColoursOf coloursOf) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (frames <= 0 || !pointsOf) {
    return Status(StatusCode::InvalidArgument, "a cloud animation needs frames");
  }
  if (!std::isfinite(orbitDegrees) || std::abs(orbitDegrees) > 3600.0) {
    return Status(StatusCode::InvalidArgument, "camera orbit must be within +-3600 degrees");
  }
  SEGUE_RETURN_IF_ERROR(checkDisplayAvailable());
  std::unique_ptr<CloudAnimationRenderer> renderer(new CloudAnimationRenderer());
  renderer->frames_ = frames;
  renderer->impl_ = std::make_unique<Impl>();
  Impl& impl = *renderer->impl_;
  impl.pointsOf = std::move(pointsOf);
  impl.coloursOf = std::move(coloursOf);
  impl.low = low;
  impl.high = high;
  impl.azimuth = options.azimuthDegrees;
  impl.orbit = orbitDegrees;
  impl.frames = frames;
  const std::vector<Eigen::Vector3f> corners = {low, high};
  impl.depth = depthRange(corners);
  impl.window->SetOffScreenRendering(1);
  impl.window->SetSize(options.width, options.height);
  impl.window->AddRenderer(impl.renderer);
  applySceneBackground(*impl.renderer);
  impl.mapper->SetColorModeToDirectScalars();
  impl.mapper->ScalarVisibilityOn();
  impl.actor->SetMapper(impl.mapper);
  impl.actor->GetProperty()->SetPointSize(
      std::max(2.0F, static_cast<float>(options.height) / 240.0F));
  impl.renderer->AddActor(impl.actor);
  return renderer;
}

CloudAnimationRenderer::~CloudAnimationRenderer() = default;

void CloudAnimationRenderer::draw(std::int64_t frame) {
  impl_->draw(frame);
}

vtkRenderWindow* CloudAnimationRenderer::renderWindow() const {
  return impl_->window;
}

// The container by the file's extension: .mp4 (H.264, FFmpeg's libraries) or .ogv (Theora,
// VTK's writer).
bool isMp4(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".mp4";
}

struct AnimationVideoWriter::Impl {
  AnimationFrames* frames = nullptr;
  std::filesystem::path file;
  std::unique_ptr<AtomicFileWriter> out;  // the video's temporary file and its commit
  vtkNew<vtkWindowToImageFilter> grab;
  vtkNew<vtkOggTheoraWriter> theora;
  std::unique_ptr<Mp4Encoder> mp4;
  bool open = false;

  // Draws `frame` and hands the window's pixels to the encoder.
  Status encode(std::int64_t frame) {
    frames->draw(frame);
    grab->Modified();
    if (!mp4) {
      theora->Write();
      if (theora->GetError() != 0) {
        return Status(StatusCode::IoError, "cannot write the video",
                      {.file = file.string(), .frame = frame});
      }
      return Status::ok();
    }
    grab->Update();
    vtkImageData* image = grab->GetOutput();
    int size[3] = {0, 0, 0};
    image->GetDimensions(size);
    const auto* pixels = static_cast<const std::uint8_t*>(image->GetScalarPointer());
    // VTK's rows run bottom-up; the video's top-down: start at the last row, step backwards.
    const std::ptrdiff_t rowBytes = static_cast<std::ptrdiff_t>(size[0]) * 3;
    Status encoded = mp4->encode(pixels + rowBytes * (size[1] - 1), -rowBytes);
    if (!encoded) encoded.within({.frame = frame});
    return encoded;
  }
};

Result<std::unique_ptr<AnimationVideoWriter>> AnimationVideoWriter::open(
    AnimationFrames& frames, const std::filesystem::path& file, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > 240.0) {
    return Status(StatusCode::InvalidArgument,
                  "video frame rate must be in (0, 240], got " + std::to_string(fps));
  }
  std::unique_ptr<AnimationVideoWriter> video(new AnimationVideoWriter());
  video->impl_ = std::make_unique<Impl>();
  Impl& impl = *video->impl_;
  impl.frames = &frames;
  impl.file = file;
  impl.out = std::make_unique<AtomicFileWriter>(file);
  impl.grab->SetInput(frames.renderWindow());
  impl.grab->SetInputBufferTypeToRGB();
  impl.grab->ReadFrontBufferOff();
  frames.draw(0);
  impl.grab->Update();
  if (isMp4(file)) {
    int* size = frames.renderWindow()->GetSize();
    auto encoder = Mp4Encoder::open(impl.out->temporary(), size[0], size[1], fps, file.string());
    if (!encoder) return encoder.status();
    impl.mp4 = std::move(encoder).value();
  } else {
    impl.theora->SetInputConnection(impl.grab->GetOutputPort());
    impl.theora->SetFileName(impl.out->temporary().c_str());
    impl.theora->SetRate(static_cast<int>(std::lround(fps)));
    impl.theora->SetQuality(2);  // the best of 0..2
    impl.theora->Start();
    if (impl.theora->GetError() != 0) {
      return Status(StatusCode::IoError, "cannot start the video", {.file = file.string()});
    }
  }
  impl.open = true;
  return video;
}

AnimationVideoWriter::~AnimationVideoWriter() {
  if (impl_ && impl_->open && !impl_->mp4) {
    impl_->theora->End();  // the writer's temporary goes with impl_->out
  }
}

Status AnimationVideoWriter::writeFrame(std::int64_t frame) {
  if (!impl_->open) return Status(StatusCode::InvalidArgument, "the video is finished");
  if (frame < 0 || frame >= impl_->frames->frameCount()) {
    return Status(StatusCode::InvalidArgument,
                  "frame " + std::to_string(frame) + " is outside the animation",
                  {.file = impl_->file.string(), .frame = frame});
  }
  return impl_->encode(frame);
}

Status AnimationVideoWriter::finish() {
  if (!impl_->open) return Status(StatusCode::InvalidArgument, "the video is finished");
  impl_->open = false;
  if (impl_->mp4) {
    const Status finished = impl_->mp4->finish();
    impl_->mp4.reset();  // closes the file before it is renamed
    if (!finished) return finished;
  } else {
    impl_->theora->End();
    if (impl_->theora->GetError() != 0) {
      return Status(StatusCode::IoError, "cannot write the video", {.file = impl_->file.string()});
    }
  }
  return impl_->out->commit(false);
}

Status writeAnimationVideo(const JointSet& set, std::vector<Eigen::Vector3f> positions, double fps,
                           const AnimationRenderOptions& options, const std::filesystem::path& file,
                           const ProgressReporter& progress) {
  auto renderer = AnimationRenderer::create(set, std::move(positions), options);
  if (!renderer) return renderer.status();
  auto video = AnimationVideoWriter::open(**renderer, file, fps);
  if (!video) return video.status();
  const std::int64_t count = (*renderer)->frameCount();
  for (std::int64_t f = 0; f < count; ++f) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "video export cancelled");
    SEGUE_RETURN_IF_ERROR((*video)->writeFrame(f));
    progress.report(static_cast<double>(f + 1) / static_cast<double>(count), "video frames");
  }
  return (*video)->finish();
}

}  // namespace segue::render
