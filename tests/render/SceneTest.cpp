// Capture scenes: polydata holds what the frame holds (tracked joints, bones between present
// joints, one point per valid depth pixel), colourings follow their inputs, and an offscreen
// frame render shows each track in its colour only when it is switched on.
#include "segue/render/CaptureScene.h"
#include "segue/render/Palette.h"

#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>

#include <cmath>

#include "RenderTestImage.h"
#include "TestPaths.h"
#include "segue/render/ScenePolyData.h"

namespace segue::render {
namespace {

using test::readPng;

// A Kinect v1 stick figure standing 2 m in front of the camera, shifted `dx` metres sideways.
std::vector<Eigen::Vector3f> standingPose(float dx) {
  const float z = 2.0F;
  return {
      {dx, 0.0F, z},          {dx, -0.25F, z},
      {dx, -0.5F, z},         {dx, -0.7F, z},
      {dx - 0.2F, -0.5F, z},  {dx - 0.45F, -0.5F, z},
      {dx - 0.65F, -0.5F, z}, {dx - 0.72F, -0.5F, z},
      {dx + 0.2F, -0.5F, z},  {dx + 0.45F, -0.5F, z},
      {dx + 0.65F, -0.5F, z}, {dx + 0.72F, -0.5F, z},
      {dx - 0.1F, 0.05F, z},  {dx - 0.1F, 0.45F, z},
      {dx - 0.1F, 0.85F, z},  {dx - 0.1F, 0.9F, z - 0.1F},
      {dx + 0.1F, 0.05F, z},  {dx + 0.1F, 0.45F, z},
      {dx + 0.1F, 0.85F, z},  {dx + 0.1F, 0.9F, z - 0.1F},
  };
}

SkeletonTrack trackOf(TrackRole role, const std::vector<std::vector<Eigen::Vector3f>>& poses) {
  SkeletonTrack track(toString(role), role, sharedJointSet(JointSet::kinectV1()));
  const std::vector<TrackingState> states(20, TrackingState::Tracked);
  const std::vector<float> confidences(20, 1.0F);
  for (std::size_t f = 0; f < poses.size(); ++f) {
    track.appendFrame(static_cast<double>(f) / 30.0, poses[f], states, confidences);
  }
  return track;
}

// A wall 3 m away filling the image, so the camera framing is the same in every frame.
Capture wallCapture(int frames) {
  Capture capture("wall", 30.0);
  const Intrinsics intrinsics{
      .width = 160, .height = 120, .fx = 130.0, .fy = 130.0, .cx = 79.5, .cy = 59.5};
  std::vector<DepthFrame> depth;
  for (int f = 0; f < frames; ++f) {
    DepthFrame frame(intrinsics);
    for (int v = 0; v < intrinsics.height; ++v) {
      for (int u = 0; u < intrinsics.width; ++u)
        frame.at(u, v) = u < 20 ? 0 : 3000;
    }
    depth.push_back(std::move(frame));
  }
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(intrinsics, std::move(depth)));
  return capture;
}

TEST(ScenePolyData, SkeletonKeepsPresentJointsAndBonesBetweenThem) {
  const auto pose = standingPose(0.0F);
  std::vector<TrackingState> states(20, TrackingState::Tracked);
  states[19] = TrackingState::NotTracked;  // FootRight: its bone to AnkleRight goes too
  states[18] = TrackingState::Inferred;    // AnkleRight: kept, drawn darker
  const Rgb colour{200, 100, 50};
  const auto poly = makeSkeletonPolyData(pose, states, JointSet::kinectV1(), colour);
  EXPECT_EQ(poly->GetNumberOfPoints(), 19);
  EXPECT_EQ(poly->GetNumberOfVerts(), 19);
  EXPECT_EQ(poly->GetNumberOfLines(), 18);
  double head[3];
  poly->GetPoint(3, head);
  EXPECT_FLOAT_EQ(static_cast<float>(head[1]), -0.7F);
}

TEST(ScenePolyData, CloudHasOnePointPerInputWithItsColour) {
  const std::vector<Eigen::Vector3f> points = {{0, 0, 1}, {1, 0, 2}, {0, 1, 3}};
  const std::vector<Rgb> colours = colourByDepth(points, depthRange(points));
  const ColorMap map = ColorMap::of(ColorMapKind::Viridis);
  EXPECT_EQ(colours[0], map.low());   // nearest
  EXPECT_EQ(colours[2], map.high());  // farthest
  EXPECT_EQ(colours[1], map.at(0.5));
  const auto poly = makeCloudPolyData(points, colours);
  EXPECT_EQ(poly->GetNumberOfPoints(), 3);
}

// A colour frame whose pixel (u, v) holds (u, v, 99), so a colour names its pixel.
ColourFrame pixelCodedImage(int width, int height) {
  ColourFrame image(width, height);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      std::uint8_t* rgb = image.rgb().data() + (static_cast<std::size_t>(v) * width + u) * 3;
      rgb[0] = static_cast<std::uint8_t>(u);
      rgb[1] = static_cast<std::uint8_t>(v);
      rgb[2] = 99;
    }
  }
  return image;
}

