#include "graph/GraphPlayerView.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <QVBoxLayout>

#include "graph/MotionGraphColours.h"
#include "runtime/OpenGlProbe.h"
#include "segue/render/CaptureScene.h"
#include "segue/render/ColorMap.h"
#include "segue/render/ScenePolyData.h"

#include <cmath>

namespace segue::app {

namespace {

constexpr std::size_t kMaxGhosts = 9;  // number keys 1-9

vtkSmartPointer<vtkActor> makeSkeletonActor(double pointSize, double lineWidth) {
  vtkSmartPointer<vtkActor> actor = render::makeDirectColourActor();
  vtkProperty* property = actor->GetProperty();
  property->SetRenderPointsAsSpheres(true);
  property->SetPointSize(static_cast<float>(pointSize));
  property->SetRenderLinesAsTubes(true);
  property->SetLineWidth(static_cast<float>(lineWidth));
  return actor;
}

render::Rgb rgbOf(const QColor& colour) {
  return {static_cast<std::uint8_t>(colour.red()), static_cast<std::uint8_t>(colour.green()),
          static_cast<std::uint8_t>(colour.blue())};
}

bool validFrame(const std::shared_ptr<const SkeletonTrack>& track, std::int64_t frame) {
  return track && frame >= 0 && frame < track->frameCount();
}

}  // namespace

GraphPlayerView::GraphPlayerView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  vtkWidget_ = makeLiveSceneWidget(this, *window_, *renderer_, QSize(100, 52));
  vtkWidget_->setFocusPolicy(Qt::NoFocus);  // keys belong to the panel (play, pick)
  cloud_ = render::makeCloudActor(3.0F);
  renderer_->AddActor(cloud_);
  pose_ = makeSkeletonActor(10.0, 4.0);
  renderer_->AddActor(pose_);
  for (std::size_t k = 0; k < kMaxGhosts; ++k) {
    auto ghost = makeSkeletonActor(8.0, 3.0);
    ghost->VisibilityOff();
    renderer_->AddActor(ghost);
    ghostActors_.push_back(ghost);
  }
  layout->addWidget(vtkWidget_);
}

GraphPlayerView::~GraphPlayerView() = default;

void GraphPlayerView::setTracks(std::vector<std::shared_ptr<const SkeletonTrack>> tracks) {
  tracks_ = std::move(tracks);
  ghosts_.clear();
  cameraPlaced_ = false;
  updateActors();
}

void GraphPlayerView::showPose(int clip, std::int64_t frame) {
  showPose(clip, frame, {});
}

void GraphPlayerView::showPose(int clip, std::int64_t frame,
                               std::vector<Eigen::Vector3f> smoothedPose) {
  clip_ = clip;
  frame_ = frame;
  smoothedPose_ = std::move(smoothedPose);
  updateActors();
}

void GraphPlayerView::setClouds(std::vector<PlayerCloudClip> clouds) {
  clouds_ = std::move(clouds);
  cameraColours_ = cameraColoursOf(clouds_);
  updateActors();
}

void GraphPlayerView::setShows(PlayerShows shows) {
  shows_ = shows;
  updateActors();
}

std::int64_t GraphPlayerView::cloudPointCount() const {
  if (!cloud_->GetVisibility()) return 0;
  vtkPolyData* polyData = vtkPolyData::SafeDownCast(cloud_->GetMapper()->GetInputDataObject(0, 0));
  return polyData != nullptr ? polyData->GetNumberOfPoints() : 0;
}

bool GraphPlayerView::gatherCloud() {
  cloudPoints_.clear();
  cloudPosed_ = false;
  if (shows_ == PlayerShows::Skeleton || clip_ < 0 || clip_ >= static_cast<int>(clouds_.size())) {
    return false;
  }
  return frameCloud(clouds_[static_cast<std::size_t>(clip_)], frame_, smoothedPose_, cloudPoints_,
                    &cloudPosed_);
}

void GraphPlayerView::setGhosts(std::vector<GhostPose> ghosts) {
  if (ghosts.size() > kMaxGhosts) ghosts.resize(kMaxGhosts);
  ghosts_ = std::move(ghosts);
  updateActors();
}

double GraphPlayerView::figureViewExtent() const {
  return shownBox_.isEmpty() ? 0.0 : render::viewExtent(*renderer_, shownBox_);
}

std::int64_t GraphPlayerView::poseJointCount() const {
  vtkPolyData* polyData = vtkPolyData::SafeDownCast(pose_->GetMapper()->GetInputDataObject(0, 0));
  return polyData != nullptr ? polyData->GetNumberOfPoints() : 0;
}

