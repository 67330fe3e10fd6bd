#include "graph/MotionGraphView.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPathStroker>

#include <algorithm>
#include <cmath>
#include <limits>

#include "graph/MotionGraphColours.h"

namespace segue::app {

namespace {

constexpr double kTopMargin = 8.0;
constexpr double kLegendHeight = 20.0;
constexpr double kSideMargin = 10.0;
constexpr double kHitDistance = 6.0;          // pixels from an edge that still count as on it
constexpr double kMostPixelsPerFrame = 40.0;  // zooming in stops here
constexpr double kKeyZoomStep = 1.25;

double distanceToSegment(QPointF p, QPointF a, QPointF b) {
  const QPointF ab = b - a;
  const double length2 = QPointF::dotProduct(ab, ab);
  double t = length2 > 0.0 ? QPointF::dotProduct(p - a, ab) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const QPointF d = p - (a + t * ab);
  return std::hypot(d.x(), d.y());
}

double distanceToPolyline(QPointF p, const std::vector<QPointF>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < points.size(); ++k)
    best = std::min(best, distanceToSegment(p, points[k - 1], points[k]));
  if (points.size() == 1) best = std::hypot(p.x() - points[0].x(), p.y() - points[0].y());
  return best;
}

// An arrowhead at `tip`, pointing along the path's direction there.
void drawArrowHead(QPainter& painter, const QPainterPath& path, const QColor& colour, double size) {
  const QPointF tip = path.pointAtPercent(1.0);
  const QPointF before = path.pointAtPercent(std::max(0.0, 1.0 - 6.0 / path.length()));
  QPointF direction = tip - before;
  const double length = std::hypot(direction.x(), direction.y());
  if (length <= 0.0) return;
  direction /= length;
  const QPointF normal(-direction.y(), direction.x());
  QPolygonF head;
  head << tip << tip - size * direction + 0.5 * size * normal
       << tip - size * direction - 0.5 * size * normal;
  painter.setPen(Qt::NoPen);
  painter.setBrush(colour);
  painter.drawPolygon(head);
}

}  // namespace

MotionGraphView::MotionGraphView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void MotionGraphView::setResult(std::shared_ptr<const MotionGraphResult> result) {
  result_ = std::move(result);
  selected_ = -1;
  hovered_ = -1;
  candidates_.clear();
  picked_ = -1;
  layoutGraph();
  update();
}

void MotionGraphView::clear() {
  setResult(nullptr);
}

const MotionGraph* MotionGraphView::graph() const {
  return result_ && result_->status ? &result_->graph : nullptr;
}

void MotionGraphView::setSelectedEdge(int edge) {
  selected_ = edge;
  update();
}

void MotionGraphView::setPlayhead(int clip, std::int64_t frame) {
  playClip_ = clip;
  playFrame_ = frame;
  update();
}

void MotionGraphView::setCandidates(std::vector<int> candidates, int picked) {
  candidates_ = std::move(candidates);
  picked_ = picked;
  update();
}

double MotionGraphView::frameX(std::int64_t frame) const {
  return left_ + static_cast<double>(frame) * pixelsPerFrame_;
}

QRectF MotionGraphView::barRect(int clip) const {
  const MotionGraph& g = result_->graph;
  const double top = rowTop_[static_cast<std::size_t>(clip)];
  const double rowHeight = rowTop_[static_cast<std::size_t>(clip) + 1] - top;
  // Under the clip's caption line, a little below the middle of what is left: self-loop
  // arcs rise over the bar, transitions leave from its lower or upper edge.
  const double caption = captionHeight();
  const double y = top + caption + 0.55 * (rowHeight - caption) - 0.5 * barHeight_;
  const std::int64_t frames = g.clips()[static_cast<std::size_t>(clip)].frameCount;
  return {left_, y, static_cast<double>(frames) * pixelsPerFrame_, barHeight_};
}

