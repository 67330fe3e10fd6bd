#include "graph/GraphPlayer.h"

#include <algorithm>
#include <cmath>

namespace segue::app {

namespace {

constexpr std::size_t kKeptSegments = 64;  // of the walk shown; older ones are dropped

}  // namespace

GraphPlayer::GraphPlayer(QObject* parent) : QObject(parent) {
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, [this] {
    if (!step()) pause();
  });
}

void GraphPlayer::setGraph(std::shared_ptr<const MotionGraph> graph) {
  graph_ = std::move(graph);
  pick_.reset();
  walk_ = {};
  if (!graph_ || graph_->empty()) {
    pause();
    position_ = {};
    emit positionChanged(position_);
    emit pickChanged();
    return;
  }
  const GraphNode& first = graph_->nodes().front();
  moveTo({.node = 0, .clip = first.clip, .frame = first.firstFrame}, true);
  emit pickChanged();
}

bool GraphPlayer::seek(int clip, std::int64_t frame) {
  if (!graph_) return false;
  const std::optional<int> node = graph_->nodeContaining(clip, frame);
  if (!node) return false;
  pick_.reset();
  walk_ = {};
  moveTo({.node = *node, .clip = clip, .frame = frame}, true);
  emit pickChanged();
  return true;
}

int GraphPlayer::defaultEdge(int node) const {
  if (!graph_ || node < 0 || node >= graph_->nodeCount()) return -1;
  int best = -1;
  // Rank: a self-loop (the motion repeats), then the continuation, then the cheapest jump.
  auto rank = [](EdgeKind kind) {
    switch (kind) {
      case EdgeKind::SelfLoop:
        return 0;
      case EdgeKind::Continuation:
        return 1;
      case EdgeKind::Transition:
        return 2;
    }
    return 3;
  };
  for (const int e : graph_->outgoing(node)) {
    const GraphEdge& edge = graph_->edges()[static_cast<std::size_t>(e)];
    if (best < 0) {
      best = e;
      continue;
    }
    const GraphEdge& current = graph_->edges()[static_cast<std::size_t>(best)];
    if (rank(edge.kind) < rank(current.kind) ||
        (rank(edge.kind) == rank(current.kind) && edge.cost < current.cost)) {
      best = e;
    }
  }
  return best;
}

int GraphPlayer::edgeTakenAfter(int node) const {
  return pick_ && pick_->node == node ? pick_->edge : defaultEdge(node);
}

std::int64_t GraphPlayer::lookAheadFrames() const {
  if (!graph_ || position_.clip < 0) return 30;
  return std::max<std::int64_t>(
      1, std::llround(graph_->clips()[static_cast<std::size_t>(position_.clip)].fps));
}

std::optional<UpcomingBranch> GraphPlayer::upcomingBranch(std::int64_t horizonFrames) const {
  if (!graph_ || position_.node < 0) return std::nullopt;
  int node = position_.node;
  std::int64_t away = graph_->nodes()[static_cast<std::size_t>(node)].lastFrame - position_.frame;
  // Follows the default path; a bounded number of nodes (short nodes could loop forever).
  for (int hops = 0; hops < 256 && away <= horizonFrames; ++hops) {
    const std::span<const int> out = graph_->outgoing(node);
    if (out.size() >= 2) {
      UpcomingBranch branch;
      branch.node = node;
      branch.framesAway = away;
      branch.defaultEdge = defaultEdge(node);
      branch.candidates.assign(out.begin(), out.end());
      std::stable_sort(branch.candidates.begin(), branch.candidates.end(),
                       [this, &branch](int a, int b) {
                         if ((a == branch.defaultEdge) != (b == branch.defaultEdge)) {
                           return a == branch.defaultEdge;
                         }
                         return graph_->edges()[static_cast<std::size_t>(a)].cost <
                                graph_->edges()[static_cast<std::size_t>(b)].cost;
                       });
      return branch;
    }
    if (out.empty()) return std::nullopt;
    const int taken = pick_ && pick_->node == node ? pick_->edge : defaultEdge(node);
    node = graph_->edges()[static_cast<std::size_t>(taken)].target;
    away += graph_->nodes()[static_cast<std::size_t>(node)].frameCount();
  }
  return std::nullopt;
}

