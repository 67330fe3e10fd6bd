#include "segue/render/CaptureScene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <cassert>

#include <algorithm>

#include "WindowPng.h"
#include "segue/capture/DepthFrame.h"
#include "segue/render/Figure.h"
#include "segue/render/Palette.h"

namespace segue::render {

namespace {

vtkPolyData* inputOf(vtkActor* actor) {
  return vtkPolyData::SafeDownCast(actor->GetMapper()->GetInputDataObject(0, 0));
}

std::size_t slot(TrackRole role) {
  const auto index = static_cast<std::size_t>(role);
  assert(index < CaptureScene::kRoles);
  return index;
}

}  // namespace

CaptureScene::CaptureScene(vtkRenderer* renderer, vtkRenderer* overlay)
    : renderer_(renderer),
      overlay_(overlay != nullptr ? overlay : renderer),
      cloud_(makeDirectColourActor()) {
  cloud_->GetProperty()->SetPointSize(2.0F);
  renderer_->AddActor(cloud_);
  for (auto& skeleton : skeletons_) {
    skeleton = makeDirectColourActor();
    vtkProperty* property = skeleton->GetProperty();
    property->SetRenderPointsAsSpheres(true);
    property->SetPointSize(12.0F);
    property->SetRenderLinesAsTubes(true);
    property->SetLineWidth(5.0F);
    overlay_->AddActor(skeleton);
  }
}

CaptureScene::~CaptureScene() {
  renderer_->RemoveActor(cloud_);
  for (auto& skeleton : skeletons_)
    renderer_->RemoveActor(skeleton);
}

void CaptureScene::setCloud(std::span<const Eigen::Vector3f> points, std::span<const Rgb> colours) {
  cloud_->GetMapper()->SetInputDataObject(makeCloudPolyData(points, colours));
}

void CaptureScene::clearCloud() {
  cloud_->GetMapper()->SetInputDataObject(vtkNew<vtkPolyData>());
}

void CaptureScene::setSkeleton(TrackRole role, std::span<const Eigen::Vector3f> joints,
                               std::span<const TrackingState> states, const JointSet& set) {
  skeletons_[slot(role)]->GetMapper()->SetInputDataObject(
      makeSkeletonPolyData(joints, states, set, trackColour(role)));
}

void CaptureScene::clearSkeleton(TrackRole role) {
  skeletons_[slot(role)]->GetMapper()->SetInputDataObject(vtkNew<vtkPolyData>());
}

void CaptureScene::setCloudVisible(bool visible) {
  cloud_->SetVisibility(visible);
}
void CaptureScene::setSkeletonVisible(TrackRole role, bool visible) {
  skeletons_[slot(role)]->SetVisibility(visible);
}
bool CaptureScene::cloudVisible() const {
  return cloud_->GetVisibility() != 0;
}
bool CaptureScene::skeletonVisible(TrackRole role) const {
  return skeletons_[slot(role)]->GetVisibility() != 0;
}
void CaptureScene::setPointSize(float pixels) {
  cloud_->GetProperty()->SetPointSize(pixels);
}

std::int64_t CaptureScene::cloudPointCount() const {
  return inputOf(cloud_)->GetNumberOfPoints();
}
std::int64_t CaptureScene::skeletonJointCount(TrackRole role) const {
  return inputOf(skeletons_[slot(role)])->GetNumberOfPoints();
}

vtkPolyData* CaptureScene::cloudData() const {
  return inputOf(cloud_);
}
vtkPolyData* CaptureScene::skeletonData(TrackRole role) const {
  return inputOf(skeletons_[slot(role)]);
}

void CaptureScene::resetCamera() {
  placeCamera(nullptr);
}

void CaptureScene::resetCameraOn(const Eigen::AlignedBox3f& focus) {
  placeCamera(&focus);
}

void CaptureScene::placeCamera(const Eigen::AlignedBox3f* focus) {
  // The optical frame: the camera sits at the sensor looking down +z with +y pointing down.
  vtkCamera* camera = renderer_->GetActiveCamera();
  camera->SetPosition(0.0, 0.0, 0.0);
  camera->SetFocalPoint(0.0, 0.0, 1.0);
  camera->SetViewUp(0.0, -1.0, 0.0);
  // Frame the cloud and the skeletons together (they may live in different renderers).
  double bounds[6];
  renderer_->ComputeVisiblePropBounds(bounds);
  if (overlay_ != renderer_) {
    double more[6];
    overlay_->ComputeVisiblePropBounds(more);
    if (more[0] <= more[1]) {
      if (bounds[0] > bounds[1]) std::copy(more, more + 6, bounds);
      for (int k = 0; k < 3; ++k) {
        bounds[2 * k] = std::min(bounds[2 * k], more[2 * k]);
        bounds[2 * k + 1] = std::max(bounds[2 * k + 1], more[2 * k + 1]);
      }
    }
  }
  if (focus != nullptr && !focus->isEmpty()) {
    double framed[6];
    for (int k = 0; k < 3; ++k) {
      framed[2 * k] = focus->min()[k];
      framed[2 * k + 1] = focus->max()[k];
    }
    renderer_->ResetCamera(framed);
  } else if (bounds[0] <= bounds[1]) {
    renderer_->ResetCamera(bounds);
  }
  renderer_->ResetCameraClippingRange(bounds);  // whatever is framed, nothing shown is clipped
}

void attachOverlay(vtkRenderer& renderer, vtkRenderer& overlay) {
  vtkRenderWindow* window = renderer.GetRenderWindow();
  if (window != nullptr) {
    window->SetNumberOfLayers(std::max(2, window->GetNumberOfLayers()));
    if (!window->HasRenderer(&overlay)) window->AddRenderer(&overlay);
  }
  renderer.SetLayer(0);
  overlay.SetLayer(1);
  overlay.InteractiveOff();  // the cloud renderer takes the mouse and moves the shared camera
  overlay.SetActiveCamera(renderer.GetActiveCamera());
}

void applySceneBackground(vtkRenderer& renderer) {
  renderer.SetBackground(0.08, 0.08, 0.1);
  renderer.GradientBackgroundOn();
  renderer.SetBackground2(0.2, 0.21, 0.25);
}

Status FrameRenderOptions::validate() const {
  if (width < 16 || height < 16 || width > 16384 || height > 16384) {
    return Status(StatusCode::InvalidArgument, "frame image size " + std::to_string(width) + "x" +
                                                   std::to_string(height) +
                                                   " is outside 16..16384 pixels");
  }
  if (stride < 1) return Status(StatusCode::InvalidArgument, "stride must be at least 1");
  if (!(maxDistance > 0.0F)) {
    return Status(StatusCode::InvalidArgument, "maxDistance must be positive");
  }
  return Status::ok();
}

Status writeCaptureFramePng(const Capture& capture, std::int64_t frame,
                            const FrameRenderOptions& options, const std::filesystem::path& path) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (frame < 0 || frame >= capture.frameCount()) {
    return Status(StatusCode::InvalidArgument,
                  "frame " + std::to_string(frame) + " is outside 0.." +
                      std::to_string(capture.frameCount() - 1) + " of " + capture.name(),
                  {.frame = frame});
  }
  SEGUE_RETURN_IF_ERROR(checkDisplayAvailable());

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(options.width, options.height);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.08, 0.08, 0.1);
  window->AddRenderer(renderer);
  vtkNew<vtkRenderer> overlay;
  if (options.skeletonsOnTop) attachOverlay(*renderer, *overlay);
  CaptureScene scene(renderer, options.skeletonsOnTop ? overlay.Get() : nullptr);
  for (const SkeletonTrack& track : capture.tracks()) {
    if (frame >= track.frameCount() || scene.skeletonJointCount(track.role()) > 0) continue;
    scene.setSkeleton(track.role(), track.positions(frame), track.states(frame), track.jointSet());
    scene.setSkeletonVisible(track.role(), options.showTrack[slot(track.role())]);
  }
  if (capture.hasDepth() && options.showCloud) {
    auto depth = capture.depthFrame(frame);
    if (!depth) return depth.status();
    const std::vector<Eigen::Vector3f> points =
        depthToCloud(**depth, CloudOptions{.stride = options.stride});
    std::vector<Rgb> colours;
    switch (options.colouring) {
      case CloudColouring::Depth:
        colours = colourByDepth(points, options.depthRange.value_or(depthRange(points)));
        break;
      case CloudColouring::DistanceToSkeleton: {
        const SkeletonTrack* skeleton = capture.track(TrackRole::Reestimated);
        if (skeleton == nullptr) skeleton = capture.track(TrackRole::Sensor);
        if (skeleton == nullptr) skeleton = capture.track(TrackRole::GroundTruth);
        if (skeleton == nullptr || frame >= skeleton->frameCount()) {
          return Status(StatusCode::InvalidArgument,
                        "colouring by distance needs a skeleton track at this frame",
                        {.file = capture.name(), .frame = frame});
        }
        colours = colourByDistance(distanceToBones(points, skeleton->positions(frame),
                                                   skeleton->states(frame), skeleton->jointSet()),
                                   options.maxDistance);
        break;
      }
      case CloudColouring::SegmentLabel:
      case CloudColouring::Person:
        // Per-point labels come from segmentation, which a capture does not store.
        return Status(StatusCode::Unsupported,
                      std::string("colouring by ") + toString(options.colouring) +
                          " needs per-point labels from segmentation: use CaptureScene directly");
      case CloudColouring::Uniform:
        colours.assign(points.size(), Rgb{200, 200, 200});
        break;
      case CloudColouring::CameraImage: {
        if (!capture.colourRegisteredToDepth()) {
          return Status(StatusCode::InvalidArgument,
                        "colouring by the camera image needs a colour stream registered to the "
                        "depth",
                        {.file = capture.name(), .frame = frame});
        }
        auto image = capture.colourFrame(frame);
        if (!image) return image.status();
        colours = colourByImage(points, (*depth)->intrinsics(), *image);
        break;
      }
    }
    scene.setCloud(points, colours);
  }
  scene.resetCamera();
  window->Render();
  return detail::writeWindowPng(*window, path);
}

}  // namespace segue::render