QPointF MotionGraphView::framePosition(int clip, std::int64_t frame) const {
  if (graph() == nullptr || clip < 0 || clip >= static_cast<int>(graph()->clips().size())) {
    return {};
  }
  return {frameX(frame) + 0.5 * pixelsPerFrame_, barRect(clip).center().y()};
}

void MotionGraphView::layoutGraph() {
  nodeBoxes_.clear();
  edgePaths_.clear();
  edgeSamples_.clear();
  edgeLabels_.clear();
  rowTop_.clear();
  if (graph() == nullptr) return;
  const MotionGraph& g = *graph();
  const int clips = static_cast<int>(g.clips().size());
  std::int64_t longest = 1;
  for (const MotionGraphClip& clip : g.clips())
    longest = std::max(longest, clip.frameCount);
  clampView();
  const double fit = std::max(0.05, (width() - 2.0 * kSideMargin) / static_cast<double>(longest));
  pixelsPerFrame_ = fit * zoom_;
  left_ = kSideMargin - firstFrame_ * pixelsPerFrame_;
  const double rowHeight = std::max(
      captionHeight() + 24.0, (height() - kTopMargin - kLegendHeight) / static_cast<double>(clips));
  for (int c = 0; c <= clips; ++c)
    rowTop_.push_back(kTopMargin + c * rowHeight);
  barHeight_ = std::clamp(0.2 * rowHeight, 8.0, 18.0);

  for (const GraphNode& node : g.nodes()) {
    const QRectF bar = barRect(node.clip);
    const double x0 = frameX(node.firstFrame) + 1.0;
    const double x1 = frameX(node.lastFrame + 1) - 1.0;
    nodeBoxes_.emplace_back(QPointF(x0, bar.top()), QPointF(std::max(x0 + 1.0, x1), bar.bottom()));
  }
  std::vector<QRectF> placed = captionBoxes();  // cost labels keep off these and each other
  for (const GraphEdge& edge : g.edges()) {
    QPainterPath path;
    const QRectF source = barRect(edge.sourceClip);
    const QRectF target = barRect(edge.targetClip);
    const double xs = frameX(edge.sourceFrame) + 0.5 * pixelsPerFrame_;
    // The frame played next: where the edge lands.
    const double xt = frameX(edge.targetFrame + 1) + 0.5 * pixelsPerFrame_;
    QPointF label;
    if (edge.kind == EdgeKind::Continuation) {
      const double x = frameX(edge.sourceFrame + 1);
      path.moveTo(x - 3.0, source.top() + 2.0);
      path.lineTo(x + 2.0, source.center().y());
      path.lineTo(x - 3.0, source.bottom() - 2.0);
      label = {x, source.bottom() + 8.0};
    } else if (edge.sourceClip == edge.targetClip) {
      // Within one clip: over the bar for a self-loop, under it for any other jump.
      const bool over = edge.kind == EdgeKind::SelfLoop;
      // Over the bar an arc stays under the caption line; under it, in the upper part of the
      // gap to the next row.
      const double room = over ? source.top() - rowTop_[static_cast<std::size_t>(edge.sourceClip)] -
                                     captionHeight() - 4.0
                               : 0.35 * rowHeight;
      const double rise = std::min(room, std::max(14.0, 0.45 * std::abs(xs - xt))) / 0.75;
      const double y = over ? source.top() : source.bottom();
      const double sign = over ? -1.0 : 1.0;
      path.moveTo(xs, y);
      path.cubicTo(xs, y + sign * rise, xt, y + sign * rise, xt, y);
      label = path.pointAtPercent(0.5);
    } else {
      const bool down = target.center().y() > source.center().y();
      const QPointF from(xs, down ? source.bottom() : source.top());
      const QPointF to(xt, down ? target.top() : target.bottom());
      const double dy = to.y() - from.y();
      path.moveTo(from);
      // Downward edges bow to the right, upward ones to the left: the two directions of a
      // clip pair (often near the same frames) stay apart.
      const double bow = down ? 14.0 : -14.0;
      path.cubicTo(from.x() + bow, from.y() + 0.45 * dy, to.x() + bow, to.y() - 0.45 * dy, to.x(),
                   to.y());
      // Labels apart too: the two directions of a pair meet near the middle.
      label = path.pointAtPercent(0.35);
    }
    std::vector<QPointF> samples;
    for (int k = 0; k <= 32; ++k)
      samples.push_back(path.pointAtPercent(k / 32.0));
    edgePaths_.push_back(path);
    edgeSamples_.push_back(std::move(samples));
    if (edge.kind != EdgeKind::Continuation) label = freeLabelPosition(path, label, placed);
    edgeLabels_.push_back(label);
  }
}

