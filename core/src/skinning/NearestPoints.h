#pragma once
// Nearest-neighbour queries on a point set with PCL's k-d tree, for the skinning area's blends
// and distances (private to the area: PCL stays out of public headers).

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <span>
#include <vector>

namespace segue::skinning_detail {

class NearestPoints {
 public:
  explicit NearestPoints(std::span<const Eigen::Vector3f> points) {
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    cloud->resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      (*cloud)[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());
    empty_ = points.empty();
    if (!empty_) tree_.setInputCloud(cloud);
    points_ = points;
  }
  bool empty() const { return empty_; }
  // Index of the nearest point and its squared distance.
  std::size_t nearest(const Eigen::Vector3f& p, float& squaredDistance) const {
    index_.resize(1);
    distances_.resize(1);
    tree_.nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, index_, distances_);
    squaredDistance = distances_[0];
    return static_cast<std::size_t>(index_[0]);
  }
  const Eigen::Vector3f& point(std::size_t i) const { return points_[i]; }

 private:
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
  std::span<const Eigen::Vector3f> points_;
  bool empty_ = true;
  mutable pcl::Indices index_;
  mutable std::vector<float> distances_;
};

}  // namespace segue::skinning_detail
