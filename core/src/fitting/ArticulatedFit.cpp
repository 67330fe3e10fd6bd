#include "segue/fitting/ArticulatedFit.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "segue/synth/BodyModel.h"

namespace segue {
namespace {

constexpr double kPi = 3.14159265358979323846;

double huberCost(double e, double delta) {
  const double a = std::abs(e);
  return a <= delta ? 0.5 * e * e : delta * (a - 0.5 * delta);
}
double huberWeight(double e, double delta) {
  const double a = std::abs(e);
  return a <= delta ? 1.0 : delta / a;
}

// Rotation angle of a unit quaternion in [0, pi] and its axis (unit, for the angle's sign).
double rotationAngle(const Eigen::Quaternionf& q, Eigen::Vector3d* axis) {
  Eigen::Vector3d v = q.vec().cast<double>();
  double w = q.w();
  if (w < 0.0) {
    v = -v;
    w = -w;
  }
  const double s = v.norm();
  if (axis != nullptr) *axis = s > 1e-12 ? Eigen::Vector3d(v / s) : Eigen::Vector3d::UnitX();
  return 2.0 * std::atan2(s, w);
}

Eigen::Quaternionf rotationFromVector(const Eigen::Vector3d& omega) {
  const double angle = omega.norm();
  if (angle < 1e-12) return Eigen::Quaternionf::Identity();
  return Eigen::Quaternionf(
      Eigen::AngleAxisf(static_cast<float>(angle), (omega / angle).cast<float>()));
}

}  // namespace

Status ArticulatedFitOptions::validate() const {
  auto bad = [](const std::string& what) {
    return Status(StatusCode::InvalidArgument, "articulated fit: " + what);
  };
  if (maxIterations < 1 || maxIterations > 1000) return bad("iterations must lie in 1-1000");
  if (!(huberMetres > 0.0)) return bad("the Huber distance must be positive");
  if (!(outlierMetres > huberMetres)) return bad("the outlier distance must exceed the Huber one");
  if (!(unexplainedMetres > 0.0)) return bad("the unexplained distance must be positive");
  if (!(occluderMarginMetres >= 0.0) || !(floorBandMetres >= 0.0))
    return bad("the occluder margin and the floor band must not be negative");
  if (!(freeSpaceWeight >= 0.0) || !(temporalWeight >= 0.0) || !(jointLimitWeight >= 0.0))
    return bad("weights must not be negative");
  if (axisSamples < 2 || axisSamples > 16) return bad("axis samples must lie in 2-16");
  if (!(hingeLimitDegrees > 0.0 && hingeLimitDegrees <= 180.0) ||
      !(spineLimitDegrees > 0.0 && spineLimitDegrees <= 180.0))
    return bad("joint limits must lie in (0, 180] degrees");
  if (!(relativeTolerance > 0.0)) return bad("the tolerance must be positive");
  return {};
}

struct ArticulatedFitter::Workspace {
  std::vector<Eigen::Vector3f> joints;
  std::vector<Eigen::Quaternionf> globals;
  std::vector<Eigen::Vector3f> capsuleA, capsuleB;
  Eigen::VectorXd error;   // raw residual per row
  Eigen::VectorXd weight;  // term scale squared times the robust weight, per row
  // Row-major: every residual writes its own row.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jacobian;
};

ArticulatedFitter::ArticulatedFitter(const CapsuleBody& body, ArticulatedFitOptions options)
    : body_(&body), options_(options) {
  const Rig& rig = body.rig();
  parameterOf_.assign(static_cast<std::size_t>(rig.jointCount()), -1);
  for (int j = 0; j < rig.jointCount(); ++j) {
    if (!rig.children(j).empty()) {
      parameterOf_[static_cast<std::size_t>(j)] = static_cast<int>(articulated_.size());
      articulated_.push_back(j);
    }
  }
  using J = SynthJoint;
  const auto hinge = static_cast<float>(options_.hingeLimitDegrees * kPi / 180.0);
  const auto spine = static_cast<float>(options_.spineLimitDegrees * kPi / 180.0);
  for (int joint : {static_cast<int>(J::ElbowLeft), static_cast<int>(J::ElbowRight),
                    static_cast<int>(J::KneeLeft), static_cast<int>(J::KneeRight)}) {
    limitedJoints_.push_back(joint);
    limitRadians_.push_back(hinge);
  }
  for (int joint : {static_cast<int>(J::Spine), static_cast<int>(J::ShoulderCenter)}) {
    limitedJoints_.push_back(joint);
    limitRadians_.push_back(spine);
  }
}

FitCost ArticulatedFitter::linearisation(const LocalPose& pose, const FitFrameData& data,
                                         Workspace& work, bool withJacobian) const {
  const Rig& rig = body_->rig();
  const JointSet& set = rig.jointSet();
  const int jointCount = rig.jointCount();
  const auto& capsules = body_->capsules();
  const int capsuleCount = body_->capsuleCount();
  work.joints.resize(static_cast<std::size_t>(jointCount));
  work.globals.resize(static_cast<std::size_t>(jointCount));
  rig.toPositions(pose, work.joints, work.globals);
  work.capsuleA.resize(static_cast<std::size_t>(capsuleCount));
  work.capsuleB.resize(static_cast<std::size_t>(capsuleCount));
  for (int c = 0; c < capsuleCount; ++c) {
    work.capsuleA[static_cast<std::size_t>(c)] =
        capsules[static_cast<std::size_t>(c)].a.at(work.joints);
    work.capsuleB[static_cast<std::size_t>(c)] =
        capsules[static_cast<std::size_t>(c)].b.at(work.joints);
  }

  const auto pointCount = static_cast<Eigen::Index>(data.points.size);
  const bool freeSpace =
      data.silhouette != nullptr && !data.silhouette->empty() && options_.freeSpaceWeight > 0.0;
  const int samples = options_.axisSamples;
  const Eigen::Index sampleRows = freeSpace ? capsuleCount * samples : 0;
  const bool temporal = !data.previousJoints.empty() && options_.temporalWeight > 0.0;
  assert(!temporal || static_cast<int>(data.previousJoints.size()) == jointCount);
  const Eigen::Index temporalRows = temporal ? 3 * jointCount : 0;
  const auto limitRows = static_cast<Eigen::Index>(limitedJoints_.size());
  const Eigen::Index rows = pointCount + sampleRows + temporalRows + limitRows;
  const int parameters = parameterCount();
  work.error.setZero(rows);
  work.weight.setZero(rows);
  if (withJacobian) work.jacobian.setZero(rows, parameters);

  // Adds coefficient * d(position of joint)/d(parameters) . gradient to a Jacobian row: the root
  // translation moves every joint; a rotation at an ancestor k (or the joint itself) moves it by
  // omega x (p - p_k), whose dot product with g is omega . ((p - p_k) x g).
  auto addJointGradient = [&](Eigen::Index row, int joint, double coefficient,
                              const Eigen::Vector3d& gradient) {
    auto jrow = work.jacobian.row(row);
    jrow.head<3>() += coefficient * gradient.transpose();
    const Eigen::Vector3d p = work.joints[static_cast<std::size_t>(joint)].cast<double>();
    for (int k = set.parent(joint); k >= 0; k = set.parent(k)) {
      const int index = parameterOf_[static_cast<std::size_t>(k)];
      const Eigen::Vector3d lever = p - work.joints[static_cast<std::size_t>(k)].cast<double>();
      jrow.segment<3>(3 + 3 * index) += coefficient * lever.cross(gradient).transpose();
    }
  };
  auto addCapsuleGradient = [&](Eigen::Index row, const BodyCapsule& capsule, double s,
                                const Eigen::Vector3d& gradient) {
    const double wa = 1.0 - s, wb = s;
    addJointGradient(row, capsule.a.first, wa * (1.0 - capsule.a.t), gradient);
    addJointGradient(row, capsule.a.second, wa * capsule.a.t, gradient);
    addJointGradient(row, capsule.b.first, wb * (1.0 - capsule.b.t), gradient);
    addJointGradient(row, capsule.b.second, wb * capsule.b.t, gradient);
  };

  FitCost cost;
  // Data: each point's distance to the surface of its nearest capsule.
  const double pointScale = pointCount > 0 ? 1.0 / static_cast<double>(pointCount) : 0.0;
  const double delta = options_.huberMetres;
  double dataCost = 0.0, surfaceSum = 0.0;
  std::int64_t inliers = 0, unexplained = 0;
  const auto unexplainedBeyond = static_cast<float>(options_.unexplainedMetres);
#pragma omp parallel for schedule(static) reduction(+ : dataCost, surfaceSum, inliers, unexplained) if (pointCount > 1024)
  for (Eigen::Index i = 0; i < pointCount; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Eigen::Vector3f point(data.points.x[iu], data.points.y[iu], data.points.z[iu]);
    int best = -1;
    AxisProjection bestProjection;
    float bestDistance = std::numeric_limits<float>::infinity();
    for (int c = 0; c < capsuleCount; ++c) {
      const AxisProjection projection =
          projectOntoAxis(point, work.capsuleA[static_cast<std::size_t>(c)],
                          work.capsuleB[static_cast<std::size_t>(c)]);
      const float surface = projection.axisDistance - capsules[static_cast<std::size_t>(c)].radius;
      if (surface < bestDistance) {
        bestDistance = surface;
        best = c;
        bestProjection = projection;
      }
    }
    if (!(std::abs(bestDistance) <= unexplainedBeyond)) ++unexplained;
    if (best < 0 || std::abs(bestDistance) > options_.outlierMetres ||
        bestProjection.axisDistance < 1e-6F)
      continue;
    const double e = bestDistance;
    work.error[i] = e;
    work.weight[i] = pointScale * huberWeight(e, delta);
    dataCost += pointScale * huberCost(e, delta);
    surfaceSum += std::abs(e);
    ++inliers;
    if (withJacobian) {
      const Eigen::Vector3d normal =
          ((point - bestProjection.nearest) / bestProjection.axisDistance).cast<double>();
      addCapsuleGradient(i, capsules[static_cast<std::size_t>(best)], bestProjection.s, -normal);
    }
  }
  cost.data = dataCost;
  cost.inliers = inliers;
  cost.meanSurfaceMetres = inliers > 0 ? surfaceSum / static_cast<double>(inliers) : 0.0;
  cost.unexplainedFraction =
      pointCount > 0 ? static_cast<double>(unexplained) / static_cast<double>(pointCount) : 0.0;

  // Free space: axis samples inside the silhouette, unless something nearer hides them: where
  // the depth image reads a surface well in front of a sample, and in front of the whole person
  // (an occluder stands between the camera and the person), the camera did not see past it.
  float nearestPoint = std::numeric_limits<float>::infinity();
  if (data.depth != nullptr) {
    for (std::size_t i = 0; i < data.points.size; ++i)
      nearestPoint = std::min(nearestPoint, data.points.z[i]);
  }
  const auto hiddenBehind = [&](const Eigen::Vector3f& q, float radius) {
    if (data.depth == nullptr || data.depth->empty() || !(q.z() > 0.0F)) return false;
    const Eigen::Vector2d uv = data.depth->intrinsics().project(q);
    const auto u = static_cast<int>(std::lround(uv.x()));
    const auto v = static_cast<int>(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= data.depth->width() || v >= data.depth->height()) return false;
    const std::uint16_t millimetres = data.depth->at(u, v);
    const double reading = 0.001 * static_cast<double>(millimetres);
    // Between the capsule's front and its axis the reading may be the body itself.
    const double front = static_cast<double>(q.z()) - static_cast<double>(radius);
    const double nearer = std::min(front, static_cast<double>(nearestPoint));
    if (millimetres == 0 || !(reading < nearer - options_.occluderMarginMetres)) return false;
    if (data.floor) {
      const Eigen::Vector3d seen = q.cast<double>() * (reading / static_cast<double>(q.z()));
      const Eigen::Vector4d& plane = data.floor->cast<double>();
      if (std::abs(plane.head<3>().dot(seen) + plane[3]) < options_.floorBandMetres) return false;
    }
    return true;
  };
  Eigen::Index row = pointCount;
  if (freeSpace) {
    const double scale = options_.freeSpaceWeight / static_cast<double>(sampleRows);
    std::int64_t outside = 0;
    for (int c = 0; c < capsuleCount; ++c) {
      for (int k = 0; k < samples; ++k, ++row) {
        const double s = static_cast<double>(k) / static_cast<double>(samples - 1);
        const Eigen::Vector3f q =
            (1.0F - static_cast<float>(s)) * work.capsuleA[static_cast<std::size_t>(c)] +
            static_cast<float>(s) * work.capsuleB[static_cast<std::size_t>(c)];
        Eigen::Vector3f gradient;
        if (hiddenBehind(q, capsules[static_cast<std::size_t>(c)].radius))
          continue;  // no residual: its row stays zero
        const float e = data.silhouette->distance(q, withJacobian ? &gradient : nullptr);
        if (e > 0.02F) ++outside;
        work.error[row] = e;
        work.weight[row] = scale;
        cost.freeSpace += 0.5 * scale * static_cast<double>(e) * static_cast<double>(e);
        if (withJacobian && e > 0.0F)
          addCapsuleGradient(row, capsules[static_cast<std::size_t>(c)], s,
                             gradient.cast<double>());
      }
    }
    cost.outsideFraction = static_cast<double>(outside) / static_cast<double>(sampleRows);
  }

  // Temporal: joints near the previous frame's.
  if (temporal) {
    const double scale = options_.temporalWeight / static_cast<double>(jointCount);
    for (int j = 0; j < jointCount; ++j) {
      const Eigen::Vector3d d = (work.joints[static_cast<std::size_t>(j)] -
                                 data.previousJoints[static_cast<std::size_t>(j)])
                                    .cast<double>();
      for (int axis = 0; axis < 3; ++axis, ++row) {
        work.error[row] = d[axis];
        work.weight[row] = scale;
        cost.temporal += 0.5 * scale * d[axis] * d[axis];
        if (withJacobian) addJointGradient(row, j, 1.0, Eigen::Vector3d::Unit(axis));
      }
    }
  }

  // Joint limits: a local rotation beyond its limit. A step omega at the joint turns its local
  // rotation by G(parent)^T omega on the left, which changes the angle by axis . that.
  for (std::size_t l = 0; l < limitedJoints_.size(); ++l, ++row) {
    const int joint = limitedJoints_[l];
    Eigen::Vector3d axis;
    const double angle = rotationAngle(pose.localRotations[static_cast<std::size_t>(joint)], &axis);
    const double excess = angle - static_cast<double>(limitRadians_[l]);
    if (excess <= 0.0) continue;
    const double scale = options_.jointLimitWeight;
    work.error[row] = excess;
    work.weight[row] = scale;
    cost.jointLimits += 0.5 * scale * excess * excess;
    if (withJacobian) {
      const int parent = set.parent(joint);
      const Eigen::Vector3d worldAxis =
          (work.globals[static_cast<std::size_t>(parent)].cast<double>() * axis);
      const int index = parameterOf_[static_cast<std::size_t>(joint)];
      work.jacobian.row(row).segment<3>(3 + 3 * index) = worldAxis.transpose();
    }
  }
  return cost;
}

LocalPose ArticulatedFitter::applyStep(const LocalPose& pose, const Eigen::VectorXd& delta) const {
  assert(delta.size() == parameterCount());
  const Rig& rig = body_->rig();
  std::vector<Eigen::Vector3f> joints(static_cast<std::size_t>(rig.jointCount()));
  std::vector<Eigen::Quaternionf> globals(static_cast<std::size_t>(rig.jointCount()));
  rig.toPositions(pose, joints, globals);
  LocalPose out = pose;
  out.rootTranslation += delta.head<3>().cast<float>();
  for (std::size_t a = 0; a < articulated_.size(); ++a) {
    const int joint = articulated_[a];
    const Eigen::Vector3d omega = delta.segment<3>(3 + 3 * static_cast<Eigen::Index>(a));
    const int parent = rig.jointSet().parent(joint);
    const Eigen::Vector3d local =
        parent < 0
            ? omega
            : Eigen::Vector3d(globals[static_cast<std::size_t>(parent)].conjugate().cast<double>() *
                              omega);
    auto& rotation = out.localRotations[static_cast<std::size_t>(joint)];
    rotation = (rotationFromVector(local) * rotation).normalized();
  }
  return out;
}

void ArticulatedFitter::linearise(const LocalPose& pose, const FitFrameData& data,
                                  Eigen::VectorXd& residuals, Eigen::MatrixXd& jacobian) const {
  Workspace work;
  linearisation(pose, data, work, true);
  // Rows scaled by the square root of their term's weight (robust weights left out), so that
  // half the sum of squares is the cost wherever the data term is quadratic.
  Eigen::VectorXd scale(work.error.size());
  const Eigen::Index points = static_cast<Eigen::Index>(data.points.size);
  for (Eigen::Index r = 0; r < scale.size(); ++r) {
    double w = work.weight[r];
    if (r < points && w > 0.0) w /= huberWeight(work.error[r], options_.huberMetres);
    scale[r] = std::sqrt(w);
  }
  residuals = scale.cwiseProduct(work.error);
  jacobian = scale.asDiagonal() * work.jacobian;
}

FitCost ArticulatedFitter::evaluate(const LocalPose& pose, const FitFrameData& data) const {
  Workspace work;
  return linearisation(pose, data, work, false);
}

PoseFit ArticulatedFitter::fit(const LocalPose& start, const FitFrameData& data) const {
  Workspace work, trial;
  PoseFit result;
  result.pose = start;
  result.cost = linearisation(result.pose, data, work, true);
  const int n = parameterCount();
  double damping = 1e-3;
  Eigen::MatrixXd hessian(n, n);
  Eigen::VectorXd gradient(n);
  for (int iteration = 0; iteration < options_.maxIterations; ++iteration) {
    // Gauss-Newton normal equations of the weighted residuals.
    const Eigen::VectorXd sqrtWeight = work.weight.cwiseSqrt();
    work.jacobian = sqrtWeight.asDiagonal() * work.jacobian;
    hessian.setZero();
    hessian.selfadjointView<Eigen::Lower>().rankUpdate(work.jacobian.transpose());
    hessian = hessian.selfadjointView<Eigen::Lower>();
    gradient = work.jacobian.transpose() * sqrtWeight.cwiseProduct(work.error);
    bool accepted = false;
    double previous = result.cost.total();
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      Eigen::MatrixXd system = hessian;
      system.diagonal() += damping * hessian.diagonal() + Eigen::VectorXd::Constant(n, 1e-9);
      const Eigen::VectorXd step = -system.ldlt().solve(gradient);
      if (!step.allFinite()) break;
      LocalPose candidate = applyStep(result.pose, step);
      const FitCost candidateCost = linearisation(candidate, data, trial, false);
      if (candidateCost.total() < previous) {
        result.pose = std::move(candidate);
        damping = std::max(damping / 3.0, 1e-7);
        accepted = true;
      } else {
        damping *= 4.0;
      }
    }
    result.iterations = iteration + 1;
    if (!accepted) break;
    result.cost = linearisation(result.pose, data, work, true);
    if (previous - result.cost.total() < options_.relativeTolerance * previous) break;
  }
  result.joints = body_->rig().toPositions(result.pose);
  return result;
}

}  // namespace segue