void MotionGraphView::clampView() {
  if (graph() == nullptr) return;
  std::int64_t longest = 1;
  for (const MotionGraphClip& clip : graph()->clips())
    longest = std::max(longest, clip.frameCount);
  const double span = std::max(1.0, width() - 2.0 * kSideMargin);
  const double fit = std::max(0.05, span / static_cast<double>(longest));
  zoom_ = std::clamp(zoom_, 1.0, std::max(1.0, kMostPixelsPerFrame / fit));
  const double visibleFrames = span / (fit * zoom_);
  firstFrame_ =
      std::clamp(firstFrame_, 0.0, std::max(0.0, static_cast<double>(longest) - visibleFrames));
}

void MotionGraphView::zoomBy(double factor, double anchorX) {
  if (graph() == nullptr || !(factor > 0.0)) return;
  const double anchorFrame = (anchorX - left_) / pixelsPerFrame_;
  const double before = pixelsPerFrame_ / zoom_;  // the fitted scale
  zoom_ *= factor;
  clampView();
  firstFrame_ = anchorFrame - (anchorX - kSideMargin) / (before * zoom_);
  layoutGraph();
  update();
}

void MotionGraphView::panBy(double pixels) {
  if (graph() == nullptr) return;
  firstFrame_ -= pixels / pixelsPerFrame_;
  layoutGraph();
  update();
}

void MotionGraphView::resetZoom() {
  zoom_ = 1.0;
  firstFrame_ = 0.0;
  layoutGraph();
  update();
}

std::vector<QRectF> MotionGraphView::captionBoxes() const {
  std::vector<QRectF> boxes;
  if (graph() == nullptr) return boxes;
  const QFontMetricsF metrics(font());
  const QFontMetricsF smallMetrics(smallFont());
  const MotionGraph& g = *graph();
  for (std::size_t c = 0; c < g.clips().size(); ++c) {
    const QString name = QString::fromStdString(g.clips()[c].name);
    const std::int64_t frames = g.clips()[c].frameCount;
    const QString detail =
        tr("%1 frames, %2 s").arg(frames).arg(frames / g.clips()[c].fps, 0, 'f', 1);
    const double detailWidth = metrics.horizontalAdvance(name) + 8.0;
    boxes.emplace_back(kSideMargin - 3.0, rowTop_[c] + 1.0,
                       detailWidth + smallMetrics.horizontalAdvance(detail) + 6.0,
                       metrics.height() + 2.0);
  }
  return boxes;
}

QRectF MotionGraphView::costLabelBox(QPointF centre) const {
  const QFontMetricsF metrics(smallFont());
  QRectF box(0.0, 0.0, metrics.horizontalAdvance(QStringLiteral("9: 0.00")) + 6.0,
             metrics.height() + 1.0);
  box.moveCenter(centre);
  return box;
}

std::vector<QRectF> MotionGraphView::costLabelBoxes() const {
  std::vector<QRectF> boxes;
  if (graph() == nullptr) return boxes;
  for (std::size_t e = 0; e < edgeLabels_.size(); ++e) {
    if (graph()->edges()[e].kind != EdgeKind::Continuation)
      boxes.push_back(costLabelBox(edgeLabels_[e]));
  }
  return boxes;
}