TEST(ScenePolyData, CameraColoursComeFromEachPointsPixelScaledToTheImage) {
  const Capture capture = wallCapture(1);
  const DepthFrame& depth = **capture.depthFrame(0);
  const std::vector<Eigen::Vector3f> points = depthToCloud(depth);
  ASSERT_EQ(points.size(), 140U * 120U);  // columns 20..159 of every row
  for (const int divisor : {1, 2}) {
    const ColourFrame image = pixelCodedImage(160 / divisor, 120 / divisor);
    const std::vector<Rgb> colours = colourByImage(points, depth.intrinsics(), image);
    ASSERT_EQ(colours.size(), points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      const int u = 20 + static_cast<int>(k % 140);
      const int v = static_cast<int>(k / 140);
      ASSERT_EQ(colours[k], (Rgb{static_cast<std::uint8_t>(u / divisor),
                                 static_cast<std::uint8_t>(v / divisor), 99}))
          << "point " << k << " at 1/" << divisor;
    }
  }
  // A point behind the camera or outside the image has no pixel: black.
  const std::vector<Eigen::Vector3f> outside = {{0.0F, 0.0F, -1.0F}, {5.0F, 0.0F, 1.0F}};
  for (const Rgb& colour : colourByImage(outside, depth.intrinsics(), pixelCodedImage(160, 120)))
    EXPECT_EQ(colour, (Rgb{0, 0, 0}));
}

TEST(ScenePolyData, DistanceToBonesIsTheNearestSegment) {
  const Result<JointSet> set = JointSet::create(
      "chain",
      {{"root", -1, Anatomy::Pelvis}, {"mid", 0, Anatomy::SpineMid}, {"tip", 1, Anatomy::Head}});
  ASSERT_TRUE(set.isOk());
  const std::vector<Eigen::Vector3f> joints = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  std::vector<TrackingState> states(3, TrackingState::Tracked);
  const std::vector<Eigen::Vector3f> points = {{0.5F, 0.3F, 0}, {2, 0.5F, 0}, {-1, 0, 0}};
  const auto d = distanceToBones(points, joints, states, *set);
  EXPECT_NEAR(d[0], 0.3F, 1e-6F);
  EXPECT_NEAR(d[1], 1.0F, 1e-6F);
  EXPECT_NEAR(d[2], 1.0F, 1e-6F);
  states[2] = TrackingState::NotTracked;  // the upper bone is gone
  const std::vector<Eigen::Vector3f> above = {{1, 2, 0}};
  EXPECT_NEAR(distanceToBones(above, joints, states, *set)[0], 2.0F, 1e-6F);
  std::vector<TrackingState> none(3, TrackingState::NotTracked);
  EXPECT_TRUE(std::isinf(distanceToBones(above, joints, none, *set)[0]));
}

