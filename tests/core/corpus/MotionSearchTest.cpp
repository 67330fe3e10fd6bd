// Motion search across a corpus: the k best windows equal a direct scan of eq. 3, a query cut
// from a clip finds itself, a new take of a motion finds where the corpus clips play the same
// moment, and the index reads back exactly (a damaged one is refused by name).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "MotionTestClips.h"
#include "segue/corpus/MotionSearch.h"

namespace segue {
namespace {

struct Corpus {
  std::vector<PoseFeatures> clips;
  std::vector<double> fps;
  MotionSearchIndex index;
};

PoseFeatures featuresOf(const SkeletonTrack& track) {
  auto features = PoseFeatures::extract(track, FeatureSpec{});
  EXPECT_TRUE(features.isOk());
  features->setName(track.name());
  return std::move(features).value();
}

// Takes of one motion starting at motion frames 13, 47 and 0 (seconds at 30 fps), and one of
// another motion.
Corpus makeCorpus() {
  const test::ArticulatedMotion motion(11);
  const test::ArticulatedMotion other(29);
  Corpus corpus;
  corpus.clips.push_back(featuresOf(test::sampleMotion(motion, "b", 200, 13.0, 30.0, 0.002, 2)));
  corpus.clips.push_back(featuresOf(test::sampleMotion(motion, "d", 150, 47.0, 30.0, 0.002, 4)));
  corpus.clips.push_back(featuresOf(test::sampleMotion(other, "other", 300, 0.0, 30.0, 0.002, 5)));
  corpus.clips.push_back(featuresOf(test::sampleMotion(motion, "short", 40, 0.0, 30.0, 0.002, 6)));
  corpus.fps = {30.0, 30.0, 30.0, 30.0};
  corpus.index.clips = corpus.clips;
  corpus.index.fps = corpus.fps;
  return corpus;
}

// Eq. 3 pair by pair, then the same selection rule: the reference.
std::vector<MotionMatch> directScan(const Corpus& corpus, const PoseFeatures& query, int count,
                                    std::int64_t separation) {
  const int window = static_cast<int>(query.frameCount() / 2);
  std::vector<MotionMatch> all;
  for (std::size_t c = 0; c < corpus.clips.size(); ++c) {
    const PoseFeatures& clip = corpus.clips[c];
    if (clip.frameCount() < query.frameCount()) continue;
    std::vector<MotionMatch> candidates;
    for (std::int64_t q = 0; q < clip.frameCount(); ++q) {
      const float cost = distMotion(query, window - 1, clip, q, window);
      if (!std::isnan(cost)) {
        candidates.push_back({static_cast<int>(c), q + 1 - window, q + window, cost});
      }
    }
    std::sort(candidates.begin(), candidates.end(), [](const MotionMatch& x, const MotionMatch& y) {
      return x.cost < y.cost || (x.cost == y.cost && x.firstFrame < y.firstFrame);
    });
    std::vector<MotionMatch> kept;
    for (const MotionMatch& m : candidates) {
      if (static_cast<int>(kept.size()) == count) break;
      if (std::all_of(kept.begin(), kept.end(), [&](const MotionMatch& k) {
            return std::abs(k.firstFrame - m.firstFrame) >= separation;
          })) {
        kept.push_back(m);
      }
    }
    all.insert(all.end(), kept.begin(), kept.end());
  }
  std::sort(all.begin(), all.end(), [](const MotionMatch& x, const MotionMatch& y) {
    return x.cost < y.cost || (x.cost == y.cost && x.clip < y.clip);
  });
  all.resize(std::min<std::size_t>(all.size(), static_cast<std::size_t>(count)));
  return all;
}

TEST(MotionSearch, TheBestWindowsAreThoseOfADirectScan) {
  const Corpus corpus = makeCorpus();
  const test::ArticulatedMotion motion(11);
  const PoseFeatures query =
      featuresOf(test::sampleMotion(motion, "query", 60, 75.0, 30.0, 0.004, 9));
  MotionSearchOptions options;
  options.count = 8;
  auto found = searchMotion(corpus.index, query, options);
  ASSERT_TRUE(found.isOk()) << found.status().describe();
  const auto expected = directScan(corpus, query, 8, 30);
  ASSERT_EQ(found->size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ((*found)[i].clip, expected[i].clip) << i;
    EXPECT_EQ((*found)[i].firstFrame, expected[i].firstFrame) << i;
    EXPECT_NEAR((*found)[i].cost, expected[i].cost, 1e-5F) << i;
  }
  // The same moment of the motion: motion frame 75 is frame 62 of "b" and 28 of "d".
  ASSERT_GE(found->size(), 2U);
  const std::vector<std::pair<int, std::int64_t>> best = {
      {(*found)[0].clip, (*found)[0].firstFrame}, {(*found)[1].clip, (*found)[1].firstFrame}};
  EXPECT_NE(std::find(best.begin(), best.end(), std::pair<int, std::int64_t>{0, 62}), best.end());
  EXPECT_NE(std::find(best.begin(), best.end(), std::pair<int, std::int64_t>{1, 28}), best.end());
  EXPECT_LT((*found)[1].cost, 0.1F);  // the jitter of two takes (2 and 4 mm a coordinate)
  for (const MotionMatch& match : *found)
    EXPECT_NE(match.clip, 3) << "a clip shorter than the query has no window";
}

TEST(MotionSearch, AQueryCutFromAClipFindsItself) {
  const Corpus corpus = makeCorpus();
  auto query = sliceFeatures(corpus.clips[2], 100, 48);
  ASSERT_TRUE(query.isOk());
  auto found = searchMotion(corpus.index, *query, {.count = 1});
  ASSERT_TRUE(found.isOk());
  ASSERT_EQ(found->size(), 1U);
  EXPECT_EQ(found->front(), (MotionMatch{2, 100, 147, 0.0F}));
  EXPECT_FALSE(sliceFeatures(corpus.clips[2], 290, 20).isOk());
  auto odd = sliceFeatures(corpus.clips[2], 0, 31);
  ASSERT_TRUE(odd.isOk());
  EXPECT_FALSE(searchMotion(corpus.index, *odd, {}).isOk());
}

TEST(MotionSearchIndex, ReadsBackExactlyAndRefusesDamage) {
  const Corpus corpus = makeCorpus();
  const auto file = std::filesystem::temp_directory_path() /
                    ("segue-search-index-" + std::to_string(::getpid()) + ".bin");
  ASSERT_TRUE(writeMotionSearchIndex(file, corpus.clips, corpus.fps).isOk());
  auto index = readMotionSearchIndex(file);
  ASSERT_TRUE(index.isOk()) << index.status().describe();
  ASSERT_EQ(index->clips.size(), corpus.clips.size());
  EXPECT_EQ(index->frames(), 200 + 150 + 300 + 40);
  EXPECT_TRUE(index->spec == FeatureSpec{});
  for (std::size_t c = 0; c < corpus.clips.size(); ++c) {
    const PoseFeatures& a = corpus.clips[c];
    const PoseFeatures& b = index->clips[c];
    EXPECT_EQ(a.name(), b.name());
    ASSERT_EQ(a.frameCount(), b.frameCount());
    EXPECT_EQ(a.validFrameCount(), b.validFrameCount());
    EXPECT_EQ(0, std::memcmp(a.coordinate(0, 0), b.coordinate(0, 0),
                             static_cast<std::size_t>(a.frameCount()) * 15 * sizeof(float)));
  }
  {
    std::fstream damaged(file, std::ios::in | std::ios::out | std::ios::binary);
    damaged.seekp(200);
    damaged.put('\x13');
  }
  auto bad = readMotionSearchIndex(file);
  ASSERT_FALSE(bad.isOk());
  EXPECT_EQ(bad.status().code(), StatusCode::Malformed);
  EXPECT_NE(bad.status().describe().find(file.string()), std::string::npos);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace segue