QPointF MotionGraphView::freeLabelPosition(const QPainterPath& path, QPointF preferred,
                                           std::vector<QRectF>& placed) const {
  // Cost labels of edges that run close together would cover each other: slide a label along
  // its edge to the first place where it is clear of those already placed.
  QRectF box = costLabelBox(preferred);
  auto clear = [&placed](const QRectF& candidate) {
    return std::none_of(placed.begin(), placed.end(),
                        [&candidate](const QRectF& other) { return other.intersects(candidate); });
  };
  // Along the edge outward from the middle (0.5, 0.525, 0.475, ...), on it, then just under
  // and just over it.
  const double offsets[] = {0.0, box.height(), -box.height()};
  for (const double offset : offsets) {
    if (clear(box)) break;
    for (int step = 0; step <= 32; ++step) {
      const double t = 0.5 + (step % 2 == 0 ? -1.0 : 1.0) * 0.025 * ((step + 1) / 2);
      const QRectF moved = costLabelBox(path.pointAtPercent(t) + QPointF(0.0, offset));
      if (clear(moved)) {
        box = moved;
        break;
      }
    }
  }
  placed.push_back(box);
  return box.center();
}

QFont MotionGraphView::smallFont() const {
  QFont small = font();
  small.setPointSizeF(std::max(6.5, font().pointSizeF() - 1.5));
  return small;
}

std::optional<int> MotionGraphView::edgeAt(QPointF position) const {
  if (graph() == nullptr) return std::nullopt;
  const MotionGraph& g = *graph();
  std::optional<int> best;
  double bestDistance = kHitDistance;
  bool bestIsJump = false;
  for (std::size_t e = 0; e < edgeSamples_.size(); ++e) {
    const bool jump = g.edges()[e].kind != EdgeKind::Continuation;
    const double d = distanceToPolyline(position, edgeSamples_[e]);
    if (d > kHitDistance) continue;
    if (!best || (jump && !bestIsJump) || (jump == bestIsJump && d < bestDistance)) {
      best = static_cast<int>(e);
      bestDistance = d;
      bestIsJump = jump;
    }
  }
  return best;
}

std::optional<int> MotionGraphView::nodeAt(QPointF position) const {
  for (std::size_t n = 0; n < nodeBoxes_.size(); ++n) {
    if (nodeBoxes_[n].adjusted(-1.0, -2.0, 1.0, 2.0).contains(position)) return static_cast<int>(n);
  }
  return std::nullopt;
}

QPointF MotionGraphView::edgeAnchor(int edge) const {
  if (edge < 0 || edge >= static_cast<int>(edgePaths_.size())) return {};
  return edgePaths_[static_cast<std::size_t>(edge)].pointAtPercent(0.5);
}

void MotionGraphView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  layoutGraph();
}

