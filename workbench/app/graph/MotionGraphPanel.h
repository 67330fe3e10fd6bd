#pragma once
// The motion-graph view and the graph player. The graph of the open session's captures is
// built in the background from the pipeline's parameters (DistMotion window, transition and
// self-loop thresholds, minimum loop length) and rebuilt when one of them changes; a newer
// change cancels the running build. Hovering an edge reads out its clips, frames and cost;
// clicking one selects it and says so through connectionSelected(). The player plays a walk
// through the graph (the motion-graph paper's viewing system): as a branch point comes within a
// second, the candidate next motions appear as ghosted poses, and a click or a number key picks
// one. Keys while the panel has focus: Space play / pause, 1-9 pick a candidate, Esc drop the pick,
// Right one frame on.

#include <QString>
#include <QTimer>
#include <QWidget>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "graph/GraphPlayer.h"
#include "graph/GraphPlayerView.h"
#include "graph/MotionGraphJob.h"
#include "runtime/JobSlot.h"
#include "session/PipelineParameters.h"
#include "session/SessionController.h"
#include "transition/PreviewExport.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QToolButton;
class QVBoxLayout;

namespace segue::app {

class GraphPlayerView;
class MotionGraphView;
class WalkTimeline;

class MotionGraphPanel : public QWidget {
  Q_OBJECT

 public:
  MotionGraphPanel(SessionController& session, PipelineParameters& parameters,
                   QWidget* parent = nullptr);

  // Asks for a file and exports the graph (.json/.graphml/.dot).
  void chooseExport();

  MotionGraphView& view() { return *view_; }
  GraphPlayer& player() { return player_; }
  GraphPlayerView& playerView() { return *playerView_; }
  WalkTimeline& walkTimeline() { return *walkTimeline_; }
  JobSlot& job() { return job_; }
  bool settled() const { return !job_.running() && !debounce_.isActive(); }
  // The graph on display (null before the first one).
  const std::shared_ptr<const MotionGraphResult>& result() const { return result_; }
  void setRole(TrackRole role);
  void setMode(TransitionMode mode);
  // Selects an edge as a click does (-1: none).
  void selectEdge(int edge);
  int selectedEdge() const;
  const QString& readout() const { return readoutText_; }
  // While playing, the main capture view follows the player (on by default).
  void setFollowMainView(bool follow);
  // What the player shows; a cloud loads the clips' person clouds in the background first.
  void setPlayerShows(PlayerShows shows);
  JobSlot& cloudJob() { return cloudJob_; }

  // .json (docs/motion-graph.md), .graphml or .dot; .bvh or .csv: the walk the player has
  // played, stitched and smoothed with the "Smoothing frames" parameter. False with a message.
  // .ply: the played walk's person clouds, posed at its seams, a file per frame
  // (<name>_NNNNNN.ply beside `file`, in camera colour where registered) and <name>_report.json
  // (seam jumps against the naive cut, truth errors on synthetic captures), written in the
  // background (progress and cancel in the status bar). .ogv or .mp4: a video of those clouds.
  // walkCloudsExported() says how either went.
  bool exportTo(const QString& file, QString* error);
  Status exportWalk(const std::filesystem::path& path) const;
  JobSlot& cloudExportJob() { return cloudExportJob_; }
  PreviewExport& walkVideoExport() { return walkVideo_; }

  void scheduleRecompute();
  // Where the re-estimated tracks come from (see SimilarityPanel::setTrackSource).
  void setTrackSource(std::function<std::shared_ptr<const SkeletonTrack>(int capture)> source);
  void tracksChanged();

 signals:
  void computed();
  // A self-loop or transition was selected: after sourceFrame of sourceCapture, playback goes
  // on as if at targetFrame of targetCapture (the next frame shown is targetFrame + 1).
  void connectionSelected(int sourceCapture, qint64 sourceFrame, int targetCapture,
                          qint64 targetFrame);
  void walkCloudsExported(bool ok, const QString& message);

 protected:
  bool event(QEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  QWidget* buildPlayerColumn();
  void recompute();
  void showResult(std::shared_ptr<const MotionGraphResult> result);
  void showHover(int edge);
  QString describeEdge(int edge) const;
  void playerMoved();
  void loadClouds();
  void setClouds(std::vector<PlayerCloudClip> clouds);
  Status exportWalkClouds(const std::filesystem::path& file);
  // .ogv or .mp4 of the played walk's clouds from a camera turning 90 degrees about the person,
  // written a frame per event-loop turn once the clouds are loaded.
  Status exportWalkVideo(const std::filesystem::path& file);
  void startPendingVideo();
  // The walk's smoothed pose at the player's frame when it lies in a seam's smoothed run.
  std::vector<Eigen::Vector3f> seamPoseNow() const;
  void updateCandidates();

  SessionController& session_;
  PipelineParameters& parameters_;
  QComboBox* roleBox_ = nullptr;
  QComboBox* modeBox_ = nullptr;
  QToolButton* exportButton_ = nullptr;
  MotionGraphView* view_ = nullptr;
  GraphPlayerView* playerView_ = nullptr;
  WalkTimeline* walkTimeline_ = nullptr;
  QToolButton* playButton_ = nullptr;
  QToolButton* stepButton_ = nullptr;
  QCheckBox* followBox_ = nullptr;
  QComboBox* showsBox_ = nullptr;
  std::vector<PlayerCloudClip> clouds_;  // of result_'s clips; empty until loaded
  // Cloud jumps of the edges hovered so far (two nearest-neighbour searches each), for the
  // smoothing frames they were worked out with; cleared with the clouds.
  struct HoveredJump {
    int smoothFrames = 0;
    std::optional<SeamCloudJump> jump;
  };
  std::map<int, HoveredJump> hoveredJumps_;
  QLabel* playerStatus_ = nullptr;
  QVBoxLayout* candidateLayout_ = nullptr;
  std::vector<QToolButton*> candidateButtons_;
  QLabel* readout_ = nullptr;
  QLabel* summary_ = nullptr;
  QString readoutText_;
  std::shared_ptr<const MotionGraphResult> result_;
  std::vector<int> shownCandidates_;
  std::function<std::shared_ptr<const SkeletonTrack>(int capture)> trackSource_;
  GraphPlayer player_;
  QTimer debounce_;
  JobSlot job_{QStringLiteral("motion graph")};
  JobSlot cloudJob_{QStringLiteral("person clouds")};
  JobSlot cloudExportJob_{QStringLiteral("walk clouds export")};
  struct PendingVideo {
    GraphWalk walk;
    std::filesystem::path file;
  };
  std::optional<PendingVideo> pendingVideo_;  // waits for the clouds
  PreviewExport walkVideo_;
};

}  // namespace segue::app