TEST(ScenePolyData, PersonMaskTakesThePointsInAndBesideThePersonsVoxels) {
  // The person: a 2 cm grid over a 0.4 m square at 2 m; the cloud: a finer grid over 1 m.
  std::vector<Eigen::Vector3f> person;
  for (float x = -0.19F; x < 0.2F; x += 0.02F) {
    for (float y = -0.19F; y < 0.2F; y += 0.02F)
      person.emplace_back(x, y, 2.0F);
  }
  std::vector<Eigen::Vector3f> cloud;
  for (float x = -0.5F; x < 0.5F; x += 0.005F)
    cloud.emplace_back(x, 0.0F, 2.0F);
  cloud.emplace_back(0.0F, 0.0F, 2.5F);  // behind the person: not one of them
  cloud.emplace_back(std::nanf(""), 0.0F, 2.0F);
  const std::vector<std::uint8_t> mask = personMask(cloud, person, 0.02F);
  ASSERT_EQ(mask.size(), cloud.size());
  for (std::size_t k = 0; k + 2 < cloud.size(); ++k) {
    const float x = std::abs(cloud[k].x());
    if (x < 0.2F) {
      EXPECT_EQ(mask[k], 1) << "x " << cloud[k].x();
    } else if (x > 0.25F) {
      EXPECT_EQ(mask[k], 0) << "x " << cloud[k].x();  // beyond one voxel's margin
    }
  }
  EXPECT_EQ(mask[cloud.size() - 2], 0);
  EXPECT_EQ(mask[cloud.size() - 1], 0);
  EXPECT_EQ(personMask(cloud, {}, 0.02F), std::vector<std::uint8_t>(cloud.size(), 0));
}

TEST(ScenePolyData, PersonColoursAreLightAndShadedByDepthTheRestDim) {
  const std::vector<Eigen::Vector3f> points = {{0, 0, 2.0F}, {0, 0, 2.4F}, {0, 0, 2.2F}, {0, 0, 4}};
  const std::vector<std::uint8_t> mask = {1, 1, 1, 0};
  const ValueRange range{.low = 2.0, .high = 2.4, .hasValues = true};
  const std::vector<Rgb> colours = colourByPerson(points, mask, range);
  EXPECT_EQ(colours[0], kPersonNear);
  EXPECT_EQ(colours[1], kPersonFar);
  EXPECT_GT(colours[2].g, kPersonFar.g);
  EXPECT_LT(colours[2].g, kPersonNear.g);
  EXPECT_EQ(colours[3], kBackgroundPoint);
  // Every point of the person is brighter than any background point.
  const auto brightness = [](Rgb c) { return c.r + c.g + c.b; };
  EXPECT_GT(brightness(kPersonFar), brightness(kBackgroundPoint) + 100);
}

TEST(CaptureScene, FramingOnThePersonBringsTheCameraCloserThanFramingEverything) {
  vtkNew<vtkRenderer> renderer;
  CaptureScene scene(renderer);
  std::vector<Eigen::Vector3f> wall;
  for (float x = -2.0F; x <= 2.0F; x += 0.1F) {
    for (float y = -1.5F; y <= 1.5F; y += 0.1F)
      wall.emplace_back(x, y, 4.0F);
  }
  scene.setCloud(wall, {});
  scene.resetCamera();
  const double wholeDistance = renderer->GetActiveCamera()->GetDistance();
  const Eigen::AlignedBox3f person(Eigen::Vector3f(0.8F, -0.9F, 2.3F),
                                   Eigen::Vector3f(1.3F, 0.9F, 2.7F));
  scene.resetCameraOn(person);
  vtkCamera* camera = renderer->GetActiveCamera();
  EXPECT_LT(camera->GetDistance(), 0.75 * wholeDistance);
  double focal[3];
  camera->GetFocalPoint(focal);
  EXPECT_NEAR(focal[0], 1.05, 1e-3);  // looking at the person's centre
  EXPECT_NEAR(focal[1], 0.0, 1e-3);
  // The wall behind stays inside the clipping range.
  double clipping[2];
  camera->GetClippingRange(clipping);
  double position[3];
  camera->GetPosition(position);
  EXPECT_GT(clipping[1], 4.0 - position[2]);
}

