#include "segue/analysis/TransitionEdges.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "MotionTestClips.h"

namespace segue {
namespace {

using test::ArticulatedMotion;
using test::sampleMotion;

PoseFeatures features(const SkeletonTrack& track, const FeatureSpec& spec = {}) {
  auto extracted = PoseFeatures::extract(track, spec);
  EXPECT_TRUE(extracted.isOk()) << extracted.status().describe();
  return std::move(extracted).value();
}

// Copies frames [p + 1 - N, p + N] of `from` over [q + 1 - N, q + N] of `into`, so that
// DistMotion(p, q) between them is exactly zero.
void plantMatch(const SkeletonTrack& from, std::int64_t p, SkeletonTrack& into, std::int64_t q,
                int window) {
  for (int i = 1 - window; i <= window; ++i) {
    const auto source = from.positions(p + i);
    auto target = into.positions(q + i);
    std::copy(source.begin(), source.end(), target.begin());
  }
}

// Feeds `field` to a search in tiles of `tileSize`, in a scrambled order, from two threads.
std::vector<TransitionCandidate> searchInTiles(const std::vector<float>& field, std::int64_t rows,
                                               std::int64_t cols, std::int64_t tileSize,
                                               const TransitionOptions& options) {
  std::vector<SimilarityTile> tiles;
  std::vector<std::vector<float>> buffers;
  for (std::int64_t r = 0; r < rows; r += tileSize) {
    for (std::int64_t c = 0; c < cols; c += tileSize) {
      const std::int64_t rowCount = std::min(tileSize, rows - r);
      const std::int64_t colCount = std::min(tileSize, cols - c);
      std::vector<float> buffer;
      for (std::int64_t i = r; i < r + rowCount; ++i) {
        for (std::int64_t j = c; j < c + colCount; ++j) {
          buffer.push_back(field[static_cast<std::size_t>(i * cols + j)]);
        }
      }
      buffers.push_back(std::move(buffer));
      tiles.push_back({r, c, rowCount, colCount, nullptr});
    }
  }
  for (std::size_t t = 0; t < tiles.size(); ++t)
    tiles[t].values = buffers[t].data();
  // A fixed scramble (tiles sorted by a hash of their index): visit order must not matter.
  std::vector<std::size_t> order(tiles.size());
  for (std::size_t t = 0; t < order.size(); ++t)
    order[t] = t;
  std::sort(order.begin(), order.end(), [](std::size_t x, std::size_t y) {
    return (x * 2654435761U) % 4294967291U < (y * 2654435761U) % 4294967291U;
  });

  TransitionCandidateSearch search(rows, cols, options);
  std::thread other([&] {
    for (std::size_t k = 0; k < order.size(); k += 2)
      search.consume(tiles[order[k]]);
  });
  for (std::size_t k = 1; k < order.size(); k += 2)
    search.consume(tiles[order[k]]);
  other.join();
  return search.finish();
}

TEST(TransitionEdges, BestPairLandsOnTheKnownTimeOffset) {
  // Clip B is clip A's motion started 60.4 frames later, with 3 mm sensor jitter: the frame
  // of B matching frame p of A is p - 60.4, so the best pair must have q = p - 60 or p - 61.
  const ArticulatedMotion motion(11);
  const SkeletonTrack a = sampleMotion(motion, "a", 240, 0.0, 30.0, 0.003, 1);
  const SkeletonTrack b = sampleMotion(motion, "b", 240, 60.4, 30.0, 0.003, 2);
  const std::vector<PoseFeatures> clips = {features(a), features(b)};
  TransitionOptions options;
  auto edges = findTransitionEdges(clips, options);
  ASSERT_TRUE(edges.isOk()) << edges.status().describe();
  ASSERT_EQ(edges->size(), 2U);  // one per direction
  const TransitionEdge& forward = (*edges)[0];
  const TransitionEdge& backward = (*edges)[1];
  EXPECT_EQ(forward.sourceClip, 0);
  EXPECT_EQ(forward.targetClip, 1);
  EXPECT_NEAR(static_cast<double>(forward.targetFrame),
              static_cast<double>(forward.sourceFrame) - 60.4, 1.0);
  EXPECT_LT(forward.cost, 0.06F);  // jitter only: 5 features x ~1 cm
  // The reverse edge is the same pair seen from B.
  EXPECT_EQ(backward.sourceClip, 1);
  EXPECT_EQ(backward.sourceFrame, forward.targetFrame);
  EXPECT_EQ(backward.targetFrame, forward.sourceFrame);
  EXPECT_EQ(backward.cost, forward.cost);
}

TEST(TransitionEdges, BestPairIsAbsentWhenNothingIsBelowTheThreshold) {
  const SkeletonTrack a = sampleMotion(ArticulatedMotion(1), "a", 120);
  const SkeletonTrack b = sampleMotion(ArticulatedMotion(2, 2.0), "b", 120);
  const std::vector<PoseFeatures> clips = {features(a), features(b)};
  TransitionOptions options;
  options.threshold = 1e-4;
  auto edges = findTransitionEdges(clips, options);
  ASSERT_TRUE(edges.isOk()) << edges.status().describe();
  EXPECT_TRUE(edges->empty());
}

TEST(TransitionEdges, AllMinimaFindsEveryPlantedMinimum) {
  const int window = 5;
  const SkeletonTrack a = sampleMotion(ArticulatedMotion(21), "a", 300);
  SkeletonTrack b = sampleMotion(ArticulatedMotion(22), "b", 260);
  // (47, 64) sits on a corner of 16-frame tiles; the others are well apart.
  const std::vector<std::pair<std::int64_t, std::int64_t>> planted = {
      {47, 64}, {150, 20}, {220, 130}, {100, 200}};
  for (const auto& [p, q] : planted)
    plantMatch(a, p, b, q, window);
  const PoseFeatures fa = features(a);
  const PoseFeatures fb = features(b);

  TransitionOptions options;
  options.mode = TransitionMode::AllLocalMinima;
  options.threshold = 0.25;
  options.tileSize = 16;
  auto found = findTransitionCandidates(fa, fb, options);
  ASSERT_TRUE(found.isOk()) << found.status().describe();
  for (const auto& [p, q] : planted) {
    const auto hit = std::find_if(found->begin(), found->end(), [&](const TransitionCandidate& c) {
      return c.row == p && c.col == q;
    });
    ASSERT_NE(hit, found->end()) << "planted minimum (" << p << ", " << q << ") not found";
    EXPECT_EQ(hit->cost, 0.0F);
  }
  // Every reported pair really is a local minimum below the threshold (direct check of eq. 3).
  for (const TransitionCandidate& c : *found) {
    EXPECT_LT(c.cost, 0.25F);
    EXPECT_NEAR(c.cost, distMotion(fa, c.row, fb, c.col, window), 1e-4);
    for (std::int64_t i = c.row - 1; i <= c.row + 1; ++i) {
      for (std::int64_t j = c.col - 1; j <= c.col + 1; ++j) {
        if (i < 0 || j < 0 || i >= fa.frameCount() || j >= fb.frameCount()) continue;
        const float neighbour = distMotion(fa, i, fb, j, window);
        if (!std::isnan(neighbour)) {
          EXPECT_GE(neighbour + 1e-5F, c.cost);
        }
      }
    }
  }
  // The best pair is a planted zero; ties resolve to the lowest row.
  options.mode = TransitionMode::BestPair;
  auto best = findTransitionCandidates(fa, fb, options);
  ASSERT_TRUE(best.isOk());
  ASSERT_EQ(best->size(), 1U);
  EXPECT_EQ(best->front(), (TransitionCandidate{47, 64, 0.0F}));
  // Capped per pair: the cheapest first.
  options.mode = TransitionMode::AllLocalMinima;
  options.maxEdgesPerPair = 2;
  auto capped = findTransitionCandidates(fa, fb, options);
  ASSERT_TRUE(capped.isOk());
  ASSERT_EQ(capped->size(), 2U);
  EXPECT_EQ((*capped)[0], (TransitionCandidate{47, 64, 0.0F}));
  EXPECT_EQ((*capped)[1], (TransitionCandidate{100, 200, 0.0F}));
}

TEST(TransitionEdges, TiledSearchEqualsWholeFieldScanExactly) {
  // A field with plateaus (8 levels), NaN holes and awkward sizes: every tile edge case.
  const std::int64_t rows = 77;
  const std::int64_t cols = 53;
  test::SeededRandom random(5);
  std::vector<float> field(static_cast<std::size_t>(rows * cols));
  for (float& v : field) {
    v = random.uniform() < 0.05 ? std::numeric_limits<float>::quiet_NaN()
                                : static_cast<float>(std::floor(random.uniform() * 8.0) / 8.0);
  }
  const SimilarityTile whole{0, 0, rows, cols, field.data()};
  for (int radius : {1, 2, 3}) {
    for (double threshold : {0.3, 0.7, 2.0}) {
      TransitionOptions options;
      options.mode = TransitionMode::AllLocalMinima;
      options.neighbourhoodRadius = radius;
      options.threshold = threshold;
      const auto expected = findTransitionCandidates(whole, options);
      ASSERT_FALSE(expected.empty());
      for (std::int64_t tile : {1, 2, 3, 5, 8, 13, 40, 100}) {
        EXPECT_EQ(searchInTiles(field, rows, cols, tile, options), expected)
            << "radius " << radius << ", threshold " << threshold << ", tile " << tile;
      }
      options.mode = TransitionMode::BestPair;
      EXPECT_EQ(searchInTiles(field, rows, cols, 7, options),
                findTransitionCandidates(whole, options));
    }
  }
}

TEST(TransitionEdges, ThresholdIsStrictAndExactForFloatCosts) {
  // Costs are float32, the threshold a double: a cost equal to the threshold is not below it,
  // the float just under it is, in the tiled search and the whole-field scan alike.
  const float atThreshold = 0.3F;
  const float justBelow = std::nextafter(atThreshold, 0.0F);
  std::vector<float> field(16 * 16, 1.0F);
  field[3 * 16 + 4] = atThreshold;
  field[11 * 16 + 12] = justBelow;
  const SimilarityTile whole{0, 0, 16, 16, field.data()};
  for (double threshold : {static_cast<double>(atThreshold), 0.3}) {
    for (TransitionMode mode : {TransitionMode::BestPair, TransitionMode::AllLocalMinima}) {
      TransitionOptions options;
      options.threshold = threshold;
      options.mode = mode;
      const std::vector<TransitionCandidate> expected = {{11, 12, justBelow}};
      EXPECT_EQ(findTransitionCandidates(whole, options), expected);
      EXPECT_EQ(searchInTiles(field, 16, 16, 5, options), expected);
    }
  }
}

TEST(TransitionEdges, StreamedSearchEqualsSearchOfTheFullMatrix) {
  const SkeletonTrack a = sampleMotion(ArticulatedMotion(31), "a", 150, 0.0, 30.0, 0.004, 3);
  const SkeletonTrack b = sampleMotion(ArticulatedMotion(31), "b", 131, 40.0, 30.0, 0.004, 4);
  const PoseFeatures fa = features(a);
  const PoseFeatures fb = features(b);
  for (int tileSize : {8, 16, 29}) {
    TransitionOptions options;
    options.mode = TransitionMode::AllLocalMinima;
    options.threshold = 0.3;
    options.tileSize = tileSize;
    auto matrix = computeSimilarityMatrix(fa, fb, {.window = 5, .tileSize = tileSize});
    ASSERT_TRUE(matrix.isOk()) << matrix.status().describe();
    const auto expected = findTransitionCandidates(*matrix, options);
    ASSERT_FALSE(expected.empty());
    auto streamed = findTransitionCandidates(fa, fb, options);
    ASSERT_TRUE(streamed.isOk()) << streamed.status().describe();
    EXPECT_EQ(*streamed, expected) << "tile " << tileSize;
  }
}

TEST(TransitionEdges, ClipsOnDifferentJointSetsMatchThroughLandmarks) {
  // The same motion recorded as Kinect v1 and as Kinect v2 joints: features are taken by
  // landmark, so the v1-v2 edges equal the v1-v1 ones.
  const ArticulatedMotion motion(41);
  const SkeletonTrack a = sampleMotion(motion, "a", 160, 0.0, 30.0, 0.003, 1);
  const SkeletonTrack b = sampleMotion(motion, "b", 160, 35.0, 30.0, 0.003, 2);
  const JointSet& v2 = JointSet::kinectV2();
  SkeletonTrack bOnV2("b_v2", TrackRole::Sensor, sharedJointSet(v2));
  const JointMapping toV1 = JointMapping::between(v2, JointSet::kinectV1());
  for (std::int64_t f = 0; f < b.frameCount(); ++f) {
    std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(v2.size()),
                                           Eigen::Vector3f::Zero());
    std::vector<TrackingState> states(static_cast<std::size_t>(v2.size()),
                                      TrackingState::NotTracked);
    std::vector<float> confidences(static_cast<std::size_t>(v2.size()), 0.0F);
    for (int j = 0; j < v2.size(); ++j) {
      const int source = toV1.fromToTarget[static_cast<std::size_t>(j)];
      if (source < 0) continue;
      positions[static_cast<std::size_t>(j)] = b.position(f, source);
      states[static_cast<std::size_t>(j)] = TrackingState::Tracked;
      confidences[static_cast<std::size_t>(j)] = 1.0F;
    }
    bOnV2.appendFrame(b.timestamp(f), positions, states, confidences);
  }
  TransitionOptions options;
  auto same = findTransitionEdges(std::vector<PoseFeatures>{features(a), features(b)}, options);
  auto mixed =
      findTransitionEdges(std::vector<PoseFeatures>{features(a), features(bOnV2)}, options);
  ASSERT_TRUE(same.isOk() && mixed.isOk());
  EXPECT_EQ(*mixed, *same);
  ASSERT_EQ(same->size(), 2U);
  EXPECT_NEAR(static_cast<double>(same->front().targetFrame),
              static_cast<double>(same->front().sourceFrame) - 35.0, 1.0);

