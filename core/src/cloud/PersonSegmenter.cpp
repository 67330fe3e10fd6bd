#include "segue/cloud/PersonSegmenter.h"
#include "segue/util/NumberText.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

namespace segue {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

double radians(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

Cloud::Ptr toPcl(std::span<const Eigen::Vector3f> points, double minDepth, double maxDepth) {
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points.size());
  for (const auto& p : points) {
    if (!p.allFinite() || p.z() < minDepth || p.z() > maxDepth) continue;
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  cloud->width = static_cast<std::uint32_t>(cloud->size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

Cloud::Ptr downsample(const Cloud::Ptr& cloud, double leaf) {
  if (leaf <= 0.0 || cloud->empty()) return cloud;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  const auto l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  auto out = std::make_shared<Cloud>();
  grid.filter(*out);
  return out;
}

// The largest plane of the requested orientation, or none. Planes through the seed centre are
// refused: they would cut the person.
bool findPlane(const Cloud::Ptr& cloud, pcl::SacModel model, const Eigen::Vector3f& axis,
               double epsAngle, double minExtent, const PersonSegmenterOptions& o,
               const Eigen::Vector3f& seedCentre, pcl::PointIndices& inliers,
               Eigen::Vector4f& plane) {
  const auto needed = std::max<std::size_t>(
      static_cast<std::size_t>(o.minPlanePoints),
      static_cast<std::size_t>(o.minPlaneFraction * static_cast<double>(cloud->size())));
  if (cloud->size() < needed || cloud->size() < 3) return false;
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setOptimizeCoefficients(true);
  sac.setModelType(model);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setAxis(axis);
  sac.setEpsAngle(epsAngle);
  sac.setDistanceThreshold(o.planeDistanceMetres);
  sac.setMaxIterations(o.planeIterations);
  sac.setInputCloud(cloud);
  pcl::ModelCoefficients coefficients;
  sac.segment(inliers, coefficients);
  if (inliers.indices.size() < needed || coefficients.values.size() != 4) return false;
  plane = Eigen::Vector4f(coefficients.values[0], coefficients.values[1], coefficients.values[2],
                          coefficients.values[3]);
  const float norm = plane.head<3>().norm();
  if (!(norm > 0.0F)) return false;
  plane /= norm;
  const double clearance = std::abs(plane.head<3>().dot(seedCentre) + plane[3]);
  if (clearance < o.planeSeedClearanceMetres) return false;
  if (minExtent > 0.0) {
    // Horizontal direction within the plane: a torso facing the camera is a narrow plane.
    const Eigen::Vector3f along = plane.head<3>().cross(axis).normalized();
    float low = std::numeric_limits<float>::infinity();
    float high = -low;
    for (int i : inliers.indices) {
      const float t = along.dot((*cloud)[static_cast<std::size_t>(i)].getVector3fMap());
      low = std::min(low, t);
      high = std::max(high, t);
    }
    if (high - low < minExtent) return false;
  }
  return true;
}

// Splits a cluster among its head-like maxima of height (see PersonSegmenterOptions).
std::vector<pcl::PointIndices> splitByHeads(const Cloud& cloud, const pcl::PointIndices& cluster,
                                            const PersonSegmenterOptions& o,
                                            const SegmentationStatistics& stats,
                                            const Eigen::Vector3f& up) {
  const std::size_t n = cluster.indices.size();
  std::vector<float> height(n);
  const Eigen::Vector3f normal = stats.floorPlane.head<3>();
  const float side = stats.floorPlane[3] >= 0.0F ? 1.0F : -1.0F;  // camera above the floor
  float lowest = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(cluster.indices[i])].getVector3fMap();
    height[i] = stats.floorFound ? side * (normal.dot(p) + stats.floorPlane[3]) : up.dot(p);
    lowest = std::min(lowest, height[i]);
  }
  if (!stats.floorFound) {
    for (float& h : height)
      h -= lowest;
  }
  // Floor coordinates: two axes across `up`.
  const Eigen::Vector3f vertical = stats.floorFound ? Eigen::Vector3f(side * normal) : up;
  const Eigen::Vector3f e1 = vertical.unitOrthogonal();
  const Eigen::Vector3f e2 = vertical.cross(e1);
  auto floorCoordinates = [&](std::size_t i) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(cluster.indices[i])].getVector3fMap();
    return Eigen::Vector2f(e1.dot(p), e2.dot(p));
  };
  // Height map: the highest point per 5 cm floor cell (0 where none was seen).
  constexpr float kCell = 0.05F;
  Eigen::Vector2f low = Eigen::Vector2f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector2f high = -low;
  std::vector<Eigen::Vector2f> flat(n);
  for (std::size_t i = 0; i < n; ++i) {
    flat[i] = floorCoordinates(i);
    low = low.cwiseMin(flat[i]);
    high = high.cwiseMax(flat[i]);
  }
  const int columns = static_cast<int>((high.x() - low.x()) / kCell) + 1;
  const int rows = static_cast<int>((high.y() - low.y()) / kCell) + 1;
  if (columns > 400 || rows > 400) return {cluster};  // not person-sized: leave it whole
  std::vector<float> map(static_cast<std::size_t>(columns * rows), 0.0F);
  auto cellOf = [&](const Eigen::Vector2f& q) {
    const int cx = std::clamp(static_cast<int>((q.x() - low.x()) / kCell), 0, columns - 1);
    const int cy = std::clamp(static_cast<int>((q.y() - low.y()) / kCell), 0, rows - 1);
    return static_cast<std::size_t>(cy * columns + cx);
  };
  for (std::size_t i = 0; i < n; ++i) {
    float& cell = map[cellOf(flat[i])];
    cell = std::max(cell, height[i]);
  }
  // Grown by a 3 x 3 maximum: one view sees a person's surface with holes, and a dip through
  // a hole in one body must not look like the gap between two.
  std::vector<float> grown(map.size(), 0.0F);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < columns; ++x) {
      float top = 0.0F;
      for (int dy = std::max(0, y - 1); dy <= std::min(rows - 1, y + 1); ++dy) {
        for (int dx = std::max(0, x - 1); dx <= std::min(columns - 1, x + 1); ++dx) {
          top = std::max(top, map[static_cast<std::size_t>(dy * columns + dx)]);
        }
      }
      grown[static_cast<std::size_t>(y * columns + x)] = top;
    }
  }
  // The lowest height met on the straight line between two floor positions.
  auto valley = [&](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    const int steps = static_cast<int>((b - a).norm() / (0.5F * kCell)) + 1;
    float minimum = std::numeric_limits<float>::infinity();
    for (int s = 0; s <= steps; ++s) {
      const float h =
          grown[cellOf(a + (b - a) * (static_cast<float>(s) / static_cast<float>(steps)))];
      // An empty cell is unseen (one view sees the front only), not a gap: the cluster is
      // connected, so the people in it touch somewhere.
      if (h > 0.0F) minimum = std::min(minimum, h);
    }
    return std::isfinite(minimum) ? minimum : 0.0F;
  };
  // Highest cells first. A cell is a new head when every head found so far is far enough away
  // on the floor and separated from it by a dip (the neck and shoulders, or a gap): a raised
  // hand or a shoulder joins its head over ground that never drops that much.
  constexpr float kDip = 0.15F;
  std::vector<std::size_t> order;
  for (std::size_t c = 0; c < map.size(); ++c) {
    if (map[c] >= o.minHeadHeightMetres) order.push_back(c);
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return map[a] > map[b]; });
  std::vector<Eigen::Vector2f> heads;
  const auto separation = static_cast<float>(o.minPersonSeparationMetres);
  for (std::size_t c : order) {
    const Eigen::Vector2f q(
        low.x() + (static_cast<float>(c % static_cast<std::size_t>(columns)) + 0.5F) * kCell,
        low.y() + (static_cast<float>(c / static_cast<std::size_t>(columns)) + 0.5F) * kCell);
    bool separate = true;
    for (const auto& h : heads) {
      separate = separate && (h - q).norm() >= separation && valley(h, q) < map[c] - kDip;
    }
    if (separate) heads.push_back(q);
  }
  std::vector<pcl::PointIndices> parts(std::max<std::size_t>(heads.size(), 1));
  if (heads.size() < 2) {
    parts[0] = cluster;
    return parts;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2f& q = flat[i];
    std::size_t best = 0;
    for (std::size_t h = 1; h < heads.size(); ++h) {
      if ((heads[h] - q).squaredNorm() < (heads[best] - q).squaredNorm()) best = h;
    }
    parts[best].indices.push_back(cluster.indices[i]);
  }
  return parts;
}

