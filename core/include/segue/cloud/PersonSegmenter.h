#pragma once
// The person's points of one depth frame (or point set): far background dropped, the floor
// and a wall removed as RANSAC planes constrained by orientation, the Euclidean cluster nearest
// the sensor skeleton (or a seed point) kept, voxel-downsampled. Fit accuracy and exemplar
// re-estimation work on these points only (the motion-graph paper §3.1).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "segue/capture/DepthFrame.h"
#include "segue/util/Status.h"

namespace segue {

struct PersonSegmenterOptions {
  double minDepthMetres = 0.4;
  double maxDepthMetres = 4.5;    // the far background goes first
  int pixelStride = 1;            // depth frames: keep every n-th pixel in u and v before anything
  double voxelLeafMetres = 0.02;  // downsampling leaf; 0 keeps every point

  // Planes (RANSAC on the downsampled points). The floor's normal must lie within
  // floorMaxTiltDegrees of `up`; a wall's normal within wallMaxTiltDegrees of horizontal.
  bool removeFloor = true;
  bool removeWall = true;
  Eigen::Vector3f up = Eigen::Vector3f(0.0F, -1.0F, 0.0F);  // level camera: -y in the optical frame
  double floorMaxTiltDegrees = 30.0;
  double wallMaxTiltDegrees = 15.0;
  double planeDistanceMetres = 0.06;  // RANSAC inlier band (Kinect noise is ~2.5 cm at 4 m)
  int planeIterations = 200;
  double minPlaneFraction = 0.08;  // a plane must hold this share of the points ...
  int minPlanePoints = 300;        // ... and at least this many
  // A plane that passes this close to the seed centre cuts through the person (a torso is
  // nearly planar): it is not removed.
  double planeSeedClearanceMetres = 0.2;
  // A wall spans more than a person can: its inliers must extend this far horizontally.
  double minWallExtentMetres = 1.5;

  // Clusters.
  double clusterToleranceMetres = 0.06;
  int minClusterPoints = 60;
  // The chosen cluster's mean distance from the seed points must stay under this.
  double maxSeedDistanceMetres = 0.5;
  // A body part can come apart from the rest in the cloud: hands held in front of the belly
  // hide the pelvis, and the legs become a cluster of their own. With a skeleton as seeds, every
  // cluster that holds at least `minSeedsToJoin` seeds (a seed belongs to the cluster with the
  // point nearest it, within joinSeedMetres), and lies along the skeleton (nearly all of its
  // points within joinBodyMetres of a seed: not the floor left around the feet), joins the
  // chosen one.
  bool joinSeededClusters = true;
  int minSeedsToJoin = 2;
  double joinSeedMetres = 0.15;
  double joinBodyMetres = 0.25;
  // People standing close touch in the point cloud and form one cluster. With this on, a
  // cluster with several head-like maxima of height above the floor (at least
  // minPersonSeparationMetres apart on the floor) is split among them. Off by default: a hand
  // raised above the head would split a single person.
  bool splitPeople = false;
  double minPersonSeparationMetres = 0.4;
  double minHeadHeightMetres = 1.0;  // above the floor (or the cluster's lowest point)

  // Planes measured over a whole capture (segmentCapture sets them): when given, the points
  // within planeDistanceMetres of the plane are removed instead of searching the frame for one,
  // so that every frame loses the same floor and wall. (n.x, n.y, n.z, d), |n| = 1.
  std::optional<Eigen::Vector4f> knownFloor;
  std::optional<Eigen::Vector4f> knownWall;

  // segmentCapture: a depth frame that cannot be read stops it with that frame's error (the file
  // and the problem), unless this is set; then the frame is counted, reported and left without
  // a person. Not part of the cache key: it changes what fails, not what is computed.
  bool skipUnreadableFrames = false;

  Status validate() const;
};

struct ClusterSummary {
  std::int64_t points = 0;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  Eigen::Vector3f low = Eigen::Vector3f::Zero();  // axis-aligned bounds
  Eigen::Vector3f high = Eigen::Vector3f::Zero();
  double seedDistance = 0.0;  // mean over seed points of the distance to the nearest point
};

struct SegmentationStatistics {
  std::int64_t inputPoints = 0;  // finite points in range
  std::int64_t voxelPoints = 0;  // after downsampling
  std::int64_t floorPoints = 0;  // removed as floor
  std::int64_t wallPoints = 0;   // removed as wall
  bool floorFound = false;
  bool wallFound = false;
  Eigen::Vector4f floorPlane = Eigen::Vector4f::Zero();  // n.x, n.y, n.z, d with n.p + d = 0
  Eigen::Vector4f wallPlane = Eigen::Vector4f::Zero();
  int chosenCluster = -1;     // index into PersonCloud::clusters
  int joinedClusters = 0;     // further clusters joined to it (joinSeededClusters)
  double milliseconds = 0.0;  // wall time of the whole segmentation
};

struct PersonCloud {
  std::vector<Eigen::Vector3f> points;   // the person, downsampled
  std::vector<ClusterSummary> clusters;  // every cluster found, largest first
  SegmentationStatistics statistics;
};

// Stateless apart from its options; run() may be called from several threads at once. PCL's
// RANSAC draws from a fixed seed, so the same input always gives the same points.
class PersonSegmenter {
 public:
  explicit PersonSegmenter(PersonSegmenterOptions options) : options_(std::move(options)) {}
  const PersonSegmenterOptions& options() const { return options_; }

  // `seeds`: the sensor skeleton's joints (tracked ones), or a single seed point; at least one.
  Result<PersonCloud> run(const DepthFrame& frame, std::span<const Eigen::Vector3f> seeds) const;
  Result<PersonCloud> run(std::span<const Eigen::Vector3f> points,
                          std::span<const Eigen::Vector3f> seeds) const;

 private:
  PersonSegmenterOptions options_;
};

}  // namespace segue
