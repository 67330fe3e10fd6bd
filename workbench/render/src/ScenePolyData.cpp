#include "segue/render/ScenePolyData.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace segue::render {

const char* toString(CloudColouring colouring) {
  switch (colouring) {
    case CloudColouring::Depth:
      return "depth";
    case CloudColouring::SegmentLabel:
      return "segment";
    case CloudColouring::DistanceToSkeleton:
      return "distance";
    case CloudColouring::Uniform:
      return "uniform";
    case CloudColouring::CameraImage:
      return "camera";
    case CloudColouring::Person:
      return "person";
  }
  return "?";
}

std::optional<CloudColouring> cloudColouringFromString(std::string_view name) {
  for (const CloudColouring colouring :
       {CloudColouring::Depth, CloudColouring::SegmentLabel, CloudColouring::DistanceToSkeleton,
        CloudColouring::Uniform, CloudColouring::CameraImage, CloudColouring::Person}) {
    if (name == toString(colouring)) return colouring;
  }
  return std::nullopt;
}

ValueRange depthRange(std::span<const Eigen::Vector3f> points) {
  ValueRange range;
  for (const Eigen::Vector3f& p : points) {
    if (!std::isfinite(p.z())) continue;
    if (!range.hasValues) {
      range = {.low = p.z(), .high = p.z(), .hasValues = true};
    } else {
      range.low = std::min<double>(range.low, p.z());
      range.high = std::max<double>(range.high, p.z());
    }
  }
  return range;
}

std::vector<Rgb> colourByDepth(std::span<const Eigen::Vector3f> points, const ValueRange& range,
                               ColorMapKind map) {
  const ColorMap colours = ColorMap::of(map);
  std::vector<Rgb> out(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    out[k] = colours.at(range.normalise(points[k].z()));
  }
  return out;
}

std::vector<Rgb> colourByLabel(std::span<const int> labels) {
  std::vector<Rgb> out(labels.size());
  for (std::size_t k = 0; k < labels.size(); ++k) {
    out[k] = labels[k] < 0 ? Rgb{110, 110, 110} : categoricalColour(labels[k]);
  }
  return out;
}

std::vector<Rgb> colourByDistance(std::span<const float> distances, float maxDistance,
                                  ColorMapKind map) {
  const ColorMap colours = ColorMap::of(map);
  std::vector<Rgb> out(distances.size());
  const float scale = maxDistance > 0.0F ? 1.0F / maxDistance : 0.0F;
  for (std::size_t k = 0; k < distances.size(); ++k) {
    out[k] = colours.at(static_cast<double>(distances[k] * scale));  // inf clamps to high
  }
  return out;
}

std::vector<Rgb> colourByImage(std::span<const Eigen::Vector3f> points, const Intrinsics& depth,
                               const ColourFrame& image) {
  std::vector<Rgb> out(points.size());
  if (image.empty() || depth.width < 1 || depth.height < 1) return out;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!(points[k].z() > 0.0F)) continue;
    const Eigen::Vector2d pixel = depth.project(points[k]);
    const double u = std::round(pixel.x()), v = std::round(pixel.y());
    if (!(u >= 0.0 && v >= 0.0 && u < depth.width && v < depth.height)) continue;
    const std::uint8_t* rgb = image.pixelRegisteredTo(static_cast<int>(u), static_cast<int>(v),
                                                      depth.width, depth.height);
    out[k] = Rgb{rgb[0], rgb[1], rgb[2]};
  }
  return out;
}

namespace {

// A voxel's integer coordinates packed in 63 bits (21 each, offset so that the 42 km around the
// sensor stay positive at a 2 cm leaf).
std::uint64_t voxelKey(std::int64_t i, std::int64_t j, std::int64_t k) {
  constexpr std::int64_t kOffset = std::int64_t{1} << 20;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  return ((static_cast<std::uint64_t>(i + kOffset) & kMask) << 42) |
         ((static_cast<std::uint64_t>(j + kOffset) & kMask) << 21) |
         (static_cast<std::uint64_t>(k + kOffset) & kMask);
}

}  // namespace

