#include "segue/render/CameraFollow.h"

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

namespace segue::render {

namespace {
constexpr float kSmallestStep = 0.005F;  // metres: sensor jitter does not shake the view
constexpr double kInside = 0.9;
}  // namespace

double viewExtent(vtkRenderer& renderer, const Eigen::AlignedBox3f& box) {
  double extent = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f p = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner));
    renderer.SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
    renderer.WorldToView();
    double view[3];
    renderer.GetViewPoint(view);
    extent = std::max({extent, std::abs(view[0]), std::abs(view[1])});
  }
  return extent;
}

void CameraFollow::follow(vtkRenderer& renderer, const Eigen::Vector3f& centre) {
  if (!centre.allFinite()) return;
  if (!followed_) {
    followed_ = centre;
    return;
  }
  Eigen::Vector3f step = centre - *followed_;
  step.y() = 0.0F;
  if (step.norm() <= kSmallestStep) return;
  vtkCamera* camera = renderer.GetActiveCamera();
  double position[3], focal[3];
  camera->GetPosition(position);
  camera->GetFocalPoint(focal);
  for (int k = 0; k < 3; ++k) {
    position[k] += step[k];
    focal[k] += step[k];
  }
  camera->SetPosition(position);
  camera->SetFocalPoint(focal);
  renderer.ResetCameraClippingRange();
  followed_ = centre;
}

void keepInView(vtkRenderer& renderer, const Eigen::AlignedBox3f& box) {
  if (box.isEmpty()) return;
  vtkCamera* camera = renderer.GetActiveCamera();
  // Perspective: a zoom scales the view's extent nearly, not exactly; a few rounds settle it.
  bool zoomed = false;
  for (int round = 0; round < 4; ++round) {
    const double extent = viewExtent(renderer, box);
    if (!(extent > kInside) || !std::isfinite(extent)) break;
    camera->Zoom(kInside / extent);
    zoomed = true;
  }
  if (zoomed) renderer.ResetCameraClippingRange();
}

}  // namespace segue::render
