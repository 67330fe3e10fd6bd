// A corpus cut into blocks of clip pairs gives what the whole computation gives: the motion
// graph of buildMotionGraph, the min-pooled all-pairs field, and the same result again when it
// is resumed from checkpoints, damaged ones included.

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "MotionTestClips.h"
#include "segue/analysis/MotionGraphExport.h"
#include "segue/analysis/SimilarityMatrix.h"
#include "segue/corpus/CorpusAssembly.h"
#include "segue/corpus/CorpusCheckpoint.h"

namespace segue {
namespace {

// A motion swung back and forth with a period of `period` frames: repeats, so it has a loop.
SkeletonTrack swinging(const test::ArticulatedMotion& motion, const std::string& name,
                       std::int64_t frames, double period, double noise, std::uint64_t seed) {
  SkeletonTrack track(name, TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  test::SeededRandom random(seed);
  std::vector<Eigen::Vector3f> positions;
  const std::vector<TrackingState> states(20, TrackingState::Tracked);
  const std::vector<float> confidences(20, 1.0F);
  for (std::int64_t f = 0; f < frames; ++f) {
    motion.pose(2.0 * std::sin(6.283185307179586 * static_cast<double>(f) / period), positions);
    for (auto& p : positions) {
      for (int axis = 0; axis < 3; ++axis)
        p[axis] += static_cast<float>(noise * random.normal());
    }
    track.appendFrame(static_cast<double>(f) / 30.0, positions, states, confidences);
  }
  return track;
}

struct TestCorpus {
  std::vector<SkeletonTrack> tracks;
  std::vector<PoseFeatures> features;
  std::vector<CorpusClip> clips;
  std::vector<MotionGraphClipInput> inputs;
};

// Five takes of one motion (three swinging, two free), of different lengths and phases.
TestCorpus makeCorpus() {
  const test::ArticulatedMotion motion(11);
  TestCorpus corpus;
  corpus.tracks.push_back(swinging(motion, "swing-a", 260, 70.0, 0.002, 1));
  corpus.tracks.push_back(test::sampleMotion(motion, "free-b", 200, 13.0, 30.0, 0.002, 2));
  corpus.tracks.push_back(swinging(motion, "swing-c", 330, 90.0, 0.003, 3));
  corpus.tracks.push_back(test::sampleMotion(motion, "free-d", 150, 47.0, 30.0, 0.002, 4));
  corpus.tracks.push_back(swinging(motion, "swing-e", 180, 60.0, 0.002, 5));
  for (const SkeletonTrack& track : corpus.tracks) {
    auto features = PoseFeatures::extract(track, FeatureSpec{});
    EXPECT_TRUE(features.isOk());
    features->setName(track.name());
    corpus.features.push_back(std::move(features).value());
    corpus.clips.push_back({track.name(), track.frameCount(), 30.0});
  }
  for (const SkeletonTrack& track : corpus.tracks)
    corpus.inputs.push_back({track.name(), &track, 30.0});
  return corpus;
}

CorpusOptions smallBlocks() {
  CorpusOptions options;
  options.blockPairs = 1e5;  // several blocks even for this small corpus
  options.overviewCells = 64;
  return options;
}

CorpusPlan planOf(const TestCorpus& corpus, const CorpusOptions& options) {
  auto plan = CorpusPlan::make(corpus.clips, options, corpusContentKey(corpus.features));
  EXPECT_TRUE(plan.isOk()) << plan.status().describe();
  return std::move(plan).value();
}

std::vector<CorpusBlockResult> computeAll(const CorpusPlan& plan, const TestCorpus& corpus) {
  std::vector<CorpusBlockResult> blocks;
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(plan.blocks().size()); ++b) {
    auto block = computeCorpusBlock(plan, corpus.features, b, CancellationToken{});
    EXPECT_TRUE(block.isOk()) << block.status().describe();
    blocks.push_back(std::move(block).value());
  }
  return blocks;
}

class TempFolder {
 public:
  explicit TempFolder(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("segue-corpus-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
  }
  ~TempFolder() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

TEST(CorpusPlan, BlocksCoverEveryClipPairOnceInOrder) {
  const TestCorpus corpus = makeCorpus();
  const CorpusPlan plan = planOf(corpus, smallBlocks());
  EXPECT_EQ(plan.pairCount(), 15);  // 5 clips: 5 self pairs and 10 others
  EXPECT_GT(plan.blocks().size(), 3U);
  std::set<std::pair<int, int>> seen;
  std::int64_t next = 0;
  double cost = 0.0;
  for (const CorpusBlock& block : plan.blocks()) {
    EXPECT_EQ(block.firstPair, next);
    EXPECT_GT(block.endPair, block.firstPair);
    next = block.endPair;
    cost += block.framePairs;
    for (std::int64_t k = block.firstPair; k < block.endPair; ++k) {
      const CorpusPair pair = plan.pair(k);
      EXPECT_LE(pair.a, pair.b);
      EXPECT_TRUE(seen.insert({pair.a, pair.b}).second);
    }
  }
  EXPECT_EQ(next, plan.pairCount());
  EXPECT_EQ(seen.size(), 15U);
  EXPECT_DOUBLE_EQ(cost, plan.totalFramePairs());
  EXPECT_EQ(plan.totalFrames(), 260 + 200 + 330 + 150 + 180);
  EXPECT_EQ(plan.frameOffset(2), 460);

  // Other options or other data: another run key.
  CorpusOptions other = smallBlocks();
  other.transitions.threshold = 0.4;
  EXPECT_NE(planOf(corpus, other).key(), plan.key());
  auto moved = CorpusPlan::make(corpus.clips, smallBlocks(), corpusContentKey(corpus.features) + 1);
  ASSERT_TRUE(moved.isOk());
  EXPECT_NE(moved->key(), plan.key());
}

TEST(Corpus, GraphIsTheMotionGraphOfTheSameClips) {
  const TestCorpus corpus = makeCorpus();
  for (const double coverage : {0.0, 0.9}) {
    CorpusOptions options = smallBlocks();
    options.transitions.maxEdgesPerPair = 0;  // every minimum, as buildMotionGraph searches
    const CorpusPlan plan = planOf(corpus, options);
    const std::vector<CorpusBlockResult> blocks = computeAll(plan, corpus);
    const CorpusGraphOptions graph{.targetCoverage = coverage};
    auto assembled = assembleCorpus(plan, blocks, graph);
    ASSERT_TRUE(assembled.isOk()) << assembled.status().describe();

    auto direct = buildMotionGraph(corpus.inputs, corpusGraphBuildOptions(plan.options(), graph));
    ASSERT_TRUE(direct.isOk()) << direct.status().describe();
    EXPECT_EQ(motionGraphToJson(assembled->build.graph), motionGraphToJson(direct->graph))
        << "coverage " << coverage;
    ASSERT_EQ(assembled->build.loops.size(), direct->loops.size());
    int loops = 0;
    for (std::size_t c = 0; c < direct->loops.size(); ++c) {
      ASSERT_EQ(assembled->build.loops[c].has_value(), direct->loops[c].has_value()) << c;
      if (direct->loops[c]) {
        ++loops;
        EXPECT_EQ(assembled->build.loops[c]->from, direct->loops[c]->from);
        EXPECT_EQ(assembled->build.loops[c]->to, direct->loops[c]->to);
      } else {
        EXPECT_EQ(assembled->build.loopStatus[c].message(), direct->loopStatus[c].message());
      }
    }
    EXPECT_GE(loops, 3);  // the swinging takes repeat
    EXPECT_GT(assembled->build.transitionCount, 0);
  }
}

TEST(Corpus, OverviewIsTheMinimumOfEachCellOfTheWholeField) {
  const TestCorpus corpus = makeCorpus();
  const CorpusPlan plan = planOf(corpus, smallBlocks());
  auto assembled = assembleCorpus(plan, computeAll(plan, corpus), {});
  ASSERT_TRUE(assembled.isOk());
  const std::int64_t cells = plan.overviewCells();
  const std::int64_t size = plan.overviewCellFrames();
  EXPECT_EQ(size, (plan.totalFrames() + 63) / 64);
  std::vector<float> expected(static_cast<std::size_t>(cells * cells), NAN);
  for (std::size_t a = 0; a < corpus.features.size(); ++a) {
    for (std::size_t b = 0; b < corpus.features.size(); ++b) {
      const SimilarityMatrix field =
          computeSimilarityMatrixReference(corpus.features[a], corpus.features[b], 5);
      for (std::int64_t p = 0; p < field.rows(); ++p) {
        for (std::int64_t q = 0; q < field.cols(); ++q) {
          const float value = field.at(p, q);
          if (std::isnan(value)) continue;
          const std::int64_t r = (plan.frameOffset(static_cast<int>(a)) + p) / size;
          const std::int64_t c = (plan.frameOffset(static_cast<int>(b)) + q) / size;
          float& cell = expected[static_cast<std::size_t>(r * cells + c)];
          if (!(cell <= value)) cell = value;
        }
      }
    }
  }
  int defined = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(std::isnan(expected[i]), std::isnan(assembled->overview[i])) << "cell " << i;
    if (std::isnan(expected[i])) continue;
    ++defined;
    EXPECT_NEAR(assembled->overview[i], expected[i], 1e-4F) << "cell " << i;
  }
  EXPECT_GT(defined, 3000);
}

TEST(CorpusCheckpoint, ResumedRunsGiveTheSameResultAndRecomputeDamage) {
  const TestCorpus corpus = makeCorpus();
  const CorpusPlan plan = planOf(corpus, smallBlocks());
  const std::vector<CorpusBlockResult> reference = computeAll(plan, corpus);
  TempFolder folder("resume");
  const CorpusCheckpoint checkpoint(folder.path() / "checkpoints");

  // A run stopped after three blocks (as by a kill between block writes).
  for (std::int64_t b = 0; b < 3; ++b)
    ASSERT_TRUE(checkpoint.save(reference[static_cast<std::size_t>(b)], plan.key()).isOk());
  // One of them damaged afterwards, and a block of another run beside them.
  {
    std::fstream file(checkpoint.fileOf(1), std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(40);
    file.put('\x7f');
  }
  CorpusOptions other = smallBlocks();
  other.transitions.threshold = 0.3;
  const CorpusPlan otherPlan = planOf(corpus, other);
  ASSERT_TRUE(checkpoint.save(computeAll(otherPlan, corpus)[3], otherPlan.key()).isOk());

  CorpusRunStats stats;
  auto resumed = runCorpusBlocks(plan, corpus.features, checkpoint, {}, &stats);
  ASSERT_TRUE(resumed.isOk()) << resumed.status().describe();
  EXPECT_EQ(stats.resumed, 2);
  EXPECT_EQ(stats.damaged, 1);
  EXPECT_EQ(stats.otherRun, 1);
  EXPECT_EQ(stats.computed, static_cast<std::int64_t>(plan.blocks().size()) - 2);
  ASSERT_EQ(resumed->size(), reference.size());
  for (std::size_t b = 0; b < reference.size(); ++b)
    EXPECT_TRUE((*resumed)[b].sameResult(reference[b])) << "block " << b;

  // What a writer killed mid-write leaves (its temporary file) is removed by the next run.
  const std::filesystem::path leftover = checkpoint.folder() / ".block-2.tmp-99999-0.bin";
  std::ofstream(leftover) << "half a block";

  // Everything is checkpointed now: a rerun computes nothing.
  CorpusRunStats again;
  ASSERT_TRUE(runCorpusBlocks(plan, corpus.features, checkpoint, {}, &again).isOk());
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(again.resumed, static_cast<std::int64_t>(plan.blocks().size()));
  EXPECT_FALSE(std::filesystem::exists(leftover));
}

TEST(CorpusBlock, EncodingRoundTripsAndRefusesDamage) {
  const TestCorpus corpus = makeCorpus();
  const CorpusPlan plan = planOf(corpus, smallBlocks());
  const std::vector<CorpusBlockResult> blocks = computeAll(plan, corpus);
  for (const CorpusBlockResult& block : blocks) {
    const std::string bytes = encodeCorpusBlock(block, plan.key());
    auto decoded = decodeCorpusBlock(bytes, plan, "block");
    ASSERT_TRUE(decoded.isOk()) << decoded.status().describe();
    EXPECT_TRUE(decoded->sameResult(block));
    EXPECT_EQ(decoded->seconds, block.seconds);
  }
  const std::string bytes = encodeCorpusBlock(blocks.front(), plan.key());
  auto cut = decodeCorpusBlock(bytes.substr(0, bytes.size() - 9), plan, "cut.bin");
  ASSERT_FALSE(cut.isOk());
  EXPECT_EQ(cut.status().code(), StatusCode::Malformed);
  EXPECT_NE(cut.status().describe().find("cut.bin"), std::string::npos);
  auto foreign = decodeCorpusBlock(encodeCorpusBlock(blocks.front(), plan.key() ^ 1U), plan, "x");
  ASSERT_FALSE(foreign.isOk());
  EXPECT_EQ(foreign.status().code(), StatusCode::Unsupported);
  EXPECT_FALSE(decodeCorpusBlock("SEGCORP1", plan, "short").isOk());
}

TEST(CorpusBlock, CancelledBlocksSayCancelled) {
  const TestCorpus corpus = makeCorpus();
  const CorpusPlan plan = planOf(corpus, smallBlocks());
  CancellationToken token;
  token.cancel();
  auto block = computeCorpusBlock(plan, corpus.features, 0, token);
  ASSERT_FALSE(block.isOk());
  EXPECT_EQ(block.status().code(), StatusCode::Cancelled);
}

}  // namespace
}  // namespace segue