void GraphPlayerView::updateActors() {
  auto input = [](vtkActor* actor, vtkSmartPointer<vtkPolyData> polyData) {
    vtkPolyDataMapper::SafeDownCast(actor->GetMapper())->SetInputData(polyData);
  };
  const std::shared_ptr<const SkeletonTrack> track =
      clip_ >= 0 && clip_ < static_cast<int>(tracks_.size())
          ? tracks_[static_cast<std::size_t>(clip_)]
          : nullptr;
  const bool hasPose = validFrame(track, frame_);
  const bool smoothed =
      hasPose && smoothedPose_.size() == static_cast<std::size_t>(track->jointCount());
  if (hasPose) {
    input(pose_,
          render::makeSkeletonPolyData(
              smoothed ? std::span<const Eigen::Vector3f>(smoothedPose_) : track->positions(frame_),
              track->states(frame_), track->jointSet(), rgbOf(graphColours::current())));
  } else {
    input(pose_, vtkNew<vtkPolyData>());
  }
  cloudInCameraColour_ = false;
  if (hasPose && gatherCloud()) {
    std::vector<render::Rgb> colours;
    if (shows_ == PlayerShows::CloudCamera && cameraColours_) {
      colours = frameCameraColours(clouds_, clip_, frame_, *cameraColours_);
      cloudInCameraColour_ = !colours.empty() && colours.size() == cloudPoints_.size();
      if (!cloudInCameraColour_) colours.clear();
    }
    if (colours.empty() && shows_ == PlayerShows::CloudBones) {
      const auto influences = clouds_[static_cast<std::size_t>(clip_)].binding->influences(frame_);
      colours.reserve(cloudPoints_.size());
      for (const PointInfluence& influence : influences) {
        if (influence.dropped()) continue;
        const render::Rgb a = render::categoricalColour(influence.bones[0]);
        const render::Rgb b = render::categoricalColour(influence.bones[1]);
        const float w = influence.weight(1);
        const auto mix = [w](std::uint8_t x, std::uint8_t y) {
          return static_cast<std::uint8_t>(std::lround((1.0F - w) * x + w * y));
        };
        colours.push_back({mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)});
      }
    } else if (colours.empty()) {
      colours = render::colourByDepth(cloudPoints_, render::depthRange(cloudPoints_));
    }
    input(cloud_, render::makeCloudPolyData(cloudPoints_, colours));
    cloud_->VisibilityOn();
    pose_->GetProperty()->SetPointSize(6.0F);
    pose_->GetProperty()->SetLineWidth(2.0F);
  } else {
    cloud_->VisibilityOff();
    pose_->GetProperty()->SetPointSize(10.0F);
    pose_->GetProperty()->SetLineWidth(4.0F);
  }
  for (std::size_t k = 0; k < ghostActors_.size(); ++k) {
    vtkActor* actor = ghostActors_[k];
    const GhostPose* ghost = k < ghosts_.size() ? &ghosts_[k] : nullptr;
    const std::shared_ptr<const SkeletonTrack> ghostTrack =
        ghost != nullptr && ghost->clip >= 0 && ghost->clip < static_cast<int>(tracks_.size())
            ? tracks_[static_cast<std::size_t>(ghost->clip)]
            : nullptr;
    if (!hasPose || !validFrame(ghostTrack, ghost != nullptr ? ghost->frame : -1)) {
      actor->VisibilityOff();
      continue;
    }
    // Root to root: the ghost shows the pose the jump leads to, where the figure stands now.
    const auto joints = ghostTrack->positions(ghost->frame);
    const Eigen::Vector3f offset = track->positions(frame_)[0] - joints[0];
    shifted_.assign(joints.begin(), joints.end());
    if (offset.allFinite()) {
      for (Eigen::Vector3f& joint : shifted_)
        joint += offset;
    }
    input(actor, render::makeSkeletonPolyData(shifted_, ghostTrack->states(ghost->frame),
                                              ghostTrack->jointSet(), rgbOf(ghost->colour)));
    actor->GetProperty()->SetOpacity(ghost->picked ? 0.8 : 0.5);
    actor->VisibilityOn();
  }
  shownBox_.setEmpty();
  if (hasPose) {
    // The figure (and its cloud) as shown: what the camera follows and keeps whole.
    Eigen::AlignedBox3f& shown = shownBox_;
    for (const Eigen::Vector3f& joint :
         smoothed ? std::span<const Eigen::Vector3f>(smoothedPose_) : track->positions(frame_)) {
      if (joint.allFinite()) shown.extend(joint);
    }
    if (cloud_->GetVisibility()) {
      for (const Eigen::Vector3f& point : cloudPoints_)
        shown.extend(point);
    }
    if (!cameraPlaced_) {
      placeCamera();
      follow_.reset();
    }
    if (!shown.isEmpty()) {
      follow_.follow(*renderer_, shown.center());
      shown.min() -= Eigen::Vector3f::Constant(0.1F);  // a margin round the body
      shown.max() += Eigen::Vector3f::Constant(0.1F);
      render::keepInView(*renderer_, shown);
    }
  }
  window_->Render();
}

void GraphPlayerView::placeCamera() {
  // From the sensor (optical frame: +z forward, +y down), a little to the side and above.
  vtkCamera* camera = renderer_->GetActiveCamera();
  camera->SetPosition(0.0, 0.0, 0.0);
  camera->SetFocalPoint(0.0, 0.0, 1.0);
  camera->SetViewUp(0.0, -1.0, 0.0);
  renderer_->ResetCamera();
  camera->Azimuth(-20.0);
  camera->Elevation(-12.0);
  camera->OrthogonalizeViewUp();
  camera->Zoom(0.8);  // room for ghosts that reach further than the current pose
  renderer_->ResetCameraClippingRange();
  cameraPlaced_ = true;
}

}  // namespace segue::app
