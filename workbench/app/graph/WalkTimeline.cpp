#include "graph/WalkTimeline.h"

#include <QMouseEvent>
#include <QPainter>

#include <algorithm>
#include <cmath>

#include "graph/MotionGraphColours.h"

namespace segue::app {

namespace {
constexpr double kMargin = 3.0;     // pixels left and right of the strip
constexpr double kSeamReach = 4.0;  // pixels either side of a tick that hover it
}  // namespace

WalkTimeline::WalkTimeline(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  setToolTip(
      tr("The played walk: its clips, and a tick at each seam (green: self-loop, red: "
         "transition); shaded: the smoothed frames, whose cloud is posed. Hover a seam "
         "for how far the cloud jumps there."));
}

void WalkTimeline::clear() {
  graph_ = nullptr;
  segments_.clear();
  seams_.clear();
  frames_ = 0;
  hovered_ = -1;
  update();
}

void WalkTimeline::setWalk(const GraphWalk& walk, const MotionGraph* graph, int smoothFrames) {
  // Called on every played frame: while the walk only grows its last segment, its seams (which
  // end the earlier segments) stay as they are.
  if (graph == graph_ && std::max(smoothFrames, 0) == smoothFrames_ && !segments_.empty() &&
      walk.segments.size() == segments_.size() &&
      std::equal(segments_.begin(), segments_.end() - 1, walk.segments.begin()) &&
      walk.segments.back().clip == segments_.back().clip &&
      walk.segments.back().firstFrame == segments_.back().firstFrame) {
    frames_ += walk.segments.back().frameCount() - segments_.back().frameCount();
    segments_.back() = walk.segments.back();
    update();
    return;
  }
  graph_ = graph;
  segments_ = walk.segments;
  seams_.clear();
  frames_ = 0;
  smoothFrames_ = std::max(smoothFrames, 0);
  for (std::size_t s = 0; s < segments_.size(); ++s) {
    frames_ += segments_[s].frameCount();
    if (s + 1 >= segments_.size() || s >= walk.connections.size()) continue;
    const WalkSegment& from = segments_[s];
    const WalkSegment& to = segments_[s + 1];
    Seam seam{frames_ - 1, walk.connections[s].kind, -1};
    if (graph != nullptr) {
      seam.edge =
          graph->findEdge(from.clip, from.lastFrame, to.clip, to.firstFrame - 1).value_or(-1);
    }
    seams_.push_back(seam);
  }
  if (hovered_ >= seamCount()) hovered_ = -1;
  update();
}

double WalkTimeline::xOfFrame(double frame) const {
  const double span = std::max(1.0, width() - 2.0 * kMargin);
  return kMargin + span * frame / std::max<double>(1.0, static_cast<double>(frames_));
}

double WalkTimeline::seamX(int seam) const {
  return xOfFrame(static_cast<double>(seams_[static_cast<std::size_t>(seam)].frame) + 1.0);
}

int WalkTimeline::seamAt(double x) const {
  int best = -1;
  double nearest = kSeamReach;
  for (int s = 0; s < seamCount(); ++s) {
    const double d = std::abs(seamX(s) - x);
    if (d <= nearest) {
      nearest = d;
      best = s;
    }
  }
  return best;
}

void WalkTimeline::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().window());
  if (frames_ <= 0) {
    painter.setPen(palette().color(QPalette::Disabled, QPalette::WindowText));
    painter.drawText(rect(), Qt::AlignCenter, tr("the played walk shows here"));
    return;
  }
  const double top = 3.0, bottom = height() - 3.0;
  std::int64_t start = 0;
  for (const WalkSegment& segment : segments_) {
    const QRectF block(
        QPointF(xOfFrame(static_cast<double>(start)), top + 3.0),
        QPointF(xOfFrame(static_cast<double>(start + segment.frameCount())), bottom - 3.0));
    painter.fillRect(block, graphColours::clip(segment.clip));
    start += segment.frameCount();
  }
  for (int s = 0; s < seamCount(); ++s) {
    const Seam& seam = seams_[static_cast<std::size_t>(s)];
    const double x = seamX(s);
    if (smoothFrames_ > 0) {
      const QRectF shade(
          QPointF(xOfFrame(static_cast<double>(seam.frame + 1 - smoothFrames_)), top),
          QPointF(xOfFrame(static_cast<double>(seam.frame + 1 + smoothFrames_)), bottom));
      painter.fillRect(shade, QColor(255, 255, 255, 70));
    }
    const QColor colour =
        seam.kind == EdgeKind::SelfLoop ? graphColours::selfLoop() : graphColours::transition();
    painter.setPen(
        QPen(s == hovered_ ? graphColours::selected() : colour, s == hovered_ ? 3.0 : 2.0));
    painter.drawLine(QPointF(x, top), QPointF(x, bottom));
  }
  // The player is at the walk's end.
  painter.setPen(QPen(palette().color(QPalette::WindowText), 1.0));
  const double end = xOfFrame(static_cast<double>(frames_));
  painter.drawLine(QPointF(end, top - 2.0), QPointF(end, bottom + 2.0));
}

void WalkTimeline::mouseMoveEvent(QMouseEvent* event) {
  const int seam = seamAt(event->pos().x());
  if (seam == hovered_) return;
  hovered_ = seam;
  update();
  emit seamHovered(seam >= 0 ? seamEdge(seam) : -1);
}

void WalkTimeline::leaveEvent(QEvent* /*event*/) {
  if (hovered_ < 0) return;
  hovered_ = -1;
  update();
  emit seamHovered(-1);
}

}  // namespace segue::app
