// The capture view makes the person stand out: their segmented points light over a dim
// background (or alone), a legend saying what the colours are in metres, and a camera that
// frames the person and moves with them. Checked against the synthetic captures' ground truth.
#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <QAction>

#include <algorithm>
#include <cmath>

#include "AppTestSupport.h"
#include "WorkbenchWindow.h"
#include "capture/CaptureView.h"
#include "capture/ColourLegend.h"
#include "segue/render/ScenePolyData.h"

namespace segue::app {
namespace {

using test::waitUntil;

int brightness(const double* rgb) {
  return static_cast<int>(rgb[0] + rgb[1] + rgb[2]);
}
int brightness(render::Rgb c) {
  return c.r + c.g + c.b;
}

// The shown cloud's points, each with whether it is drawn in the person's colours.
struct ShownCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<bool> person;
};

ShownCloud shownCloud(const CaptureView& view) {
  ShownCloud cloud;
  vtkPolyData* data = view.scene().cloudData();
  vtkDataArray* colours = data->GetPointData()->GetArray("Colors");
  for (vtkIdType k = 0; k < data->GetNumberOfPoints(); ++k) {
    double p[3];
    data->GetPoint(k, p);
    cloud.points.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]),
                              static_cast<float>(p[2]));
    const double* rgb = colours != nullptr ? colours->GetTuple3(k) : nullptr;
    cloud.person.push_back(rgb != nullptr && brightness(rgb) >= brightness(render::kPersonFar) - 3);
  }
  return cloud;
}

vtkCamera* cameraOf(const CaptureView& view) {
  return view.vtkWidget()->renderWindow()->GetRenderers()->GetFirstRenderer()->GetActiveCamera();
}

class PersonViewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto written = test::workbenchSession();
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    window_ = test::makeTestWindow();
    ASSERT_TRUE(test::openAndSettle(*window_, *written, 2));
  }

  // Distance of each shown point to the ground-truth skeleton's bones.
  std::vector<float> distancesToTruth(const std::vector<Eigen::Vector3f>& points) {
    const auto capture = window_->session().capture(0);
    const SkeletonTrack* truth = capture->track(TrackRole::GroundTruth);
    const std::int64_t frame = window_->mainView().shownFrame();
    return render::distanceToBones(points, truth->positions(frame), truth->states(frame),
                                   truth->jointSet());
  }

  std::unique_ptr<MainWindow> window_;
};

TEST_F(PersonViewTest, ThePersonIsLightOverADimBackgroundAndTheLegendSaysWhat) {
  CaptureView& view = window_->mainView();
  EXPECT_EQ(view.colouring(), render::CloudColouring::Person);
  const ShownCloud cloud = shownCloud(view);
  const std::vector<float> distance = distancesToTruth(cloud.points);
  int person = 0, personNearBody = 0, background = 0, backgroundAway = 0;
  for (std::size_t k = 0; k < cloud.points.size(); ++k) {
    if (cloud.person[k]) {
      ++person;
      personNearBody += distance[k] < 0.2F ? 1 : 0;
    } else {
      ++background;
      backgroundAway += distance[k] > 0.1F ? 1 : 0;
    }
  }
  EXPECT_GT(person, 150);
  EXPECT_GT(background, person);  // the floor and the wall are there, dimmed
  EXPECT_GT(personNearBody, 0.95 * person) << "person points far from the true body";
  EXPECT_GT(backgroundAway, 0.95 * background) << "body points left in the background";
  EXPECT_EQ(view.personPointCount(), person);

  const ColourKey& key = view.legend().key();
  EXPECT_TRUE(key.title.contains(QStringLiteral("person"))) << key.title.toStdString();
  EXPECT_TRUE(key.low.endsWith(QStringLiteral(" m"))) << key.low.toStdString();
  EXPECT_TRUE(key.high.endsWith(QStringLiteral(" m"))) << key.high.toStdString();
  EXPECT_LT(key.low.chopped(2).toDouble(), key.high.chopped(2).toDouble());
  EXPECT_EQ(key.swatchLabel, QStringLiteral("background"));
  EXPECT_TRUE(key.footer.contains(QStringLiteral("points"))) << key.footer.toStdString();

  // Distance colouring says how far, and from which skeleton.
  view.setColouring(render::CloudColouring::DistanceToSkeleton);
  ASSERT_TRUE(waitUntil([&] { return view.settled(); }));
  EXPECT_TRUE(view.legend().key().title.startsWith(QStringLiteral("distance to the")));
  EXPECT_EQ(view.legend().key().low, QStringLiteral("0.00 m"));
  view.setColouring(render::CloudColouring::Uniform);
  ASSERT_TRUE(waitUntil([&] { return view.settled(); }));
  EXPECT_TRUE(view.legend().key().ramp.empty());
  EXPECT_FALSE(view.legend().isVisible());
}

