#include "segue/render/CharacterScene.h"

#include <Eigen/Geometry>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "segue/render/ScenePolyData.h"

namespace segue::render {
namespace {

// Every primitive is the same unit sphere mesh: a bottom and a top hemisphere whose equators
// are separate rings, so that a capsule is the sphere with its halves moved to the two ends of
// its segment (the band between the equators becomes the cylinder).
constexpr int kSegments = 14;
constexpr int kHemisphereRings = 5;  // equator to pole, both included
constexpr int kRings = 2 * kHemisphereRings;
constexpr int kPointsPerPrimitive = kRings * kSegments;

struct UnitPoint {
  Eigen::Vector3d direction;
  bool top = false;
};

const std::vector<UnitPoint>& unitSphere() {
  static const std::vector<UnitPoint> points = [] {
    std::vector<UnitPoint> out;
    out.reserve(kPointsPerPrimitive);
    for (int ring = 0; ring < kRings; ++ring) {
      const bool top = ring >= kHemisphereRings;
      // Bottom: pole (-90 degrees) up to the equator; top: equator up to the pole.
      const int step = top ? ring - kHemisphereRings : ring;
      const double fraction = static_cast<double>(step) / (kHemisphereRings - 1);
      const double latitude = (top ? fraction : fraction - 1.0) * std::numbers::pi / 2.0;
      for (int s = 0; s < kSegments; ++s) {
        const double longitude = 2.0 * std::numbers::pi * s / kSegments;
        out.push_back(
            {Eigen::Vector3d(std::cos(latitude) * std::cos(longitude),
                             std::cos(latitude) * std::sin(longitude), std::sin(latitude)),
             top});
      }
    }
    return out;
  }();
  return points;
}

// Colour of a body part: torso and head neutral, the person's left limbs cool and right limbs
// warm, so that sides can be told apart at a glance.
Rgb partColour(BodyPart part) {
  switch (part) {
    case BodyPart::Head:
    case BodyPart::Neck:
      return {225, 190, 160};
    case BodyPart::Chest:
    case BodyPart::Abdomen:
    case BodyPart::Shoulders:
      return {150, 160, 185};
    case BodyPart::Pelvis:
      return {110, 115, 140};
    case BodyPart::UpperArmLeft:
    case BodyPart::ForearmLeft:
    case BodyPart::HandLeft:
    case BodyPart::ThighLeft:
    case BodyPart::ShankLeft:
    case BodyPart::FootLeft:
      return {105, 170, 200};
    default:
      return {215, 150, 95};
  }
}

vtkSmartPointer<vtkActor> makeActor(vtkPolyData* data) {
  auto actor = vtkSmartPointer<vtkActor>::New();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  mapper->SetInputData(data);
  actor->SetMapper(mapper);
  return actor;
}

vtkPolyData* inputOf(vtkActor* actor) {
  return vtkPolyData::SafeDownCast(actor->GetMapper()->GetInputDataObject(0, 0));
}

// Two unit vectors perpendicular to `axis` and to each other.
void perpendiculars(const Eigen::Vector3d& axis, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = axis.cross(helper).normalized();
  e2 = axis.cross(e1);
}

}  // namespace

CharacterScene::CharacterScene(vtkRenderer* renderer, vtkRenderer* overlay)
    : renderer_(renderer),
      overlay_(overlay != nullptr ? overlay : renderer),
      model_(BodyModel::create(BodyParameters{}).value()) {
  buildBodyMesh();
  body_ = makeActor(bodyMesh_);
  body_->GetProperty()->SetInterpolationToGouraud();
  body_->GetProperty()->SetSpecular(0.2);
  body_->GetProperty()->SetSpecularPower(20.0);
  body_->SetVisibility(false);
  renderer_->AddActor(body_);
  skeleton_ = makeActor(vtkNew<vtkPolyData>());
  vtkProperty* property = skeleton_->GetProperty();
  property->SetRenderPointsAsSpheres(true);
  // Thin enough that the body stays readable around it.
  property->SetPointSize(6.0F);
  property->SetRenderLinesAsTubes(true);
  property->SetLineWidth(2.5F);
  overlay_->AddActor(skeleton_);
}

CharacterScene::~CharacterScene() {
  renderer_->RemoveActor(body_);
  overlay_->RemoveActor(skeleton_);
}

void CharacterScene::buildBodyMesh() {
  bodyMesh_ = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(kBodyPrimitiveCount) * kPointsPerPrimitive);
  vtkNew<vtkFloatArray> normals;
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(points->GetNumberOfPoints());
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("Colors");
  colours->SetNumberOfComponents(3);
  colours->SetNumberOfTuples(points->GetNumberOfPoints());
  vtkNew<vtkCellArray> triangles;
  for (int p = 0; p < kBodyPrimitiveCount; ++p) {
    const Rgb colour = partColour(static_cast<BodyPart>(p));
    const vtkIdType base = static_cast<vtkIdType>(p) * kPointsPerPrimitive;
    for (vtkIdType k = 0; k < kPointsPerPrimitive; ++k) {
      points->SetPoint(base + k, 0.0, 0.0, 0.0);
      normals->SetTuple3(base + k, 0.0, 0.0, 1.0);
      colours->SetTuple3(base + k, colour.r, colour.g, colour.b);
    }
    for (int ring = 0; ring + 1 < kRings; ++ring) {
      for (int s = 0; s < kSegments; ++s) {
        const vtkIdType a = base + ring * kSegments + s;
        const vtkIdType b = base + ring * kSegments + (s + 1) % kSegments;
        const vtkIdType c = a + kSegments;
        const vtkIdType d = b + kSegments;
        const vtkIdType first[3] = {a, b, d};
        const vtkIdType second[3] = {a, d, c};
        triangles->InsertNextCell(3, first);
        triangles->InsertNextCell(3, second);
      }
    }
  }
  bodyMesh_->SetPoints(points);
  bodyMesh_->SetPolys(triangles);
  bodyMesh_->GetPointData()->SetNormals(normals);
  bodyMesh_->GetPointData()->SetScalars(colours);
}