void MotionGraphView::drawEdge(QPainter& painter, int e) const {
  const MotionGraph& g = *graph();
  const GraphEdge& edge = g.edges()[static_cast<std::size_t>(e)];
  const QPainterPath& path = edgePaths_[static_cast<std::size_t>(e)];
  const auto candidate = std::find(candidates_.begin(), candidates_.end(), e);
  const bool isCandidate = candidate != candidates_.end();
  const bool selected = e == selected_;
  const bool hovered = e == hovered_;
  QColor colour =
      edge.kind == EdgeKind::SelfLoop ? graphColours::selfLoop() : graphColours::transition();
  double width = 1.6;
  if (edge.kind == EdgeKind::Continuation) {
    colour = QColor(255, 255, 255, 230);
    width = 1.4;
  }
  if (isCandidate) {
    colour = graphColours::candidate(static_cast<int>(candidate - candidates_.begin()));
    width = e == picked_ ? 4.0 : 2.6;
  }
  if (selected) {
    colour = graphColours::selected();
    width = 3.6;
  }
  if (hovered) width += 1.2;
  painter.setBrush(Qt::NoBrush);
  if (selected || (isCandidate && e == picked_)) {
    painter.setPen(QPen(QColor(20, 20, 20, 150), width + 2.5, Qt::SolidLine, Qt::RoundCap));
    painter.drawPath(path);
  }
  painter.setPen(QPen(colour, width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  painter.drawPath(path);
  if (edge.kind != EdgeKind::Continuation) drawArrowHead(painter, path, colour, 5.0 + width);
}

void MotionGraphView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(250, 250, 251));
  painter.setRenderHint(QPainter::Antialiasing);
  if (graph() == nullptr) {
    painter.setPen(QColor(110, 110, 110));
    const QString text =
        result_ ? tr("no motion graph: %1").arg(QString::fromStdString(result_->status.describe()))
                : tr("no motion graph yet");
    painter.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap, text);
    return;
  }
  const MotionGraph& g = *graph();
  const QFont small = smallFont();
  const QFontMetricsF smallMetrics(small);

  // Clip rows: name, frame range, banded background.
  for (std::size_t c = 0; c < g.clips().size(); ++c) {
    const QRectF row(0.0, rowTop_[c], width(), rowTop_[c + 1] - rowTop_[c]);
    if (c % 2 == 1) painter.fillRect(row, QColor(242, 243, 246));
  }

  // Nodes.
  for (std::size_t n = 0; n < nodeBoxes_.size(); ++n) {
    const GraphNode& node = g.nodes()[n];
    const bool kept = n < result_->inLargestComponent.size() && result_->inLargestComponent[n];
    QColor fill = kept ? graphColours::clip(node.clip) : QColor(196, 196, 200);
    if (n % 2 == 1) fill = fill.lighter(118);
    painter.setPen(QPen(fill.darker(140), 1.0));
    painter.setBrush(fill);
    painter.drawRoundedRect(nodeBoxes_[n], 2.5, 2.5);
    if (!kept) {
      painter.setBrush(QBrush(QColor(150, 150, 150), Qt::BDiagPattern));
      painter.drawRoundedRect(nodeBoxes_[n], 2.5, 2.5);
    }
    const QString label = QString::number(n);
    if (smallMetrics.horizontalAdvance(label) + 4.0 < nodeBoxes_[n].width() &&
        smallMetrics.height() <= nodeBoxes_[n].height() + 2.0) {
      painter.setFont(small);
      painter.setPen(kept ? QColor(255, 255, 255) : QColor(70, 70, 70));
      painter.drawText(nodeBoxes_[n], Qt::AlignCenter, label);
    }
  }

  // Edges: plain ones first, then candidates, the selected and the hovered one on top.
  std::vector<int> order;
  for (int e = 0; e < g.edgeCount(); ++e)
    order.push_back(e);
  auto emphasis = [this](int e) {
    if (e == hovered_) return 4;
    if (e == selected_) return 3;
    if (std::find(candidates_.begin(), candidates_.end(), e) != candidates_.end()) return 2;
    return graph()->edges()[static_cast<std::size_t>(e)].kind == EdgeKind::Continuation ? 0 : 1;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&emphasis](int a, int b) { return emphasis(a) < emphasis(b); });
  for (const int e : order)
    drawEdge(painter, e);

  // Clip captions over the edges that pass them, on a light box so they stay legible; at the
  // left edge however the graph is panned.
  const std::vector<QRectF> captions = captionBoxes();
  for (std::size_t c = 0; c < g.clips().size(); ++c) {
    const QFontMetricsF metrics(font());
    const QString name = QString::fromStdString(g.clips()[c].name);
    const std::int64_t frames = g.clips()[c].frameCount;
    const QString detail =
        tr("%1 frames, %2 s").arg(frames).arg(frames / g.clips()[c].fps, 0, 'f', 1);
    const double baseline = rowTop_[c] + 2.0 + metrics.ascent();
    const double detailX = kSideMargin + metrics.horizontalAdvance(name) + 8.0;
    painter.setPen(Qt::NoPen);
    painter.setBrush(c % 2 == 1 ? QColor(242, 243, 246, 215) : QColor(250, 250, 251, 215));
    painter.drawRoundedRect(captions[c], 3.0, 3.0);
    painter.setFont(font());
    painter.setPen(QColor(35, 35, 35));
    painter.drawText(QPointF(kSideMargin, baseline), name);
    painter.setFont(small);
    painter.setPen(QColor(115, 115, 115));
    painter.drawText(QPointF(detailX, baseline), detail);
  }

  // Cost labels of the jumps (all when few, else only the emphasised ones).
  const int jumps = g.edgeCount() - g.edgeCount(EdgeKind::Continuation);
  painter.setFont(small);
  for (const int e : order) {
    const GraphEdge& edge = g.edges()[static_cast<std::size_t>(e)];
    if (edge.kind == EdgeKind::Continuation) continue;
    const auto candidate = std::find(candidates_.begin(), candidates_.end(), e);
    if (jumps > 24 && emphasis(e) < 2) continue;
    QString text = QString::number(edge.cost, 'f', 2);
    if (candidate != candidates_.end()) {
      text = QStringLiteral("%1: %2").arg(candidate - candidates_.begin() + 1).arg(text);
    }
    const QPointF at = edgeLabels_[static_cast<std::size_t>(e)];
    QRectF box(0.0, 0.0, smallMetrics.horizontalAdvance(text) + 6.0, smallMetrics.height() + 1.0);
    box.moveCenter(at);
    const QColor border =
        candidate != candidates_.end()
            ? graphColours::candidate(static_cast<int>(candidate - candidates_.begin()))
            : (e == selected_ ? graphColours::selected() : QColor(170, 170, 170));
    painter.setPen(QPen(border, 1.0));
    painter.setBrush(QColor(255, 255, 255, 225));
    painter.drawRoundedRect(box, 3.0, 3.0);
    painter.setPen(QColor(30, 30, 30));
    painter.drawText(box, Qt::AlignCenter, text);
  }

  // The player's position.
  if (playClip_ >= 0 && playClip_ < static_cast<int>(g.clips().size())) {
    const QRectF bar = barRect(playClip_);
    const double x = frameX(playFrame_) + 0.5 * pixelsPerFrame_;
    painter.setPen(QPen(QColor(15, 15, 15), 2.0));
    painter.drawLine(QPointF(x, bar.top() - 4.0), QPointF(x, bar.bottom() + 4.0));
    QPolygonF marker;
    marker << QPointF(x, bar.top() - 3.0) << QPointF(x - 5.0, bar.top() - 10.0)
           << QPointF(x + 5.0, bar.top() - 10.0);
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(15, 15, 15));
    painter.drawPolygon(marker);
  }

  if (zoom_ > 1.001) {  // how far in, and the way back
    const QString text = tr("zoom x%1, 0 fits").arg(zoom_, 0, 'f', 1);
    QRectF box(0.0, 0.0, smallMetrics.horizontalAdvance(text) + 8.0, smallMetrics.height() + 2.0);
    box.moveTopRight(QPointF(width() - 4.0, 3.0));
    painter.setPen(QPen(QColor(170, 170, 170), 1.0));
    painter.setBrush(QColor(255, 255, 255, 225));
    painter.drawRoundedRect(box, 3.0, 3.0);
    painter.setFont(small);
    painter.setPen(QColor(60, 60, 60));
    painter.drawText(box, Qt::AlignCenter, text);
  }

  // Legend.
  const double y = height() - 0.5 * kLegendHeight;
  double x = 6.0;
  auto legendLine = [&](const QColor& colour, const QString& text) {
    painter.setPen(QPen(colour, 2.5, Qt::SolidLine, Qt::RoundCap));
    painter.drawLine(QPointF(x, y), QPointF(x + 16.0, y));
    painter.setPen(QColor(60, 60, 60));
    painter.drawText(QPointF(x + 20.0, y + 0.35 * smallMetrics.height()), text);
    x += 28.0 + smallMetrics.horizontalAdvance(text);
  };
  legendLine(graphColours::selfLoop(), tr("self-loop"));
  legendLine(graphColours::transition(), tr("transition"));
  legendLine(graphColours::selected(), tr("selected"));
  painter.setPen(QPen(QColor(150, 150, 150), 1.0));
  painter.setBrush(QBrush(QColor(150, 150, 150), Qt::BDiagPattern));
  painter.drawRect(QRectF(x, y - 5.0, 16.0, 10.0));
  painter.setPen(QColor(60, 60, 60));
  const QString pruned = tr("pruned (outside the largest strongly connected component)");
  painter.drawText(QPointF(x + 20.0, y + 0.35 * smallMetrics.height()),
                   smallMetrics.elidedText(pruned, Qt::ElideRight, width() - x - 24.0));
}