TEST(CaptureScene, CountsAndVisibilityFollowTheLayers) {
  vtkNew<vtkRenderer> renderer;
  CaptureScene scene(renderer);
  EXPECT_EQ(scene.cloudPointCount(), 0);
  const std::vector<Eigen::Vector3f> points(1234, Eigen::Vector3f(0, 0, 2));
  scene.setCloud(points, {});
  EXPECT_EQ(scene.cloudPointCount(), 1234);
  const auto pose = standingPose(0.0F);
  const std::vector<TrackingState> states(20, TrackingState::Tracked);
  scene.setSkeleton(TrackRole::GroundTruth, pose, states, JointSet::kinectV1());
  EXPECT_EQ(scene.skeletonJointCount(TrackRole::GroundTruth), 20);
  EXPECT_EQ(scene.skeletonJointCount(TrackRole::Sensor), 0);
  scene.setSkeletonVisible(TrackRole::GroundTruth, false);
  EXPECT_FALSE(scene.skeletonVisible(TrackRole::GroundTruth));
  EXPECT_TRUE(scene.skeletonVisible(TrackRole::Sensor));
  scene.clearSkeleton(TrackRole::GroundTruth);
  EXPECT_EQ(scene.skeletonJointCount(TrackRole::GroundTruth), 0);
}

// Mean x of the pixels near `colour`, or -1 when there are none.
double meanColumnOf(const test::RgbImage& image, Rgb colour, int* count) {
  double sum = 0.0;
  *count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (test::near(image.at(x, y), colour, 40)) {
        sum += x;
        ++*count;
      }
    }
  }
  return *count > 0 ? sum / *count : -1.0;
}

TEST(CaptureFrameRender, ShowsTheFramesSkeletonWhereItStands) {
  test::ScratchDir dir("frame-render");
  Capture capture = wallCapture(2);
  capture.addTrack(trackOf(TrackRole::Sensor, {standingPose(-0.6F), standingPose(0.6F)}));
  FrameRenderOptions options;
  options.width = 400;
  options.height = 300;
  options.colouring = CloudColouring::Uniform;
  ASSERT_TRUE(writeCaptureFramePng(capture, 0, options, dir / "f0.png").isOk());
  ASSERT_TRUE(writeCaptureFramePng(capture, 1, options, dir / "f1.png").isOk());
  const test::RgbImage f0 = readPng(dir / "f0.png");
  const test::RgbImage f1 = readPng(dir / "f1.png");
  EXPECT_EQ(f0.width, 400);
  EXPECT_EQ(f0.height, 300);
  int n0 = 0;
  int n1 = 0;
  const double x0 = meanColumnOf(f0, trackColour(TrackRole::Sensor), &n0);
  const double x1 = meanColumnOf(f1, trackColour(TrackRole::Sensor), &n1);
  EXPECT_GT(n0, 200);
  EXPECT_GT(n1, 200);
  // +x is to the right in the optical frame: 1.2 m further right at 2 m is ~1/4 of the image.
  EXPECT_GT(x1 - x0, 60.0);
  // The wall's 140 x 120 points (uniform grey) are drawn: more grey pixels than points.
  EXPECT_GT(f0.count({200, 200, 200}, 10), 140 * 120);
}

TEST(CaptureFrameRender, HiddenTracksAreNotDrawn) {
  test::ScratchDir dir("frame-hidden");
  Capture capture = wallCapture(1);
  capture.addTrack(trackOf(TrackRole::Sensor, {standingPose(-0.3F)}));
  capture.addTrack(trackOf(TrackRole::GroundTruth, {standingPose(0.3F)}));
  FrameRenderOptions options;
  options.colouring = CloudColouring::Uniform;
  options.showTrack[static_cast<std::size_t>(TrackRole::Sensor)] = false;
  ASSERT_TRUE(writeCaptureFramePng(capture, 0, options, dir / "f.png").isOk());
  const test::RgbImage image = readPng(dir / "f.png");
  EXPECT_EQ(image.count(trackColour(TrackRole::Sensor), 30), 0);
  EXPECT_GT(image.count(trackColour(TrackRole::GroundTruth), 30), 200);
}