std::vector<std::uint8_t> personMask(std::span<const Eigen::Vector3f> cloud,
                                     std::span<const Eigen::Vector3f> person, float leafMetres) {
  std::vector<std::uint8_t> mask(cloud.size(), 0);
  if (person.empty() || !(leafMetres > 0.0F)) return mask;
  const float inverse = 1.0F / leafMetres;
  const auto cell = [inverse](float value) {
    return static_cast<std::int64_t>(std::floor(value * inverse));
  };
  // The person's voxels grown by one: a lookup per cloud point instead of 27.
  std::unordered_set<std::uint64_t> voxels;
  voxels.reserve(person.size() * 27);
  for (const Eigen::Vector3f& p : person) {
    if (!p.allFinite()) continue;
    const std::int64_t i = cell(p.x()), j = cell(p.y()), k = cell(p.z());
    for (std::int64_t di = -1; di <= 1; ++di) {
      for (std::int64_t dj = -1; dj <= 1; ++dj) {
        for (std::int64_t dk = -1; dk <= 1; ++dk)
          voxels.insert(voxelKey(i + di, j + dj, k + dk));
      }
    }
  }
  for (std::size_t n = 0; n < cloud.size(); ++n) {
    const Eigen::Vector3f& p = cloud[n];
    if (!p.allFinite()) continue;
    mask[n] = voxels.contains(voxelKey(cell(p.x()), cell(p.y()), cell(p.z()))) ? 1 : 0;
  }
  return mask;
}

std::vector<Rgb> colourByPerson(std::span<const Eigen::Vector3f> points,
                                std::span<const std::uint8_t> mask, const ValueRange& personRange) {
  std::vector<Rgb> out(points.size(), kBackgroundPoint);
  const auto mix = [](std::uint8_t near, std::uint8_t far, double t) {
    return static_cast<std::uint8_t>(std::lround(near + (far - near) * t));
  };
  for (std::size_t k = 0; k < points.size() && k < mask.size(); ++k) {
    if (mask[k] == 0) continue;
    const double t = std::clamp(personRange.normalise(points[k].z()), 0.0, 1.0);
    out[k] = Rgb{mix(kPersonNear.r, kPersonFar.r, t), mix(kPersonNear.g, kPersonFar.g, t),
                 mix(kPersonNear.b, kPersonFar.b, t)};
  }
  return out;
}

namespace {

bool present(std::span<const TrackingState> states, int joint) {
  return states[static_cast<std::size_t>(joint)] != TrackingState::NotTracked;
}

float distanceToSegment(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                        const Eigen::Vector3f& b) {
  const Eigen::Vector3f ab = b - a;
  const float lengthSquared = ab.squaredNorm();
  const float t =
      lengthSquared > 0.0F ? std::clamp((p - a).dot(ab) / lengthSquared, 0.0F, 1.0F) : 0.0F;
  return (p - (a + t * ab)).norm();
}

}  // namespace

std::vector<float> distanceToBones(std::span<const Eigen::Vector3f> points,
                                   std::span<const Eigen::Vector3f> joints,
                                   std::span<const TrackingState> states, const JointSet& set) {
  // Segments as endpoint pairs; a lone joint is a zero-length segment.
  std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> segments;
  for (const auto& [child, parent] : set.bones()) {
    if (present(states, child) && present(states, parent)) {
      segments.emplace_back(joints[static_cast<std::size_t>(child)],
                            joints[static_cast<std::size_t>(parent)]);
    }
  }
  if (segments.empty()) {
    for (int j = 0; j < set.size(); ++j) {
      if (present(states, j)) {
        segments.emplace_back(joints[static_cast<std::size_t>(j)],
                              joints[static_cast<std::size_t>(j)]);
      }
    }
  }
  std::vector<float> distances(points.size(), std::numeric_limits<float>::infinity());
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(points.size()); ++k) {
    float best = std::numeric_limits<float>::infinity();
    const Eigen::Vector3f& p = points[static_cast<std::size_t>(k)];
    for (const auto& [a, b] : segments)
      best = std::min(best, distanceToSegment(p, a, b));
    distances[static_cast<std::size_t>(k)] = best;
  }
  return distances;
}

