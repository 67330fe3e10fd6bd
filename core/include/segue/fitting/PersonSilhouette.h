#pragma once
// Where the depth camera saw the person: the person's points projected into a coarse grid of
// the depth image, with the distance from every cell to the nearest person cell. A body part
// the fit puts where this distance is positive lies where the camera saw past the person
// (free space, or the background behind it): the fit's free-space term pushes it back inside.

#include <Eigen/Core>
#include <vector>

#include "segue/analysis/FitAccuracy.h"
#include "segue/capture/DepthFrame.h"

namespace segue {

class PersonSilhouette {
 public:
  PersonSilhouette() = default;
  // `cellPixels`: edge of a grid cell in depth pixels (at least 1). A cell holding a point is
  // the person's; `dilateCells` grows the person by that many cells, closing the gaps that
  // voxel-downsampled points leave between their projections.
  static PersonSilhouette fromPoints(PointSetView points, const Intrinsics& intrinsics,
                                     int cellPixels, int dilateCells);

  bool empty() const { return distanceCells_.empty(); }
  int widthCells() const { return widthCells_; }
  int heightCells() const { return heightCells_; }
  bool isPerson(int cellU, int cellV) const;

  // Distance, in metres at the point's depth, from the point's projection to the nearest person
  // cell (0 inside the person), and its gradient with respect to the point. Points behind the
  // camera or outside its image have distance 0: nothing was seen there.
  float distance(const Eigen::Vector3f& point, Eigen::Vector3f* gradient = nullptr) const;

 private:
  Intrinsics intrinsics_;
  int cellPixels_ = 1;
  int widthCells_ = 0;
  int heightCells_ = 0;
  std::vector<float> distanceCells_;  // Euclidean distance to the nearest person cell, in cells
};

}  // namespace segue