TEST_F(PersonViewTest, HidingTheBackgroundLeavesThePersonAlone) {
  CaptureView& view = window_->mainView();
  const std::int64_t everything = view.scene().cloudPointCount();
  auto* hide = window_->findChild<QAction*>(QStringLiteral("hideBackground"));  // View menu, B
  ASSERT_NE(hide, nullptr);
  hide->trigger();
  EXPECT_TRUE(window_->secondView().backgroundHidden());
  ASSERT_TRUE(waitUntil([&] { return view.settled(); }));
  const ShownCloud cloud = shownCloud(view);
  EXPECT_EQ(view.scene().cloudPointCount(), view.personPointCount());
  EXPECT_LT(view.scene().cloudPointCount(), everything / 2);
  const std::vector<float> distance = distancesToTruth(cloud.points);
  const auto near =
      std::count_if(distance.begin(), distance.end(), [](float d) { return d < 0.2F; });
  EXPECT_GT(near, static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(distance.size())));
  EXPECT_EQ(std::count(cloud.person.begin(), cloud.person.end(), false), 0);
  // Any colouring keeps to the person while the background is hidden.
  view.setColouring(render::CloudColouring::Depth);
  ASSERT_TRUE(waitUntil([&] { return view.settled(); }));
  EXPECT_EQ(view.scene().cloudPointCount(), view.personPointCount());
  hide->trigger();
  EXPECT_FALSE(view.backgroundHidden());
  ASSERT_TRUE(waitUntil([&] { return view.settled(); }));
  EXPECT_EQ(view.scene().cloudPointCount(), everything);
}

// A box of a person in front of a wall, standing 0.5 m further right in each frame, with a
// sensor skeleton inside it.
std::shared_ptr<const Capture> personCrossingTheRoom(int frames) {
  auto capture = std::make_shared<Capture>("crossing", 30.0);
  const Intrinsics intrinsics{
      .width = 160, .height = 120, .fx = 130.0, .fy = 130.0, .cx = 79.5, .cy = 59.5};
  std::vector<DepthFrame> depth;
  SkeletonTrack sensor("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  const std::vector<TrackingState> states(20, TrackingState::Tracked);
  const std::vector<float> confidences(20, 1.0F);
  for (int f = 0; f < frames; ++f) {
    const float centreX = -0.6F + 0.5F * static_cast<float>(f);
    const float personZ = 2.5F;
    DepthFrame frame(intrinsics);
    for (int v = 0; v < intrinsics.height; ++v) {
      for (int u = 0; u < intrinsics.width; ++u) {
        // The ray through (u, v) meets the person's plane at x, y.
        const float x = static_cast<float>((u - intrinsics.cx) / intrinsics.fx) * personZ;
        const float y = static_cast<float>((v - intrinsics.cy) / intrinsics.fy) * personZ;
        const bool onPerson = std::abs(x - centreX) < 0.25F && y > -0.9F && y < 0.8F;
        frame.at(u, v) = onPerson ? 2500 : 4000;
      }
    }
    depth.push_back(std::move(frame));
    std::vector<Eigen::Vector3f> joints(20);
    for (int j = 0; j < 20; ++j) {
      joints[static_cast<std::size_t>(j)] =
          Eigen::Vector3f(centreX + 0.01F * static_cast<float>(j % 3 - 1),
                          -0.8F + 1.5F * static_cast<float>(j) / 19.0F, personZ + 0.1F);
    }
    sensor.appendFrame(f / 30.0, joints, states, confidences);
  }
  capture->setDepthSource(std::make_shared<InMemoryDepthSource>(intrinsics, std::move(depth)));
  capture->addTrack(std::move(sensor));
  return capture;
}

TEST(PersonView, TheCameraFramesThePersonAndFollowsThemAcrossTheRoom) {
  CaptureView view(QStringLiteral("view"));
  view.resize(500, 400);
  view.show();
  const auto capture = personCrossingTheRoom(3);
  const auto showAndSettle = [&](std::int64_t frame) {
    view.showFrame(capture, frame);
    EXPECT_TRUE(waitUntil([&] { return view.settled() && view.shownFrame() == frame; }));
    test::settleFor(100);  // the camera moves on the render that follows
  };
  showAndSettle(0);
  ASSERT_FALSE(view.personBounds().isEmpty());
  EXPECT_NEAR(view.personBounds().center().x(), -0.6F, 0.05F);
  vtkCamera* camera = cameraOf(view);
  double focal[3];
  camera->GetFocalPoint(focal);
  EXPECT_NEAR(focal[0], -0.6, 0.1);  // on the person, not the middle of the wall
  const double distance = camera->GetDistance();

  camera->Azimuth(30.0);  // the user turns the view; following keeps the turn
  double turned[3];
  camera->GetDirectionOfProjection(turned);
  showAndSettle(2);
  camera->GetFocalPoint(focal);
  EXPECT_NEAR(focal[0], 0.4, 0.1);
  double direction[3];
  camera->GetDirectionOfProjection(direction);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(direction[k], turned[k], 1e-6);
  EXPECT_NEAR(camera->GetDistance(), distance, 1e-6);

  // Without following, the camera frames everything, further away, and stays where it was.
  view.setFollowPerson(false);
  test::settleFor(100);
  EXPECT_GT(camera->GetDistance(), 1.5 * distance);
  camera->GetFocalPoint(focal);
  const double stayed = focal[0];
  showAndSettle(0);
  camera->GetFocalPoint(focal);
  EXPECT_NEAR(focal[0], stayed, 1e-9);
}

}  // namespace
}  // namespace segue::app
