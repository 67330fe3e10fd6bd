#pragma once
// The 3D scene of an animated character: the skeleton (joints and bones) and the synthetic
// body model posed by it (capsules and ellipsoids of synth/BodyModel.h) as a simple character.
// Cheap enough to update every frame: the body is one mesh of fixed topology whose points and
// normals are rewritten from the pose. The transition preview and the offscreen animation
// export share it.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <vtkSmartPointer.h>

#include "segue/render/ColorMap.h"
#include "segue/skeleton/JointSet.h"
#include "segue/synth/BodyModel.h"

class vtkActor;
class vtkPolyData;
class vtkRenderer;

namespace segue::render {

class CharacterScene {
 public:
  // Adds its actors to `renderer`; with an `overlay` renderer (see attachOverlay) the skeleton
  // is drawn over the body so that joints inside it stay visible.
  explicit CharacterScene(vtkRenderer* renderer, vtkRenderer* overlay = nullptr);
  ~CharacterScene();
  CharacterScene(const CharacterScene&) = delete;
  CharacterScene& operator=(const CharacterScene&) = delete;

  // Poses skeleton and body by `joints` (in `set` order). The body needs every Kinect v1
  // landmark in `set` (Kinect v1 and v2 have them); otherwise only the skeleton is drawn.
  void setPose(std::span<const Eigen::Vector3f> joints, const JointSet& set);
  void clear();

  void setBodyVisible(bool visible);
  void setSkeletonVisible(bool visible);
  bool bodyVisible() const;
  bool skeletonVisible() const;
  void setSkeletonColour(Rgb colour);

  // Body primitives drawn for the last pose (0 when the set has no body), their shapes, and
  // joints of the skeleton shown.
  int bodyPrimitiveCount() const { return bodyShown_ ? kBodyPrimitiveCount : 0; }
  const std::vector<BodyPrimitive>& bodyPrimitives() const { return primitives_; }
  std::int64_t skeletonJointCount() const;
  vtkPolyData* bodyData() const;
  vtkPolyData* skeletonData() const;

  // Looks from the camera (the optical frame's origin, +y down) at the box `low`-`high`
  // (metres), turned by `azimuthDegrees` about the vertical, framing it whole.
  void frame(const Eigen::Vector3f& low, const Eigen::Vector3f& high, double azimuthDegrees = 25.0);

 private:
  void buildBodyMesh();
  void updateBody(std::span<const Eigen::Vector3f> kinectJoints);

  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkRenderer> overlay_;
  vtkSmartPointer<vtkActor> body_;
  vtkSmartPointer<vtkActor> skeleton_;
  vtkSmartPointer<vtkPolyData> bodyMesh_;
  Rgb skeletonColour_{255, 255, 255};
  BodyModel model_;
  std::vector<BodyPrimitive> primitives_;
  std::vector<Eigen::Vector3f> kinectJoints_;
  // Per Kinect v1 joint, its index in the set last posed; empty when that set has no body.
  std::vector<int> toKinect_;
  std::optional<JointSet> mappedSet_;
  bool bodyShown_ = false;
  bool bodyVisibleWanted_ = true;
};

// Points `renderer`'s camera as CharacterScene::frame does.
void frameCamera(vtkRenderer& renderer, const Eigen::Vector3f& low, const Eigen::Vector3f& high,
                 double azimuthDegrees);

// Low and high corners of the joints of `positions` (frames x joints; per axis the 0.5th and
// 99.5th percentiles, so stray sensor joints do not count), widened by the body's flesh
// (`margin` metres): the box to frame an animation with, so the camera stays put.
void animationBounds(std::span<const Eigen::Vector3f> positions, float margin, Eigen::Vector3f& low,
                     Eigen::Vector3f& high);

}  // namespace segue::render