void CharacterScene::setPose(std::span<const Eigen::Vector3f> joints, const JointSet& set) {
  skeleton_->GetMapper()->SetInputDataObject(makeSkeletonPolyData(
      joints, std::vector<TrackingState>(joints.size(), TrackingState::Tracked), set,
      skeletonColour_));
  if (!mappedSet_ || !(*mappedSet_ == set)) {
    // Which joint of `set` stands for each Kinect v1 joint the body model needs.
    mappedSet_ = set;
    toKinect_.clear();
    const JointMapping mapping = JointMapping::between(JointSet::kinectV1(), set);
    if (std::all_of(mapping.fromToTarget.begin(), mapping.fromToTarget.end(),
                    [](int index) { return index >= 0; })) {
      toKinect_ = mapping.fromToTarget;
    }
  }
  bodyShown_ = !toKinect_.empty() && joints.size() == static_cast<std::size_t>(set.size());
  body_->SetVisibility(bodyShown_ && bodyVisibleWanted_);
  if (!bodyShown_) return;
  kinectJoints_.resize(toKinect_.size());
  for (std::size_t k = 0; k < toKinect_.size(); ++k)
    kinectJoints_[k] = joints[static_cast<std::size_t>(toKinect_[k])];
  updateBody(kinectJoints_);
}

void CharacterScene::updateBody(std::span<const Eigen::Vector3f> kinectJoints) {
  segue::bodyPrimitives(model_, kinectJoints, primitives_);
  const std::vector<UnitPoint>& unit = unitSphere();
  vtkPoints* points = bodyMesh_->GetPoints();
  vtkDataArray* normals = bodyMesh_->GetPointData()->GetNormals();
  for (std::size_t p = 0; p < primitives_.size(); ++p) {
    const BodyPrimitive& primitive = primitives_[p];
    const vtkIdType base = static_cast<vtkIdType>(p) * kPointsPerPrimitive;
    Eigen::Matrix3d frame;  // columns: the unit sphere's x, y, z in the world
    Eigen::Vector3d scale;
    if (primitive.shape == BodyPrimitive::Shape::Capsule) {
      const Eigen::Vector3d segment = primitive.b - primitive.a;
      const Eigen::Vector3d axis =
          segment.norm() > 1e-9 ? Eigen::Vector3d(segment.normalized()) : Eigen::Vector3d::UnitZ();
      Eigen::Vector3d e1;
      Eigen::Vector3d e2;
      perpendiculars(axis, e1, e2);
      frame << e1, e2, axis;
      scale = Eigen::Vector3d::Constant(primitive.radius);
    } else {
      frame = primitive.axes;
      scale = primitive.radii;
    }
    for (int k = 0; k < kPointsPerPrimitive; ++k) {
      const UnitPoint& u = unit[static_cast<std::size_t>(k)];
      Eigen::Vector3d position;
      Eigen::Vector3d normal;
      if (primitive.shape == BodyPrimitive::Shape::Capsule) {
        position = (u.top ? primitive.b : primitive.a) + frame * (scale.cwiseProduct(u.direction));
        normal = frame * u.direction;
      } else {
        position = primitive.centre + frame * scale.cwiseProduct(u.direction);
        // An ellipsoid's normal: the gradient of |x / r|^2, in the world.
        normal = (frame * u.direction.cwiseQuotient(scale)).normalized();
      }
      points->SetPoint(base + k, position.data());
      normals->SetTuple3(base + k, normal.x(), normal.y(), normal.z());
    }
  }
  points->Modified();
  normals->Modified();
  bodyMesh_->Modified();
}

