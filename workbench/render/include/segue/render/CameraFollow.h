#pragma once
// Keeps a moving person in a 3D view while it plays. The camera moves with them across the
// floor and keeps the user's turn and zoom; it does not follow up and down, so that a jump does
// not bob the view. keepInView() widens the view until the whole body is in the frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

class vtkRenderer;

namespace segue::render {

class CameraFollow {
 public:
  // Forgets where the person was: the next follow() only records it (after the camera was
  // placed afresh).
  void reset() { followed_.reset(); }

  // Moves the active camera of `renderer` by the move of the person's `centre` across the floor
  // since the last call (the optical frame: +y is down).
  void follow(vtkRenderer& renderer, const Eigen::Vector3f& centre);

 private:
  std::optional<Eigen::Vector3f> followed_;
};

// Zooms the active camera out until every corner of `box` lies inside the middle 90 % of the
// view; never zooms in.
void keepInView(vtkRenderer& renderer, const Eigen::AlignedBox3f& box);

// The furthest a corner of `box` lies from the view's centre, in normalised view coordinates
// (1: on the edge of the view).
double viewExtent(vtkRenderer& renderer, const Eigen::AlignedBox3f& box);

}  // namespace segue::render
