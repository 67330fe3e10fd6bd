#include "segue/render/ScenePolyData.h"

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <limits>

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
  }
  return "?";
}

std::optional<CloudColouring> cloudColouringFromString(std::string_view name) {
  for (const CloudColouring colouring :
       {CloudColouring::Depth, CloudColouring::SegmentLabel, CloudColouring::DistanceToSkeleton,
        CloudColouring::Uniform, CloudColouring::CameraImage}) {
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