TEST(CaptureFrameRender, DepthColouringSpansTheMap) {
  test::ScratchDir dir("frame-depth");
  Capture capture = wallCapture(1);
  FrameRenderOptions options;
  options.depthRange = ValueRange{.low = 2.0, .high = 4.0, .hasValues = true};
  ASSERT_TRUE(writeCaptureFramePng(capture, 0, options, dir / "f.png").isOk());
  const test::RgbImage image = readPng(dir / "f.png");
  // The wall at 3 m sits in the middle of a 2..4 m range.
  // Every one of its 140 x 120 points shows at least one pixel of the middle colour.
  EXPECT_GT(image.count(ColorMap::of(ColorMapKind::Viridis).at(0.5), 12), 140 * 120);
}

TEST(CaptureFrameRender, CameraColouringPaintsTheRegisteredImageOnTheCloud) {
  test::ScratchDir dir("frame-camera");
  Capture capture = wallCapture(1);
  // Left half red, right half green, in an image a quarter of the depth's size.
  ColourFrame image(80, 60);
  for (int v = 0; v < 60; ++v) {
    for (int u = 0; u < 80; ++u) {
      std::uint8_t* rgb = image.rgb().data() + (static_cast<std::size_t>(v) * 80 + u) * 3;
      rgb[u < 40 ? 0 : 1] = 230;
    }
  }
  std::vector<ColourFrame> frames{image};
  capture.setColourSource(std::make_shared<InMemoryColourSource>(std::move(frames)), true);
  FrameRenderOptions options;
  options.width = 400;
  options.height = 300;
  options.colouring = CloudColouring::CameraImage;
  ASSERT_TRUE(writeCaptureFramePng(capture, 0, options, dir / "f.png").isOk());
  const test::RgbImage shown = readPng(dir / "f.png");
  int red = 0;
  const double redColumn = meanColumnOf(shown, Rgb{230, 0, 0}, &red);
  int green = 0;
  const double greenColumn = meanColumnOf(shown, Rgb{0, 230, 0}, &green);
  // The wall's points left of the middle are red, right of it green (+x is to the right).
  EXPECT_GT(red, 2000);
  EXPECT_GT(green, 2000);
  EXPECT_GT(greenColumn - redColumn, 60.0);
  EXPECT_EQ(shown.count({200, 200, 200}, 10), 0);
}

TEST(CaptureFrameRender, BadRequestsAreStatuses) {
  test::ScratchDir dir("frame-bad");
  Capture capture = wallCapture(1);
  EXPECT_EQ(writeCaptureFramePng(capture, 1, {}, dir / "f.png").code(),
            StatusCode::InvalidArgument);
  EXPECT_EQ(writeCaptureFramePng(capture, -1, {}, dir / "f.png").code(),
            StatusCode::InvalidArgument);
  FrameRenderOptions byDistance;
  byDistance.colouring = CloudColouring::DistanceToSkeleton;  // no skeleton track
  EXPECT_EQ(writeCaptureFramePng(capture, 0, byDistance, dir / "f.png").code(),
            StatusCode::InvalidArgument);
  FrameRenderOptions byCamera;
  byCamera.colouring = CloudColouring::CameraImage;  // no colour stream registered to the depth
  EXPECT_EQ(writeCaptureFramePng(capture, 0, byCamera, dir / "f.png").code(),
            StatusCode::InvalidArgument);
  std::vector<ColourFrame> unregistered{ColourFrame(160, 120)};
  capture.setColourSource(std::make_shared<InMemoryColourSource>(std::move(unregistered)));
  EXPECT_EQ(writeCaptureFramePng(capture, 0, byCamera, dir / "f.png").code(),
            StatusCode::InvalidArgument);
  FrameRenderOptions zeroStride;
  zeroStride.stride = 0;
  EXPECT_EQ(writeCaptureFramePng(capture, 0, zeroStride, dir / "f.png").code(),
            StatusCode::InvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(dir / "f.png"));
}

}  // namespace
}  // namespace segue::render
