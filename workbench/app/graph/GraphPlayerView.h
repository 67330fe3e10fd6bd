#pragma once
// The graph player's 3D view: the pose being played, solid, and the poses each candidate edge
// of the coming branch point would play next, ghosted in the candidate's colour and moved so
// that their root joint meets the current one (what differs is then the pose, not where the
// clip was recorded). Skeletons only; the main capture view shows the cloud.

#include <QColor>
#include <QWidget>

#include <cstdint>
#include <memory>
#include <vector>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "segue/capture/SkeletonTrack.h"

class QVTKOpenGLNativeWidget;
class vtkActor;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace segue::app {

struct GhostPose {
  int clip = 0;
  std::int64_t frame = 0;
  QColor colour;
  bool picked = false;  // drawn stronger
};

class GraphPlayerView : public QWidget {
  Q_OBJECT

 public:
  explicit GraphPlayerView(QWidget* parent = nullptr);
  ~GraphPlayerView() override;

  // The track of each clip of the graph (clip k: tracks[k]); resets the camera.
  void setTracks(std::vector<std::shared_ptr<const SkeletonTrack>> tracks);
  void showPose(int clip, std::int64_t frame);  // clip -1: nothing
  void setGhosts(std::vector<GhostPose> ghosts);

  int ghostCount() const { return static_cast<int>(ghosts_.size()); }
  const std::vector<GhostPose>& ghosts() const { return ghosts_; }
  // Joints drawn for the current pose (0 when none).
  std::int64_t poseJointCount() const;
  QVTKOpenGLNativeWidget* vtkWidget() const { return vtkWidget_; }

  QSize sizeHint() const override { return {220, 200}; }

 private:
  void updateActors();
  void placeCamera();

  QVTKOpenGLNativeWidget* vtkWidget_ = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkRenderer> renderer_;
  vtkSmartPointer<vtkActor> pose_;
  std::vector<vtkSmartPointer<vtkActor>> ghostActors_;
  std::vector<std::shared_ptr<const SkeletonTrack>> tracks_;
  std::vector<GhostPose> ghosts_;
  std::vector<Eigen::Vector3f> shifted_;  // a ghost's joints moved to the current root
  int clip_ = -1;
  std::int64_t frame_ = 0;
  bool cameraPlaced_ = false;
};

}  // namespace segue::app