void CharacterScene::clear() {
  skeleton_->GetMapper()->SetInputDataObject(vtkNew<vtkPolyData>());
  bodyShown_ = false;
  body_->SetVisibility(false);
}

void CharacterScene::setBodyVisible(bool visible) {
  bodyVisibleWanted_ = visible;
  body_->SetVisibility(visible && bodyShown_);
}
void CharacterScene::setSkeletonVisible(bool visible) {
  skeleton_->SetVisibility(visible);
}
bool CharacterScene::bodyVisible() const {
  return body_->GetVisibility() != 0;
}
bool CharacterScene::skeletonVisible() const {
  return skeleton_->GetVisibility() != 0;
}
void CharacterScene::setSkeletonColour(Rgb colour) {
  skeletonColour_ = colour;
}

std::int64_t CharacterScene::skeletonJointCount() const {
  return inputOf(skeleton_)->GetNumberOfPoints();
}
vtkPolyData* CharacterScene::bodyData() const {
  return bodyMesh_;
}
vtkPolyData* CharacterScene::skeletonData() const {
  return inputOf(skeleton_);
}

void CharacterScene::frame(const Eigen::Vector3f& low, const Eigen::Vector3f& high,
                           double azimuthDegrees) {
  frameCamera(*renderer_, low, high, azimuthDegrees);
}

void frameCamera(vtkRenderer& renderer, const Eigen::Vector3f& low, const Eigen::Vector3f& high,
                 double azimuthDegrees) {
  vtkCamera* camera = renderer.GetActiveCamera();
  const Eigen::Vector3f centre = 0.5F * (low + high);
  // From the sensor's side, +y down, turned about the box's vertical axis.
  camera->SetFocalPoint(centre.x(), centre.y(), centre.z());
  camera->SetPosition(centre.x(), centre.y(), centre.z() - 3.0);
  camera->SetViewUp(0.0, -1.0, 0.0);
  camera->Azimuth(azimuthDegrees);
  camera->Elevation(10.0);  // a little from above (the view up, -y, is up)
  camera->OrthogonalizeViewUp();
  const double bounds[6] = {low.x(), high.x(), low.y(), high.y(), low.z(), high.z()};
  renderer.ResetCamera(bounds);
  // ResetCamera fits the box's bounding sphere; a standing person is much taller than wide,
  // so zoom until the box's height (not the sphere's diameter) fills most of the view.
  const double height = std::max(0.1, static_cast<double>(high.y() - low.y()));
  const double diameter = static_cast<double>((high - low).norm());
  camera->Zoom(std::clamp(0.9 * diameter / height, 1.0, 2.0));
  renderer.ResetCameraClippingRange(bounds);
}

void animationBounds(std::span<const Eigen::Vector3f> positions, float margin, Eigen::Vector3f& low,
                     Eigen::Vector3f& high) {
  low = Eigen::Vector3f::Constant(-0.5F);
  high = Eigen::Vector3f::Constant(0.5F);
  std::array<std::vector<float>, 3> axes;
  for (const Eigen::Vector3f& p : positions) {
    if (!p.allFinite()) continue;
    for (int a = 0; a < 3; ++a)
      axes[static_cast<std::size_t>(a)].push_back(p[a]);
  }
  if (axes[0].empty()) return;
  // The 0.5th and 99.5th percentiles: a sensor's stray joint must not shrink the character.
  for (int a = 0; a < 3; ++a) {
    std::vector<float>& values = axes[static_cast<std::size_t>(a)];
    const auto last = values.size() - 1;
    const auto lowIndex = static_cast<std::size_t>(0.005 * static_cast<double>(last));
    const auto highIndex = static_cast<std::size_t>(0.995 * static_cast<double>(last) + 0.5);
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(lowIndex),
                     values.end());
    low[a] = values[lowIndex] - margin;
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(highIndex),
                     values.end());
    high[a] = values[highIndex] + margin;
  }
}

}  // namespace segue::render
