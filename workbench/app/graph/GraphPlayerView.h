#pragma once
// The graph player's 3D view: the pose being played, solid, and the poses each candidate edge
// of the coming branch point would play next, ghosted in the candidate's colour and moved so
// that their root joint meets the current one (what differs is then the pose, not where the
// clip was recorded). With the person's clouds loaded it shows the captured person instead,
// coloured by depth or by the bone each point is bound to; within the smoothed frames around a
// seam the cloud and the skeleton are posed onto the walk's smoothed pose
// (docs/cloud-animation.md).

#include <QColor>
#include <QWidget>

#include <cstdint>
#include <memory>
#include <vector>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "graph/PlayerClouds.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/render/CameraFollow.h"

class QVTKOpenGLNativeWidget;
class vtkActor;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace segue::app {

enum class PlayerShows : std::uint8_t {
  Skeleton,     // the skeleton alone
  CloudDepth,   // the person's cloud coloured by depth, and the skeleton
  CloudBones,   // the cloud coloured by the bone each point is bound to (its nearest bone's
                // colour blended toward the next one's by weight: joints show the blend)
  CloudCamera,  // the cloud in the camera's colours, where a capture's colour is registered to
                // its depth (by depth elsewhere)
};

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
  // The same, posed onto `smoothedPose` (the walk's pose near a seam; empty: as captured).
  void showPose(int clip, std::int64_t frame, std::vector<Eigen::Vector3f> smoothedPose);
  // The clouds of the graph's clips (clip k: clouds[k]); empty: none loaded.
  void setClouds(std::vector<PlayerCloudClip> clouds);
  void setShows(PlayerShows shows);
  PlayerShows shows() const { return shows_; }
  // Points of the cloud drawn for the current frame (0 when none), and whether it was posed.
  std::int64_t cloudPointCount() const;
  bool cloudPosed() const { return cloudPosed_; }
  // Whether the cloud drawn for the current frame took the camera's colours.
  bool cloudInCameraColour() const { return cloudInCameraColour_; }
  void setGhosts(std::vector<GhostPose> ghosts);

  int ghostCount() const { return static_cast<int>(ghosts_.size()); }
  const std::vector<GhostPose>& ghosts() const { return ghosts_; }
  // Joints drawn for the current pose (0 when none).
  std::int64_t poseJointCount() const;
  // How far the shown figure reaches from the view's centre (1: the view's edge; 0 when none).
  double figureViewExtent() const;
  QVTKOpenGLNativeWidget* vtkWidget() const { return vtkWidget_; }

  QSize sizeHint() const override { return {220, 200}; }

 private:
  void updateActors();
  void placeCamera();

  QVTKOpenGLNativeWidget* vtkWidget_ = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkRenderer> renderer_;
  // The cloud of the current frame into `cloudPoints_` (posed when a smoothed pose is set);
  // false when there is none to show.
  bool gatherCloud();

  vtkSmartPointer<vtkActor> pose_;
  vtkSmartPointer<vtkActor> cloud_;
  std::vector<PlayerCloudClip> clouds_;
  std::vector<Eigen::Vector3f> cloudPoints_;
  std::vector<Eigen::Vector3f> smoothedPose_;
  PlayerShows shows_ = PlayerShows::Skeleton;
  bool cloudPosed_ = false;
  bool cloudInCameraColour_ = false;
  std::unique_ptr<render::WalkPointColours> cameraColours_;  // of clouds_, by clip
  std::vector<vtkSmartPointer<vtkActor>> ghostActors_;
  std::vector<std::shared_ptr<const SkeletonTrack>> tracks_;
  std::vector<GhostPose> ghosts_;
  std::vector<Eigen::Vector3f> shifted_;  // a ghost's joints moved to the current root
  int clip_ = -1;
  std::int64_t frame_ = 0;
  bool cameraPlaced_ = false;
  render::CameraFollow follow_;   // moves with the figure, keeping all of it in view
  Eigen::AlignedBox3f shownBox_;  // the figure (and its cloud) as last shown
};

}  // namespace segue::app