  // A skeleton without hands cannot give the default features: refused, naming the landmark.
  auto handless = JointSet::create("no_hands", {{"Hips", -1, Anatomy::Pelvis},
                                                {"Head", 0, Anatomy::Head},
                                                {"FootL", 0, Anatomy::FootLeft},
                                                {"FootR", 0, Anatomy::FootRight}});
  ASSERT_TRUE(handless.isOk());
  SkeletonTrack odd("odd", TrackRole::Sensor, std::make_shared<const JointSet>(*handless));
  const std::vector<Eigen::Vector3f> p(4, Eigen::Vector3f(0, 0, 2));
  const std::vector<TrackingState> s(4, TrackingState::Tracked);
  const std::vector<float> c(4, 1.0F);
  for (int f = 0; f < 20; ++f)
    odd.appendFrame(f / 30.0, p, s, c);
  auto refused = PoseFeatures::extract(odd, FeatureSpec{});
  ASSERT_FALSE(refused.isOk());
  EXPECT_EQ(refused.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(refused.status().message().find("HandLeft"), std::string::npos);
}

TEST(TransitionEdges, FramesWithNaNJointsAreNeverPartOfAnEdge) {
  const ArticulatedMotion motion(51);
  const SkeletonTrack a = sampleMotion(motion, "a", 200, 0.0);
  SkeletonTrack b = sampleMotion(motion, "b", 200, 30.0);
  // Frames 60..80 of B lose the head (a tracked joint with a NaN position).
  const int head = *JointSet::kinectV1().indexOf(Anatomy::Head);
  for (std::int64_t f = 60; f <= 80; ++f) {
    b.position(f, head) = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  }
  TransitionOptions options;
  options.mode = TransitionMode::AllLocalMinima;
  options.threshold = 0.5;
  auto edges = findTransitionEdges(std::vector<PoseFeatures>{features(a), features(b)}, options);
  ASSERT_TRUE(edges.isOk()) << edges.status().describe();
  ASSERT_FALSE(edges->empty());
  for (const TransitionEdge& e : *edges) {
    EXPECT_TRUE(std::isfinite(e.cost));
    const std::int64_t frameOfB = e.sourceClip == 1 ? e.sourceFrame : e.targetFrame;
    // The window p + 1 - N .. p + N must miss 60..80.
    EXPECT_TRUE(frameOfB + 5 < 60 || frameOfB - 4 > 80) << frameOfB;
  }
}

TEST(TransitionEdges, BadInputGivesAClearStatus) {
  const ArticulatedMotion motion(61);
  const PoseFeatures longClip = features(sampleMotion(motion, "long", 100));
  const PoseFeatures shortClip = features(sampleMotion(motion, "short", 9));
  TransitionOptions options;

  auto tooShort = findTransitionEdges(std::vector<PoseFeatures>{longClip, shortClip}, options);
  ASSERT_FALSE(tooShort.isOk());
  EXPECT_EQ(tooShort.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(tooShort.status().message().find("short"), std::string::npos);
  EXPECT_NE(tooShort.status().message().find("needs at least 2N = 10"), std::string::npos);

  for (double threshold : {-0.1, 0.0, std::numeric_limits<double>::quiet_NaN()}) {
    options.threshold = threshold;
    auto refused = findTransitionEdges(std::vector<PoseFeatures>{longClip, longClip}, options);
    ASSERT_FALSE(refused.isOk());
    EXPECT_EQ(refused.status().code(), StatusCode::InvalidArgument);
    EXPECT_NE(refused.status().message().find("threshold"), std::string::npos);
  }
  options = {};
  options.neighbourhoodRadius = 0;
  EXPECT_EQ(options.validate().code(), StatusCode::InvalidArgument);
  options = {};
  options.maxEdgesPerPair = -1;
  EXPECT_EQ(options.validate().code(), StatusCode::InvalidArgument);

  // Feature points extracted differently cannot be compared.
  FeatureSpec camera;
  camera.frame = FeatureFrame::Camera;
  const PoseFeatures cameraClip = features(sampleMotion(motion, "camera", 100), camera);
  auto mixed =
      findTransitionEdges(std::vector<PoseFeatures>{longClip, cameraClip}, TransitionOptions{});
  ASSERT_FALSE(mixed.isOk());
  EXPECT_EQ(mixed.status().code(), StatusCode::InvalidArgument);

  // No clips, or one: nothing to connect, an empty and valid answer.
  auto none = findTransitionEdges(std::vector<PoseFeatures>{}, TransitionOptions{});
  ASSERT_TRUE(none.isOk());
  EXPECT_TRUE(none->empty());
  auto single = findTransitionEdges(std::vector<PoseFeatures>{longClip}, TransitionOptions{});
  ASSERT_TRUE(single.isOk());
  EXPECT_TRUE(single->empty());
}

TEST(TransitionEdges, CancellationStopsTheSearch) {
  const ArticulatedMotion motion(71);
  const std::vector<PoseFeatures> clips = {features(sampleMotion(motion, "a", 300)),
                                           features(sampleMotion(motion, "b", 300, 10.0))};
  CancellationToken token;
  token.cancel();
  auto cancelled = findTransitionEdges(clips, TransitionOptions{}, ProgressReporter({}, token));
  ASSERT_FALSE(cancelled.isOk());
  EXPECT_EQ(cancelled.status().code(), StatusCode::Cancelled);
}

}  // namespace
}  // namespace segue