void MotionGraphView::mouseMoveEvent(QMouseEvent* event) {
  if (dragFrom_) {
    panBy(event->localPos().x() - dragFrom_->x());
    dragFrom_ = event->localPos();
    return;
  }
  const int edge = edgeAt(event->localPos()).value_or(-1);
  const int node = edge < 0 ? nodeAt(event->localPos()).value_or(-1) : -1;
  if (edge != hovered_) {
    hovered_ = edge;
    update();
    emit edgeHovered(edge);
  }
  if (edge < 0 && node != hoveredNode_) emit nodeHovered(node);
  hoveredNode_ = node;
  setCursor(edge >= 0 || node >= 0 ? Qt::PointingHandCursor : Qt::ArrowCursor);
}

void MotionGraphView::mousePressEvent(QMouseEvent* event) {
  if (graph() == nullptr) return;
  if (event->button() == Qt::MiddleButton) {
    dragFrom_ = event->localPos();
    setCursor(Qt::ClosedHandCursor);
    return;
  }
  if (event->button() != Qt::LeftButton) return;
  if (const std::optional<int> edge = edgeAt(event->localPos())) {
    emit edgeClicked(*edge);
    return;
  }
  if (const std::optional<int> node = nodeAt(event->localPos())) {
    const GraphNode& n = graph()->nodes()[static_cast<std::size_t>(*node)];
    const auto frame =
        static_cast<std::int64_t>(std::floor((event->localPos().x() - left_) / pixelsPerFrame_));
    emit nodeClicked(*node, std::clamp(frame, n.firstFrame, n.lastFrame));
    return;
  }
  dragFrom_ = event->localPos();  // empty space: a pan
  setCursor(Qt::ClosedHandCursor);
}

