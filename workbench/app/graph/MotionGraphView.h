#pragma once
// A motion graph drawn clip by clip: each clip is a horizontal bar of its frames (one time
// scale for all, so lengths compare), cut into its nodes; a self-loop is an arc over its bar
// from the frame it leaves back to the frame it plays on from; a transition is a curve from
// its source frame to its target frame on another bar; continuations are the chevrons between
// the nodes of a bar. Costs label the jumps. Nodes outside the largest strongly connected
// component (those pruning removes) are greyed. Hovering names an edge, a click selects it;
// the graph player's position and its candidate edges are drawn over it. The time axis zooms
// (wheel, +/-, about the pointer) and pans (drag on empty space, Shift+wheel); 0 fits it again.
// Captions stay at the left edge, and cost labels are placed clear of them and of each other.
//
// Rows rather than a node-link layout: a node is a span of frames, and an edge leaves and
// enters at particular frames. Frame position along a bar keeps both readable, which a
// force-directed or circular layout of the nodes would not.

#include <QPainterPath>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

#include "graph/MotionGraphJob.h"

namespace segue::app {

class MotionGraphView : public QWidget {
  Q_OBJECT

 public:
  explicit MotionGraphView(QWidget* parent = nullptr);

  void setResult(std::shared_ptr<const MotionGraphResult> result);
  void clear();
  const MotionGraph* graph() const;

  void setSelectedEdge(int edge);  // -1: none
  int selectedEdge() const { return selected_; }
  int hoveredEdge() const { return hovered_; }
  // The player: its position (node -1 hides it), the candidate edges (numbered 1, 2, ... in
  // this order) and the picked one.
  void setPlayhead(int clip, std::int64_t frame);
  void setCandidates(std::vector<int> candidates, int picked);

  // What is drawn: one box per node, one item per edge (continuation chevrons included).
  int drawnNodeCount() const { return static_cast<int>(nodeBoxes_.size()); }
  int drawnEdgeCount() const { return static_cast<int>(edgePaths_.size()); }
  // The edge under a widget position (within a few pixels), if any; jumps win over the
  // continuations they cross.
  std::optional<int> edgeAt(QPointF position) const;
  std::optional<int> nodeAt(QPointF position) const;
  // A point on the drawn edge (its middle), for tests and tooltips.
  QPointF edgeAnchor(int edge) const;
  // x of a clip's frame and the vertical middle of its bar.
  QPointF framePosition(int clip, std::int64_t frame) const;

  // Zoom of the time axis: 1 fits the longest clip to the width. `anchorX` (widget x) stays on
  // the same frame; the view is kept on the clips.
  void zoomBy(double factor, double anchorX);
  void panBy(double pixels);  // positive: the graph moves right
  void resetZoom();
  double zoom() const { return zoom_; }
  // The first frame at the left margin.
  double firstVisibleFrame() const { return firstFrame_; }
  // Where the jumps' cost labels were placed (continuations have none), and the clips' captions.
  std::vector<QRectF> costLabelBoxes() const;
  std::vector<QRectF> captionBoxes() const;

  QSize sizeHint() const override { return {560, 260}; }
  QSize minimumSizeHint() const override { return {180, 120}; }

 signals:
  void edgeHovered(int edge);  // -1 when the pointer leaves every edge
  void nodeHovered(int node);  // off every edge; -1 when off every node too
  void edgeClicked(int edge);
  void nodeClicked(int node, std::int64_t frame);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void layoutGraph();
  void clampView();
  QRectF costLabelBox(QPointF centre) const;
  void drawEdge(QPainter& painter, int edge) const;
  QRectF barRect(int clip) const;
  double frameX(std::int64_t frame) const;
  QPointF freeLabelPosition(const QPainterPath& path, QPointF preferred,
                            std::vector<QRectF>& placed) const;
  QFont smallFont() const;
  double captionHeight() const { return fontMetrics().height() + 4.0; }

  std::shared_ptr<const MotionGraphResult> result_;
  // Layout, in widget coordinates, rebuilt when the data or the size change.
  double left_ = 0.0;
  double pixelsPerFrame_ = 1.0;
  double zoom_ = 1.0;
  double firstFrame_ = 0.0;
  std::optional<QPointF> dragFrom_;  // a pan in progress: where the pointer was
  std::vector<double> rowTop_;
  double barHeight_ = 14.0;
  std::vector<QRectF> nodeBoxes_;
  std::vector<QPainterPath> edgePaths_;
  std::vector<std::vector<QPointF>> edgeSamples_;  // for hit testing
  std::vector<QPointF> edgeLabels_;
  int selected_ = -1;
  int hovered_ = -1;
  int hoveredNode_ = -1;
  int playClip_ = -1;
  std::int64_t playFrame_ = 0;
  std::vector<int> candidates_;
  int picked_ = -1;
};

}  // namespace segue::app
