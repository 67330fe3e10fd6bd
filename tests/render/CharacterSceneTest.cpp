// The animated character of the transition preview and the animation export: the body mesh is
// the body model's capsules and ellipsoids for the pose, and the offscreen export writes one
// PNG per frame of the stated size with the character on it.
#include "segue/render/CharacterScene.h"

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>

#include <cmath>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include "TestPaths.h"
#include "segue/render/AnimationExport.h"
#include "segue/synth/BodyModel.h"

namespace segue::render {
namespace {

// A standing Kinect v1 pose from the body model's rest offsets, 2.5 m in front of the camera
// (body frame x left, y up, z forward -> optical x, -y, -z: the person faces the camera).
std::vector<Eigen::Vector3f> standingPose(float sideways = 0.0F) {
  const BodyModel model = BodyModel::create(BodyParameters{}).value();
  const JointSet& set = JointSet::kinectV1();
  std::vector<Eigen::Vector3f> joints(static_cast<std::size_t>(set.size()));
  for (int j = 0; j < set.size(); ++j) {
    const Eigen::Vector3d offset = model.restOffset(j);
    const Eigen::Vector3f optical(static_cast<float>(offset.x()), -static_cast<float>(offset.y()),
                                  -static_cast<float>(offset.z()));
    const int parent = set.joint(j).parent;
    joints[static_cast<std::size_t>(j)] = parent < 0
                                              ? Eigen::Vector3f(sideways, 0.0F, 2.5F) + optical
                                              : joints[static_cast<std::size_t>(parent)] + optical;
  }
  return joints;
}

double distanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t =
      ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

TEST(CharacterScene, BodyMeshIsTheBodyModelsPrimitivesForThePose) {
  vtkNew<vtkRenderer> renderer;
  CharacterScene scene(renderer);
  const std::vector<Eigen::Vector3f> pose = standingPose();
  scene.setPose(pose, JointSet::kinectV1());
  EXPECT_EQ(scene.skeletonJointCount(), 20);
  ASSERT_EQ(scene.bodyPrimitiveCount(), kBodyPrimitiveCount);
  EXPECT_TRUE(scene.bodyVisible());
  vtkPolyData* body = scene.bodyData();
  const vtkIdType perPrimitive = body->GetNumberOfPoints() / kBodyPrimitiveCount;
  ASSERT_GT(perPrimitive, 20);
  ASSERT_EQ(body->GetNumberOfPoints(), perPrimitive * kBodyPrimitiveCount);
  // Every point of a primitive lies on its surface: at its radius from a capsule's segment,
  // at the ellipsoid's surface (signed distance zero).
  for (int p = 0; p < kBodyPrimitiveCount; ++p) {
    const BodyPrimitive& primitive = scene.bodyPrimitives()[static_cast<std::size_t>(p)];
    for (vtkIdType k = 0; k < perPrimitive; ++k) {
      double xyz[3];
      body->GetPoint(p * perPrimitive + k, xyz);
      const Eigen::Vector3d point(xyz[0], xyz[1], xyz[2]);
      if (primitive.shape == BodyPrimitive::Shape::Capsule) {
        EXPECT_NEAR(distanceToSegment(point, primitive.a, primitive.b), primitive.radius, 1e-5)
            << toString(primitive.part);
      } else {
        EXPECT_NEAR(primitive.signedDistance(point), 0.0, 1e-5) << toString(primitive.part);
      }
    }
  }
  // The body follows the pose: moved half a metre sideways, every point moves with it.
  double before[6];
  body->GetBounds(before);
  scene.setPose(standingPose(0.5F), JointSet::kinectV1());
  double after[6];
  scene.bodyData()->GetBounds(after);
  EXPECT_NEAR(after[0] - before[0], 0.5, 1e-5);
  EXPECT_NEAR(after[1] - before[1], 0.5, 1e-5);
  // A set without every Kinect v1 landmark (OpenNI's 15 joints have no wrists) draws no body.
  const JointSet& openNI = JointSet::openNI();
  const JointMapping mapping = JointMapping::between(JointSet::kinectV1(), openNI);
  if (mapping.matchedCount() < JointSet::kinectV1().size()) {
    scene.setPose(std::vector<Eigen::Vector3f>(15, Eigen::Vector3f(0.0F, 0.0F, 2.0F)), openNI);
    EXPECT_EQ(scene.bodyPrimitiveCount(), 0);
    EXPECT_FALSE(scene.bodyVisible());
    EXPECT_EQ(scene.skeletonJointCount(), 15);
  }
}

TEST(AnimationExport, WritesOnePngPerFrameWithTheCharacterOnIt) {
  std::vector<Eigen::Vector3f> frames;
  for (int f = 0; f < 3; ++f) {
    const auto pose = standingPose(0.2F * static_cast<float>(f));
    frames.insert(frames.end(), pose.begin(), pose.end());
  }
  test::ScratchDir scratch("character-export");
  const AnimationRenderOptions options{.width = 96, .height = 72};
  const Status written =
      writeAnimationPngSequence(JointSet::kinectV1(), frames, options, scratch.path(), "walk");
  ASSERT_TRUE(written.isOk()) << written.describe();
  for (int f = 0; f < 3; ++f) {
    const std::filesystem::path file = sequenceFramePath(scratch.path(), "walk", f);
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    int dims[3];
    reader->GetOutput()->GetDimensions(dims);
    EXPECT_EQ(dims[0], 96);
    EXPECT_EQ(dims[1], 72);
    // The torso's blue-grey (150, 160, 185) shaded: pixels clearly bluer than the background.
    int body = 0;
    for (int y = 0; y < dims[1]; ++y) {
      for (int x = 0; x < dims[0]; ++x) {
        const auto* rgb =
            static_cast<const unsigned char*>(reader->GetOutput()->GetScalarPointer(x, y, 0));
        if (rgb[2] > 90 && rgb[0] > 60) ++body;
      }
    }
    EXPECT_GT(body, 96 * 72 / 50) << "frame " << f;
  }
  EXPECT_FALSE(std::filesystem::exists(sequenceFramePath(scratch.path(), "walk", 3)));
  // Odd sizes and frames that are not whole poses are refused.
  EXPECT_FALSE(writeAnimationPngSequence(JointSet::kinectV1(), frames,
                                         AnimationRenderOptions{.width = 95}, scratch.path())
                   .isOk());
  frames.pop_back();
  EXPECT_FALSE(
      writeAnimationPngSequence(JointSet::kinectV1(), frames, options, scratch.path()).isOk());
}

// What a player finds in a video: its codec, size, rate and the frames it decodes, with the mean
// brightness of the first and last decoded frames (luma).
struct DecodedVideo {
  std::string codec;
  int width = 0;
  int height = 0;
  double fps = 0.0;
  int frames = 0;
  double firstLuma = 0.0;
  double lastLuma = 0.0;
  std::vector<double> firstRows;  // the first frame's mean luma of each row, top row first
};

DecodedVideo decodeVideo(const std::filesystem::path& file) {
  DecodedVideo video;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, file.c_str(), nullptr, nullptr) != 0) return video;
  avformat_find_stream_info(format, nullptr);
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index >= 0) {
    const AVStream* stream = format->streams[index];
    const AVCodec* decoder = avcodec_find_decoder(stream->codecpar->codec_id);
    AVCodecContext* codec = avcodec_alloc_context3(decoder);
    avcodec_parameters_to_context(codec, stream->codecpar);
    avcodec_open2(codec, decoder, nullptr);
    video.codec = decoder->name;
    video.width = stream->codecpar->width;
    video.height = stream->codecpar->height;
    video.fps = av_q2d(stream->avg_frame_rate);
    AVPacket* packet = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    auto drain = [&] {
      while (avcodec_receive_frame(codec, frame) == 0) {
        double sum = 0.0;
        for (int y = 0; y < frame->height; ++y) {
          for (int x = 0; x < frame->width; ++x)
            sum += frame->data[0][y * frame->linesize[0] + x];
        }
        const double mean = sum / (frame->width * frame->height);
        if (video.frames == 0) {
          video.firstLuma = mean;
          for (int y = 0; y < frame->height; ++y) {
            double row = 0.0;
            for (int x = 0; x < frame->width; ++x)
              row += frame->data[0][y * frame->linesize[0] + x];
            video.firstRows.push_back(row / frame->width);
          }
        }
        video.lastLuma = mean;
        ++video.frames;
      }
    };
    while (av_read_frame(format, packet) == 0) {
      if (packet->stream_index == index && avcodec_send_packet(codec, packet) == 0) drain();
      av_packet_unref(packet);
    }
    avcodec_send_packet(codec, nullptr);
    drain();
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
  }
  avformat_close_input(&format);
  return video;
}