void MotionGraphView::mouseReleaseEvent(QMouseEvent* event) {
  if (!dragFrom_) return QWidget::mouseReleaseEvent(event);
  dragFrom_.reset();
  setCursor(Qt::ArrowCursor);
}

void MotionGraphView::wheelEvent(QWheelEvent* event) {
  if (graph() == nullptr) return QWidget::wheelEvent(event);
  const QPoint delta = event->angleDelta();
  if (event->modifiers() & Qt::ShiftModifier) {  // Shift turns a vertical wheel into a pan
    panBy(delta.x() != 0 ? delta.x() : delta.y());
  } else if (delta.y() != 0) {
    zoomBy(std::pow(2.0, delta.y() / 480.0), event->position().x());  // one notch: x1.15
  } else {
    panBy(delta.x());
  }
  event->accept();
}

void MotionGraphView::keyPressEvent(QKeyEvent* event) {
  const double centre = 0.5 * width();
  switch (event->key()) {
    case Qt::Key_Plus:
    case Qt::Key_Equal:
      zoomBy(kKeyZoomStep, centre);
      return;
    case Qt::Key_Minus:
      zoomBy(1.0 / kKeyZoomStep, centre);
      return;
    case Qt::Key_0:
      resetZoom();
      return;
    default:
      QWidget::keyPressEvent(event);  // the panel's keys: the player's
  }
}

void MotionGraphView::leaveEvent(QEvent* event) {
  QWidget::leaveEvent(event);
  if (hovered_ >= 0) {
    hovered_ = -1;
    update();
    emit edgeHovered(-1);
  }
  if (hoveredNode_ >= 0) {
    hoveredNode_ = -1;
    emit nodeHovered(-1);
  }
}

}  // namespace segue::app
