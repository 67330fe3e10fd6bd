#pragma once
// A 3D view of one capture frame: the point cloud and each skeleton track (sensor,
// re-estimated, ground truth), toggled and coloured distinctly; a capture with a colour stream
// shows the frame's colour image as an inset. By default the segmented person is drawn light and
// shaded by depth over a dim background (which can be hidden), the camera frames the person and
// follows them while the capture plays, and a legend says what the colours measure, in units.
// Depth frames are read, segmented and turned into points on a worker; the view keeps showing
// the last frame until the new one arrives, and while scrubbing only the newest request runs.

#include <QImage>
#include <QWidget>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include <vtkNew.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "runtime/JobSlot.h"
#include "segue/capture/Capture.h"
#include "segue/cloud/PersonCloudSequence.h"
#include "segue/render/CameraFollow.h"
#include "segue/render/CaptureScene.h"
#include "segue/render/ColorMap.h"

class QComboBox;
class QLabel;
class QToolButton;
class QVTKOpenGLNativeWidget;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace segue::app {

class ColourLegend;
struct CloudContent;

class CaptureView : public QWidget {
  Q_OBJECT

 public:
  explicit CaptureView(QString title, QWidget* parent = nullptr);
  ~CaptureView() override;

  // Shows `frame` of `capture` (null clears the view).
  void showFrame(std::shared_ptr<const Capture> capture, std::int64_t frame);
  // A re-estimated track computed for this capture (not stored in it); null removes it.
  void setReestimatedTrack(std::shared_ptr<const SkeletonTrack> track);
  // Short text under the title: the frame's status ("valid", "rejected"...), empty for none.
  void setFrameNote(const QString& note, const QString& detail = {});

  // The capture's segmented person clouds, as fit accuracy measured them (null: each shown frame
  // is segmented here, seeded by its skeleton).
  void setPersonClouds(std::shared_ptr<const PersonCloudSequence> clouds);

  void setColouring(render::CloudColouring colouring);
  render::CloudColouring colouring() const { return colouring_; }
  void setCloudVisible(bool visible);
  // Only the person's points are drawn (where the frame has a person).
  void setBackgroundHidden(bool hidden);
  bool backgroundHidden() const { return backgroundHidden_; }
  // The camera frames the person and moves with them (keeping its turn and zoom) as frames
  // change; off, it frames everything and stays put.
  void setFollowPerson(bool follow);
  bool followsPerson() const { return followPerson_; }
  // The colour image inset (only for captures with a colour stream).
  void setColourVisible(bool visible);
  bool colourVisible() const { return colourVisible_; }
  // The inset as shown now: hidden, or the frame's colour image scaled to fit.
  const QLabel* colourInset() const { return colourInset_; }
  void setTrackVisible(TrackRole role, bool visible);
  bool trackVisible(TrackRole role) const;
  // Every stride-th depth pixel becomes a point (1 = all).
  void setStride(int stride);

  // Where the camera looks from, framing the whole cloud and skeletons: the workbench's own
  // view (from the sensor, a little to the side and below), or straight from the front (the
  // sensor's view), the side or the top.
  enum class CameraView { Default, Front, Side, Top };
  void setCameraView(CameraView view);

  // What the view shows now (for tests and the screenshot mode).
  std::int64_t requestedFrame() const { return requestedFrame_; }
  std::int64_t shownFrame() const { return shownFrame_; }
  bool settled() const {
    return !cloudJob_.running() && !pending_ && shownFrame_ == requestedFrame_ && !renderQueued_;
  }
  const render::CaptureScene& scene() const { return *scene_; }
  const ColourLegend& legend() const { return *legend_; }
  // The shown frame's person: their points' bounds (empty when none was found) and how many of
  // the drawn points are theirs.
  const Eigen::AlignedBox3f& personBounds() const { return personBox_; }
  std::int64_t personPointCount() const { return personPointsShown_; }
  QVTKOpenGLNativeWidget* vtkWidget() const { return vtkWidget_; }

 signals:
  // The cloud and skeletons of `frame` are on screen.
  void frameShown(std::int64_t frame);
  // The user asked to see another frame (the jump offered where a frame has nothing to show).
  void frameRequested(std::int64_t frame);

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  // Shows the colour image (null hides the inset) in the view's top-right corner.
  void showColour(const QImage& image);
  void placeColourInset();
  // Says, over the view, why a frame shows nothing (no depth and no skeleton in it), with a link
  // to the nearest frame that has a skeleton.
  void updateEmptyNote();
  void placeEmptyNote();
  void placeLegend();
  void updatePerson(const CloudContent& content);
  void updateLegend(const CloudContent& content);
  void updateCameraColouringItem();
  void requestCloud();
  void updateSkeletons();
  void updateCaption();
  // Renders once on the next turn of the event loop, however often it is asked for in this
  // one: a software-GL render of a full cloud takes tens of milliseconds, so two views
  // updated together render in two turns and input is handled in between.
  void render();
  void renderNow();

  QString title_;
  QLabel* caption_ = nullptr;
  QLabel* note_ = nullptr;
  QComboBox* colouringBox_ = nullptr;
  QToolButton* cloudButton_ = nullptr;
  QToolButton* colourButton_ = nullptr;
  QLabel* colourInset_ = nullptr;
  QLabel* emptyNote_ = nullptr;
  ColourLegend* legend_ = nullptr;
  QImage colourImage_;  // the last colour frame, unscaled, so a resize rescales it
  std::array<QToolButton*, kTrackRoles.size()> trackButtons_{};  // by TrackRole
  QVTKOpenGLNativeWidget* vtkWidget_ = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkRenderer> overlay_;  // skeletons, drawn over the cloud
  std::unique_ptr<render::CaptureScene> scene_;

  std::shared_ptr<const Capture> capture_;
  std::shared_ptr<const SkeletonTrack> reestimated_;
  std::shared_ptr<const PersonCloudSequence> personClouds_;
  std::int64_t requestedFrame_ = -1;
  std::int64_t shownFrame_ = -1;
  bool pending_ = false;  // a newer frame waits for the running cloud job
  bool cameraPlaced_ = false;
  CameraView cameraView_ = CameraView::Default;  // applied when the camera is next placed
  bool colourVisible_ = true;
  bool backgroundHidden_ = false;
  bool followPerson_ = true;
  Eigen::AlignedBox3f personBox_;  // what the camera frames (the person, else the skeleton)
  std::int64_t personPointsShown_ = 0;
  std::optional<Eigen::Vector3f> personCentre_;  // of the shown frame
  render::CameraFollow follow_;
  bool renderQueued_ = false;
  std::int64_t announcedFrame_ = -1;  // frameShown is emitted once this frame is rendered
  render::CloudColouring colouring_ = render::CloudColouring::Person;
  int stride_ = 2;
  std::optional<render::ValueRange> depthRange_;  // fixed per capture so colours do not flicker
  JobSlot cloudJob_{QStringLiteral("cloud")};
};

}  // namespace segue::app