vtkSmartPointer<vtkActor> makeDirectColourActor() {
  auto actor = vtkSmartPointer<vtkActor>::New();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  mapper->SetInputData(vtkNew<vtkPolyData>());
  actor->SetMapper(mapper);
  return actor;
}

vtkSmartPointer<vtkActor> makeCloudActor(float pointSize) {
  vtkSmartPointer<vtkActor> actor = makeDirectColourActor();
  actor->GetProperty()->SetPointSize(pointSize);
  actor->VisibilityOff();
  return actor;
}

vtkSmartPointer<vtkPolyData> makeCloudPolyData(std::span<const Eigen::Vector3f> points,
                                               std::span<const Rgb> colours) {
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> xyz;
  xyz->SetDataTypeToFloat();
  xyz->SetNumberOfPoints(static_cast<vtkIdType>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) {
    xyz->SetPoint(static_cast<vtkIdType>(k), points[k].x(), points[k].y(), points[k].z());
  }
  vtkNew<vtkCellArray> vertices;
  // One polyvertex cell: far cheaper than a cell per point for hundreds of thousands.
  vertices->InsertNextCell(static_cast<vtkIdType>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) {
    vertices->InsertCellPoint(static_cast<vtkIdType>(k));
  }
  poly->SetPoints(xyz);
  poly->SetVerts(vertices);
  if (!colours.empty()) {
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetName("Colors");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(static_cast<vtkIdType>(colours.size()));
    auto* out = rgb->GetPointer(0);
    for (std::size_t k = 0; k < colours.size(); ++k) {
      out[3 * k] = colours[k].r;
      out[3 * k + 1] = colours[k].g;
      out[3 * k + 2] = colours[k].b;
    }
    poly->GetPointData()->SetScalars(rgb);
  }
  return poly;
}

vtkSmartPointer<vtkPolyData> makeSkeletonPolyData(std::span<const Eigen::Vector3f> joints,
                                                  std::span<const TrackingState> states,
                                                  const JointSet& set, Rgb colour) {
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> xyz;
  vtkNew<vtkCellArray> vertices;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetName("Colors");
  rgb->SetNumberOfComponents(3);
  std::vector<vtkIdType> idOfJoint(static_cast<std::size_t>(set.size()), -1);
  for (int j = 0; j < set.size(); ++j) {
    if (!present(states, j)) continue;
    const Eigen::Vector3f& p = joints[static_cast<std::size_t>(j)];
    const vtkIdType id = xyz->InsertNextPoint(p.x(), p.y(), p.z());
    idOfJoint[static_cast<std::size_t>(j)] = id;
    vertices->InsertNextCell(1, &id);
    // Inferred joints are guesses of the tracker: shown darker.
    const bool inferred = states[static_cast<std::size_t>(j)] == TrackingState::Inferred;
    const auto shade = [inferred](std::uint8_t c) {
      return static_cast<unsigned char>(inferred ? c * 55 / 100 : c);
    };
    const unsigned char tuple[3] = {shade(colour.r), shade(colour.g), shade(colour.b)};
    rgb->InsertNextTypedTuple(tuple);
  }
  for (const auto& [child, parent] : set.bones()) {
    const vtkIdType a = idOfJoint[static_cast<std::size_t>(child)];
    const vtkIdType b = idOfJoint[static_cast<std::size_t>(parent)];
    if (a < 0 || b < 0) continue;
    const vtkIdType ends[2] = {b, a};
    lines->InsertNextCell(2, ends);
  }
  poly->SetPoints(xyz);
  poly->SetVerts(vertices);
  poly->SetLines(lines);
  poly->GetPointData()->SetScalars(rgb);
  return poly;
}

}  // namespace segue::render
