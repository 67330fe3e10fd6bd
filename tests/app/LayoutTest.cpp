// The window at the sizes researchers' screens have: it fits a 1280x800 laptop screen with
// every panel of the default layout, the capture and character views keep usable sizes, and no
// control row runs off its panel.
#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QDockWidget>
#include <QScreen>
#include <QSlider>
#include <QToolButton>

#include "AppTestSupport.h"
#include "WorkbenchWindow.h"
#include "capture/CaptureView.h"
#include "transition/TransitionPreviewPanel.h"

namespace segue::app {
namespace {

TEST(Layout, TheWindowFitsALaptopScreenWithEveryPanelUsable) {
  auto written = test::workbenchSession();
  ASSERT_TRUE(written.isOk()) << written.status().describe();
  auto window = test::makeTestWindow();
  ASSERT_TRUE(test::openAndSettle(*window, *written, 2));
  const QSize least = window->minimumSizeHint();
  EXPECT_LE(least.width(), 1280);
  EXPECT_LE(least.height(), 800);
  window->resize(1280, 800);
  test::settleFor(300);
  EXPECT_EQ(window->size(), QSize(1280, 800));
  // The main view keeps the room a person needs to be seen.
  EXPECT_GE(window->mainView().width(), 250);
  EXPECT_GE(window->mainView().height(), 250);
  // The scrub bar never collapses.
  auto* scrub = window->findChild<QSlider*>(QStringLiteral("frameSlider"));
  ASSERT_NE(scrub, nullptr);
  EXPECT_GE(scrub->width(), 60);
  // Every button of the transition preview lies inside it ("Export" was cut off).
  TransitionPreviewPanel& preview = window->transitionPreview();
  for (QToolButton* button : preview.findChildren<QToolButton*>()) {
    if (!button->isVisible()) continue;
    const QRect inPanel(button->mapTo(&preview, QPoint(0, 0)), button->size());
    EXPECT_TRUE(preview.rect().contains(inPanel)) << button->text().toStdString();
  }
}

// Floating the transition preview is how one looks closer at the character: the floated dock
// opens on most of the screen, and the character's view takes its height, not its docked size.
TEST(Layout, AFloatedViewOpensRoomyAndItsCharacterGrowsWithIt) {
  auto written = test::workbenchSession();
  ASSERT_TRUE(written.isOk()) << written.status().describe();
  auto window = test::makeTestWindow();
  ASSERT_TRUE(test::openAndSettle(*window, *written, 2));
  window->resize(1280, 800);
  test::settleFor(300);
  auto* dock = window->findChild<QDockWidget*>(QStringLiteral("transitionDock"));
  ASSERT_NE(dock, nullptr);
  auto* character = window->transitionPreview().findChild<QVTKOpenGLNativeWidget*>();
  ASSERT_NE(character, nullptr);
  const QSize docked = character->size();
  dock->setFloating(true);
  test::settleFor(500);
  const QSize screen = dock->screen()->availableGeometry().size();
  EXPECT_GE(dock->width(), std::min(1400, screen.width() * 3 / 5));
  EXPECT_GE(dock->height(), std::min(900, screen.height() * 3 / 5));
  EXPECT_GE(character->height(), 2 * docked.height()) << "docked " << docked.height() << " px";
  EXPECT_GE(character->height(), dock->height() / 2);
  dock->setFloating(false);
}

}  // namespace
}  // namespace segue::app
