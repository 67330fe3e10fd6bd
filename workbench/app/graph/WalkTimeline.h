#pragma once
// The walk the graph player has played, as a strip under the player: a block per segment in its
// clip's colour (the graph view's node colours), a tick at every seam in its edge's colour
// (self-loop or transition), and the smoothed frames either side of each seam shaded: the
// frames whose cloud is posed (docs/cloud-animation.md). Hovering a seam names its edge through
// seamHovered(); the panel reads out how far the cloud jumps there.

#include <QWidget>

#include <cstdint>
#include <vector>

#include "segue/analysis/GraphWalk.h"
#include "segue/analysis/MotionGraph.h"

namespace segue::app {

class WalkTimeline : public QWidget {
  Q_OBJECT

 public:
  explicit WalkTimeline(QWidget* parent = nullptr);

  // `graph` must outlive the strip or be replaced (null: nothing to show).
  void setWalk(const GraphWalk& walk, const MotionGraph* graph, int smoothFrames);
  void clear();

  int seamCount() const { return static_cast<int>(seams_.size()); }
  // The graph edge seam `seam` took (-1 when the graph has none: it changed since).
  int seamEdge(int seam) const { return seams_[static_cast<std::size_t>(seam)].edge; }
  // The walk frame after which seam `seam` jumps.
  std::int64_t seamFrame(int seam) const { return seams_[static_cast<std::size_t>(seam)].frame; }
  // Where seam `seam`'s tick is drawn; the seam whose tick is within a few pixels of `x`.
  double seamX(int seam) const;
  int seamAt(double x) const;
  std::int64_t frameCount() const { return frames_; }

  QSize sizeHint() const override { return {200, 22}; }
  QSize minimumSizeHint() const override { return {60, 18}; }

 signals:
  void seamHovered(int edge);  // -1: the pointer left the seams

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  struct Seam {
    std::int64_t frame = 0;
    EdgeKind kind = EdgeKind::Transition;
    int edge = -1;
  };
  double xOfFrame(double frame) const;

  const MotionGraph* graph_ = nullptr;  // the seams' edges were looked up in
  std::vector<WalkSegment> segments_;
  std::vector<Seam> seams_;
  std::int64_t frames_ = 0;
  int smoothFrames_ = 0;
  int hovered_ = -1;
};

}  // namespace segue::app