// The character walks sideways out of the frame over 30 frames at 25 Hz.
std::vector<Eigen::Vector3f> walkingOut() {
  std::vector<Eigen::Vector3f> frames;
  for (int f = 0; f < 30; ++f) {
    const auto pose = standingPose(0.1F * static_cast<float>(f));
    frames.insert(frames.end(), pose.begin(), pose.end());
  }
  return frames;
}

TEST(AnimationExport, AnMp4IsH264WithEveryFrameAtTheStatedSizeAndRate) {
  test::ScratchDir scratch("video-export");
  const auto file = scratch / "walk.mp4";
  const AnimationRenderOptions options{.width = 160, .height = 120};
  const Status written =
      writeAnimationVideo(JointSet::kinectV1(), walkingOut(), 25.0, options, file);
  ASSERT_TRUE(written.isOk()) << written.describe();
  for (const auto& entry : std::filesystem::directory_iterator(scratch.path()))
    EXPECT_EQ(entry.path().filename(), "walk.mp4") << "temporary file left behind";
  const DecodedVideo video = decodeVideo(file);
  EXPECT_EQ(video.codec, "h264");
  EXPECT_EQ(video.width, 160);
  EXPECT_EQ(video.height, 120);
  EXPECT_NEAR(video.fps, 25.0, 1e-6);
  EXPECT_EQ(video.frames, 30);
  // The picture changes: the figure leaves the frame (less of it lit against the background).
  EXPECT_GT(std::abs(video.firstLuma - video.lastLuma), 0.5)
      << video.firstLuma << " vs " << video.lastLuma;

  // Upright: the first frame's rows match the PNG of the same frame, not that PNG upside down.
  const std::vector<Eigen::Vector3f> frames = walkingOut();
  ASSERT_TRUE(
      writeAnimationPngSequence(JointSet::kinectV1(),
                                std::vector<Eigen::Vector3f>(frames.begin(), frames.begin() + 20),
                                options, scratch / "png", "walk")
          .isOk());
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(sequenceFramePath(scratch / "png", "walk", 0).c_str());
  reader->Update();
  ASSERT_EQ(video.firstRows.size(), 120U);
  double upright = 0.0;
  double flipped = 0.0;
  for (int y = 0; y < 120; ++y) {
    double row = 0.0;  // VTK's image rows run bottom-up
    for (int x = 0; x < 160; ++x) {
      const auto* rgb =
          static_cast<const unsigned char*>(reader->GetOutput()->GetScalarPointer(x, 119 - y, 0));
      row += 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2];
    }
    row /= 160.0;
    upright += std::abs(row - video.firstRows[static_cast<std::size_t>(y)]);
    flipped += std::abs(row - video.firstRows[static_cast<std::size_t>(119 - y)]);
  }
  EXPECT_LT(upright, 0.5 * flipped) << "upright " << upright << ", flipped " << flipped;

  // A fractional capture rate is kept.
  ASSERT_TRUE(
      writeAnimationVideo(JointSet::kinectV1(), walkingOut(), 30.578, options, scratch / "msrc.mp4")
          .isOk());
  EXPECT_NEAR(decodeVideo(scratch / "msrc.mp4").fps, 30.578, 1e-3);
}