// The points within `band` of a plane (n.p + d = 0, |n| = 1).
pcl::PointIndices bandAround(const Cloud& cloud, const Eigen::Vector4f& plane, double band) {
  pcl::PointIndices indices;
  const Eigen::Vector3f normal = plane.head<3>();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (std::abs(normal.dot(cloud[i].getVector3fMap()) + plane[3]) <= band) {
      indices.indices.push_back(static_cast<int>(i));
    }
  }
  return indices;
}

Cloud::Ptr withoutIndices(const Cloud::Ptr& cloud, const pcl::PointIndices& removed) {
  std::vector<char> drop(cloud->size(), 0);
  for (int i : removed.indices)
    drop[static_cast<std::size_t>(i)] = 1;
  auto out = std::make_shared<Cloud>();
  out->reserve(cloud->size() - removed.indices.size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    if (drop[i] == 0) out->push_back((*cloud)[i]);
  }
  out->width = static_cast<std::uint32_t>(out->size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

ClusterSummary summarise(const Cloud& cloud, const pcl::PointIndices& cluster,
                         std::span<const Eigen::Vector3f> seeds,
                         std::vector<float>* seedNearest = nullptr) {
  ClusterSummary summary;
  summary.points = static_cast<std::int64_t>(cluster.indices.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  summary.low.setConstant(std::numeric_limits<float>::infinity());
  summary.high.setConstant(-std::numeric_limits<float>::infinity());
  for (int i : cluster.indices) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    sum += p.cast<double>();
    summary.low = summary.low.cwiseMin(p);
    summary.high = summary.high.cwiseMax(p);
  }
  summary.centroid =
      (sum / static_cast<double>(std::max<std::int64_t>(summary.points, 1))).cast<float>();
  double total = 0.0;
  if (seedNearest != nullptr) seedNearest->clear();
  for (const auto& seed : seeds) {
    float nearest = std::numeric_limits<float>::infinity();
    for (int i : cluster.indices) {
      nearest = std::min(
          nearest, (cloud[static_cast<std::size_t>(i)].getVector3fMap() - seed).squaredNorm());
    }
    total += std::sqrt(static_cast<double>(nearest));
    if (seedNearest != nullptr) seedNearest->push_back(std::sqrt(nearest));
  }
  summary.seedDistance = total / static_cast<double>(seeds.size());
  return summary;
}

}  // namespace

Status PersonSegmenterOptions::validate() const {
  auto bad = [](const std::string& what) { return Status(StatusCode::InvalidArgument, what); };
  for (const auto* plane : {&knownFloor, &knownWall}) {
    if (*plane && !((*plane)->allFinite() && std::abs((*plane)->head<3>().norm() - 1.0F) < 1e-3F)) {
      return bad("a known plane needs a finite unit normal");
    }
  }
  if (!(minDepthMetres >= 0.0 && maxDepthMetres > minDepthMetres &&
        std::isfinite(maxDepthMetres))) {
    return bad("depth range must satisfy 0 <= min < max");
  }
  if (pixelStride < 1 || pixelStride > 16) return bad("pixel stride must lie in 1..16");
  if (!(voxelLeafMetres >= 0.0 && voxelLeafMetres <= 0.5)) {
    return bad("voxel leaf must lie in 0..0.5 m (0 = no downsampling)");
  }
  if (!(up.allFinite() && up.norm() > 0.5F && up.norm() < 2.0F)) {
    return bad("up must be a unit vector in the optical frame");
  }
  if (!(floorMaxTiltDegrees > 0.0 && floorMaxTiltDegrees < 90.0 && wallMaxTiltDegrees > 0.0 &&
        wallMaxTiltDegrees < 90.0)) {
    return bad("plane tilt tolerances must lie in (0, 90) degrees");
  }
  if (!(planeDistanceMetres > 0.0 && planeDistanceMetres < 0.5) || planeIterations < 1) {
    return bad("plane inlier band must lie in (0, 0.5) m and iterations be positive");
  }
  if (!(minPlaneFraction >= 0.0 && minPlaneFraction <= 1.0) || minPlanePoints < 3) {
    return bad("a plane needs a share in [0, 1] and at least 3 points");
  }
  if (!(clusterToleranceMetres > 0.0 && clusterToleranceMetres < 1.0) || minClusterPoints < 1) {
    return bad("cluster tolerance must lie in (0, 1) m and the minimum size be positive");
  }
  if (!(maxSeedDistanceMetres > 0.0)) return bad("max seed distance must be positive");
  if (minSeedsToJoin < 1) return bad("a joined cluster must hold at least one seed");
  if (!(joinSeedMetres > 0.0) || !(joinBodyMetres > 0.0))
    return bad("the join distances must be positive");
  if (!(minWallExtentMetres >= 0.0)) return bad("minimum wall extent must not be negative");
  if (!(minPersonSeparationMetres > 0.0 && minHeadHeightMetres >= 0.0)) {
    return bad("person separation must be positive and head height not negative");
  }
  return Status::ok();
}

Result<PersonCloud> PersonSegmenter::run(const DepthFrame& frame,
                                         std::span<const Eigen::Vector3f> seeds) const {
  SEGUE_RETURN_IF_ERROR(options_.validate());
  SEGUE_RETURN_IF_ERROR(frame.intrinsics().validate());
  if (frame.millimetres().size() !=
      static_cast<std::size_t>(frame.width()) * static_cast<std::size_t>(frame.height())) {
    return Status(StatusCode::InvalidArgument, "depth frame size does not match its intrinsics");
  }
  const auto started = std::chrono::steady_clock::now();
  std::vector<Eigen::Vector3f> points;
  depthToCloud(
      frame, points,
      CloudOptions{options_.minDepthMetres, options_.maxDepthMetres, options_.pixelStride});
  auto person = run(points, seeds);
  if (person) {
    person->statistics.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
  }
  return person;
}

Result<PersonCloud> PersonSegmenter::run(std::span<const Eigen::Vector3f> points,
                                         std::span<const Eigen::Vector3f> seeds) const {
  const auto started = std::chrono::steady_clock::now();
  SEGUE_RETURN_IF_ERROR(options_.validate());
  std::vector<Eigen::Vector3f> finiteSeeds;
  for (const auto& s : seeds) {
    if (s.allFinite()) finiteSeeds.push_back(s);
  }
  if (finiteSeeds.empty()) {
    return Status(StatusCode::InvalidArgument,
                  "no finite seed point: the skeleton has no tracked joint to find the person by");
  }
  Eigen::Vector3f seedCentre = Eigen::Vector3f::Zero();
  for (const auto& s : finiteSeeds)
    seedCentre += s;
  seedCentre /= static_cast<float>(finiteSeeds.size());

  PersonCloud result;
  auto& stats = result.statistics;
  // Step 1: range, then the voxel grid, so that every later step works on few points.
  Cloud::Ptr cloud = toPcl(points, options_.minDepthMetres, options_.maxDepthMetres);
  stats.inputPoints = static_cast<std::int64_t>(cloud->size());
  if (cloud->empty()) {
    return Status(StatusCode::InvalidArgument, "no point within " +
                                                   shortestText(options_.minDepthMetres) + ".." +
                                                   shortestText(options_.maxDepthMetres) + " m");
  }
  cloud = downsample(cloud, options_.voxelLeafMetres);
  stats.voxelPoints = static_cast<std::int64_t>(cloud->size());

  // Step 2: the floor (normal along up), then a wall (normal horizontal).
  // A plane known from the whole capture is removed as it is; otherwise the frame is searched.
  const Eigen::Vector3f up = options_.up.normalized();
  pcl::PointIndices inliers;
  const auto removePlane = [&](bool wanted, const std::optional<Eigen::Vector4f>& known,
                               const auto& search, bool& found, Eigen::Vector4f& plane,
                               std::int64_t& removed) {
    if (!wanted) return;
    if (known) {
      inliers = bandAround(*cloud, *known, options_.planeDistanceMetres);
      plane = *known;
    } else if (!search()) {
      return;
    }
    found = true;
    removed = static_cast<std::int64_t>(inliers.indices.size());
    cloud = withoutIndices(cloud, inliers);
  };
  removePlane(
      options_.removeFloor, options_.knownFloor,
      [&] {
        return findPlane(cloud, pcl::SACMODEL_PERPENDICULAR_PLANE, up,
                         radians(options_.floorMaxTiltDegrees), 0.0, options_, seedCentre, inliers,
                         stats.floorPlane);
      },
      stats.floorFound, stats.floorPlane, stats.floorPoints);
  removePlane(
      options_.removeWall, options_.knownWall,
      [&] {
        return findPlane(cloud, pcl::SACMODEL_PARALLEL_PLANE, up,
                         radians(options_.wallMaxTiltDegrees), options_.minWallExtentMetres,
                         options_, seedCentre, inliers, stats.wallPlane);
      },
      stats.wallFound, stats.wallPlane, stats.wallPoints);

  // Step 3: Euclidean clusters; the person is the one nearest the seeds.
  std::vector<pcl::PointIndices> clusters;
  if (!cloud->empty()) {
    auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
    extraction.setClusterTolerance(options_.clusterToleranceMetres);
    extraction.setMinClusterSize(options_.minClusterPoints);
    extraction.setMaxClusterSize(std::numeric_limits<int>::max());
    extraction.setSearchMethod(tree);
    extraction.setInputCloud(cloud);
    extraction.extract(clusters);
  }
  if (options_.splitPeople) {
    std::vector<pcl::PointIndices> split;
    for (const auto& cluster : clusters) {
      for (auto& part : splitByHeads(*cloud, cluster, options_, stats, up)) {
        if (static_cast<int>(part.indices.size()) >= options_.minClusterPoints) {
          split.push_back(std::move(part));
        }
      }
    }
    clusters = std::move(split);
  }
  if (clusters.empty()) {
    return Status(StatusCode::InvalidArgument,
                  "no cluster of at least " + std::to_string(options_.minClusterPoints) +
                      " points left after removing planes (" + std::to_string(cloud->size()) +
                      " points remain)");
  }
  std::sort(clusters.begin(), clusters.end(),
            [](const auto& a, const auto& b) { return a.indices.size() > b.indices.size(); });
  int best = 0;
  std::vector<std::vector<float>> seedNearest(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    result.clusters.push_back(summarise(*cloud, clusters[c], finiteSeeds, &seedNearest[c]));
    if (result.clusters[c].seedDistance <
        result.clusters[static_cast<std::size_t>(best)].seedDistance) {
      best = static_cast<int>(c);
    }
  }
  const ClusterSummary& chosen = result.clusters[static_cast<std::size_t>(best)];
  if (chosen.seedDistance > options_.maxSeedDistanceMetres) {
    return Status(StatusCode::InvalidArgument,
                  "no cluster near the skeleton: the nearest lies " +
                      std::to_string(chosen.seedDistance) + " m from the seed points (at most " +
                      shortestText(options_.maxSeedDistanceMetres) + " allowed)");
  }
  stats.chosenCluster = best;
  // Clusters that hold enough of the skeleton's seeds are parts of the same person.
  std::vector<int> person{best};
  if (options_.joinSeededClusters &&
      static_cast<int>(finiteSeeds.size()) >= 2 * options_.minSeedsToJoin) {
    std::vector<int> owned(clusters.size(), 0);
    for (std::size_t s = 0; s < finiteSeeds.size(); ++s) {
      std::size_t owner = 0;
      for (std::size_t c = 1; c < clusters.size(); ++c)
        if (seedNearest[c][s] < seedNearest[owner][s]) owner = c;
      if (seedNearest[owner][s] <= options_.joinSeedMetres) ++owned[owner];
    }
    // Nearly every point of a body part lies near one of the skeleton's joints.
    const auto alongTheSkeleton = [&](const pcl::PointIndices& cluster) {
      const auto reach = static_cast<float>(options_.joinBodyMetres * options_.joinBodyMetres);
      std::size_t near = 0;
      for (int i : cluster.indices) {
        const Eigen::Vector3f p = (*cloud)[static_cast<std::size_t>(i)].getVector3fMap();
        for (const Eigen::Vector3f& seed : finiteSeeds) {
          if ((p - seed).squaredNorm() <= reach) {
            ++near;
            break;
          }
        }
      }
      return static_cast<double>(near) >= 0.9 * static_cast<double>(cluster.indices.size());
    };
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      if (static_cast<int>(c) != best && owned[c] >= options_.minSeedsToJoin &&
          alongTheSkeleton(clusters[c]))
        person.push_back(static_cast<int>(c));
    }
    stats.joinedClusters = static_cast<int>(person.size()) - 1;
  }
  for (int c : person) {
    for (int i : clusters[static_cast<std::size_t>(c)].indices)
      result.points.push_back((*cloud)[static_cast<std::size_t>(i)].getVector3fMap());
  }
  stats.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace segue
