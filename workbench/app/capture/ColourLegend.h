#pragma once
// The key to a 3D view's cloud colours, drawn over the view's corner: what the colours measure,
// the ramp with its ends in units, a swatch for the points outside it, and a line about what is
// shown (the person's size, why no person was found).

#include <QColor>
#include <QString>
#include <QWidget>

#include <vector>

namespace segue::app {

struct ColourKey {
  QString title;             // "person depth", "distance to the sensor skeleton"
  std::vector<QColor> ramp;  // low to high, evenly spaced
  QString low, high;         // labels at the ramp's ends, with units
  QColor swatch;             // invalid: none
  QString swatchLabel;       // "background", "0.20 m or more"
  QString footer;            // a line under it; empty for none
  bool operator==(const ColourKey&) const = default;
};

class ColourLegend : public QWidget {
  Q_OBJECT

 public:
  explicit ColourLegend(QWidget* parent = nullptr);

  // The owner shows it (an empty ramp is nothing to show).
  void setKey(ColourKey key);
  const ColourKey& key() const { return key_; }
  QSize sizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  ColourKey key_;
};

}  // namespace segue::app