TEST(AnimationExport, AnOgvIsTheoraWithEveryFrame) {
  test::ScratchDir scratch("video-export-ogv");
  const auto file = scratch / "walk.ogv";
  ASSERT_TRUE(writeAnimationVideo(JointSet::kinectV1(), walkingOut(), 25.0,
                                  AnimationRenderOptions{.width = 160, .height = 120}, file)
                  .isOk());
  const DecodedVideo video = decodeVideo(file);
  EXPECT_EQ(video.codec, "theora");
  EXPECT_EQ(video.frames, 30);
  EXPECT_EQ(video.width, 160);
}

TEST(AnimationExport, AVideoThatCannotBeWrittenNamesTheFileAndLeavesNothing) {
  test::ScratchDir scratch("video-export-bad");
  const auto nowhere = scratch / "no such folder" / "walk.mp4";
  const Status missing =
      writeAnimationVideo(JointSet::kinectV1(), walkingOut(), 25.0,
                          AnimationRenderOptions{.width = 160, .height = 120}, nowhere);
  EXPECT_FALSE(missing.isOk());
  EXPECT_NE(missing.describe().find("walk.mp4"), std::string::npos) << missing.describe();
  EXPECT_EQ(missing.describe().find(".tmp-"), std::string::npos) << missing.describe();
  EXPECT_TRUE(std::filesystem::is_empty(scratch.path()));
}

}  // namespace
}  // namespace segue::render