bool GraphPlayer::pick(int edge) {
  const std::optional<UpcomingBranch> branch = upcomingBranch(lookAheadFrames());
  if (!branch || std::find(branch->candidates.begin(), branch->candidates.end(), edge) ==
                     branch->candidates.end()) {
    return false;
  }
  pick_ = Pick{.node = branch->node, .edge = edge};
  emit pickChanged();
  return true;
}

bool GraphPlayer::pickCandidate(int k) {
  const std::optional<UpcomingBranch> branch = upcomingBranch(lookAheadFrames());
  if (!branch || k < 1 || k > static_cast<int>(branch->candidates.size())) return false;
  return pick(branch->candidates[static_cast<std::size_t>(k - 1)]);
}

void GraphPlayer::clearPick() {
  if (!pick_) return;
  pick_.reset();
  emit pickChanged();
}

std::optional<int> GraphPlayer::pickedEdge() const {
  if (!pick_) return std::nullopt;
  return pick_->edge;
}

bool GraphPlayer::step() {
  if (!graph_ || position_.node < 0) return false;
  const GraphNode& node = graph_->nodes()[static_cast<std::size_t>(position_.node)];
  if (position_.frame < node.lastFrame) {
    moveTo({.node = position_.node, .clip = position_.clip, .frame = position_.frame + 1}, false);
    return true;
  }
  const bool picked = pick_ && pick_->node == position_.node;
  const int e = edgeTakenAfter(position_.node);
  if (e < 0) {
    emit deadEnd(position_.node);
    return false;
  }
  if (picked) {
    pick_.reset();
    emit pickChanged();
  }
  const GraphEdge& edge = graph_->edges()[static_cast<std::size_t>(e)];
  const GraphNode& target = graph_->nodes()[static_cast<std::size_t>(edge.target)];
  const bool jump = edge.kind != EdgeKind::Continuation;
  if (jump) walk_.connections.push_back({.kind = edge.kind, .cost = edge.cost});
  moveTo({.node = edge.target, .clip = target.clip, .frame = edge.targetFrame + 1}, jump);
  if (jump) emit jumped(e);
  return true;
}

void GraphPlayer::moveTo(PlayerPosition position, bool newSegment) {
  position_ = position;
  if (newSegment || walk_.segments.empty()) {
    walk_.segments.push_back(
        {.clip = position.clip, .firstFrame = position.frame, .lastFrame = position.frame});
    if (walk_.segments.size() > kKeptSegments) {
      walk_.segments.erase(walk_.segments.begin());
      walk_.connections.erase(walk_.connections.begin());
    }
  } else {
    walk_.segments.back().lastFrame = position.frame;
  }
  emit positionChanged(position_);
}

void GraphPlayer::play() {
  if (!graph_ || position_.node < 0 || playing()) return;
  restartTimer();
  emit playingChanged(true);
}

void GraphPlayer::pause() {
  if (!playing()) return;
  timer_.stop();
  emit playingChanged(false);
}

void GraphPlayer::togglePlay() {
  if (playing()) {
    pause();
  } else {
    play();
  }
}

void GraphPlayer::setSpeed(double speed) {
  speed_ = std::clamp(speed, 0.1, 4.0);
  if (playing()) restartTimer();
}

void GraphPlayer::restartTimer() {
  const double fps =
      position_.clip >= 0 ? graph_->clips()[static_cast<std::size_t>(position_.clip)].fps : 30.0;
  timer_.start(static_cast<int>(std::max(5.0, 1000.0 / (fps * speed_))));
}

}  // namespace segue::app
