#pragma once
// The graph player of the motion-graph paper's viewing system: plays a walk through a motion graph
// frame by frame. At the end of each node it takes an outgoing edge: the one the user picked, else
// the default (the node's self-loop, so a motion repeats; else the clip's continuation; else the
// cheapest transition). As a branch point (a node end with several edges) comes within the
// look-ahead, its edges are offered as candidates; a pick applies when playback reaches it.
//
// Edge convention of the graph (MotionGraph.h): taking an edge after source frame s plays on
// from target frame t + 1, t being the frame matched with s.

#include <QObject>
#include <QTimer>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "segue/analysis/GraphWalk.h"
#include "segue/analysis/MotionGraph.h"

namespace segue::app {

struct PlayerPosition {
  int node = -1;  // -1: no graph
  int clip = -1;
  std::int64_t frame = 0;
  bool operator==(const PlayerPosition&) const = default;
};

// The next branch point along the default path.
struct UpcomingBranch {
  int node = -1;                // whose last frame is the branch point
  std::int64_t framesAway = 0;  // frames to play before the jump (0: the jump is next)
  std::vector<int> candidates;  // edge indices leaving the node, cheapest first, default first
  int defaultEdge = -1;         // taken without a pick
};

class GraphPlayer : public QObject {
  Q_OBJECT

 public:
  explicit GraphPlayer(QObject* parent = nullptr);

  // Starts at the first frame of node 0 (nothing when the graph is null or empty).
  void setGraph(std::shared_ptr<const MotionGraph> graph);
  const std::shared_ptr<const MotionGraph>& graph() const { return graph_; }
  const PlayerPosition& position() const { return position_; }
  // Moves to `frame` of `clip` (clamped into the node holding it). False when no node holds it.
  bool seek(int clip, std::int64_t frame);

  // The edge taken after `node` without a pick; -1 for a dead end.
  int defaultEdge(int node) const;
  // The edge playback will take at the end of `node`: the pick made for it, else the default.
  int edgeTakenAfter(int node) const;
  // The first branch point within `horizonFrames` along the default path, if any.
  std::optional<UpcomingBranch> upcomingBranch(std::int64_t horizonFrames) const;
  std::int64_t lookAheadFrames() const;  // one second at the current clip's rate

  // Picks `edge` for the upcoming branch; false when it is not one of its candidates.
  bool pick(int edge);
  // Picks the k-th candidate (1-based, as the number keys do).
  bool pickCandidate(int k);
  void clearPick();
  std::optional<int> pickedEdge() const;

  // One frame on. False at a dead end (playback then pauses).
  bool step();
  void play();
  void pause();
  void togglePlay();
  bool playing() const { return timer_.isActive(); }
  void setSpeed(double speed);

  // What has been played since setGraph or the last seek, as segments (newest last).
  const GraphWalk& walk() const { return walk_; }

 signals:
  void positionChanged(const segue::app::PlayerPosition& position);
  // An edge (not a continuation) was taken.
  void jumped(int edge);
  void pickChanged();
  void playingChanged(bool playing);
  // Playback reached a node no edge leaves.
  void deadEnd(int node);

 private:
  void moveTo(PlayerPosition position, bool newSegment);
  void restartTimer();

  std::shared_ptr<const MotionGraph> graph_;
  PlayerPosition position_;
  struct Pick {
    int node = -1;
    int edge = -1;
  };
  std::optional<Pick> pick_;
  GraphWalk walk_;
  double speed_ = 1.0;
  QTimer timer_;
};

}  // namespace segue::app

Q_DECLARE_METATYPE(segue::app::PlayerPosition)
