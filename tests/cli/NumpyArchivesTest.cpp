// What Segue hands to Python: `segue export --out take.npz`, `segue similarity --out m.npz` and
// `segue graph --npz g.npz`, each loaded by numpy.load alone and checked against Segue's own
// numbers (the capture as Segue reads it, the .npy matrix, the graph's JSON).

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "CliRun.h"
#include "MotionTestClips.h"
#include "PythonNumpy.h"
#include "TestPaths.h"
#include "segue/analysis/MotionGraphExport.h"
#include "segue/capture/NativeFormat.h"
#include "segue/session/Session.h"

namespace segue {
namespace {

using Json = nlohmann::json;
using test::shellQuoted;

class NumpyArchives : public ::testing::Test {
 protected:
  Json load(const std::filesystem::path& file) const {
    const std::string python = test::pythonWithNumpy();
    EXPECT_FALSE(python.empty()) << "no python3 with numpy (scripts/install-deps.sh installs it)";
    if (python.empty()) return {};
    const test::PythonRun run =
        test::runPython(python, test::kNpzToJson, shellQuoted(file), scratch_.path());
    EXPECT_EQ(run.exitCode, 0) << run.err;
    return run.exitCode == 0 ? Json::parse(run.out) : Json();
  }

  // A capture of two takes of one motion: "first" plays motion time 0..8 s, "second" 4..8 then
  // 0..4 s, so the motion graph has transitions both ways. In "first", the left hand is lost in
  // frames 10..19.
  void writeTakes() {
    auto [first, second] = test::twoTakesOfOneMotion();
    const int hand = *first.jointSet().indexOf(Anatomy::HandLeft);
    for (std::int64_t f = 10; f < 20; ++f) {
      first.states(f)[static_cast<std::size_t>(hand)] = TrackingState::NotTracked;
      first.positions(f)[static_cast<std::size_t>(hand)] = Eigen::Vector3f::Zero();
    }
    for (const auto& [name, track] :
         {std::pair{"first", static_cast<const SkeletonTrack*>(&first)},
          std::pair{"second", static_cast<const SkeletonTrack*>(&second)}}) {
      Capture capture(name, 30.0);
      capture.addTrack(*track);
      ASSERT_TRUE(writeNativeCapture(capture, scratch_ / name).isOk());
    }
  }

  test::ScratchDir scratch_{"cli-numpy"};
};

// Every array of a track archive against the track Segue reads from the same file.
void expectTrackArchive(const Json& npz, const Capture& capture, const SkeletonTrack& track) {
  const std::int64_t frames = track.frameCount();
  const int joints = track.jointCount();
  ASSERT_TRUE(npz.contains("positions")) << npz.dump().substr(0, 200);
  EXPECT_EQ(npz["positions"]["dtype"], "float32");
  EXPECT_EQ(npz["positions"]["shape"], Json::array({frames, joints, 3}));
  EXPECT_EQ(npz["states"]["shape"], Json::array({frames, joints}));
  EXPECT_EQ(npz["timestamps"]["shape"], Json::array({frames}));
  EXPECT_EQ(npz["fps"]["values"][0].get<double>(), capture.fps());
  EXPECT_EQ(npz["capture"]["values"][0], capture.name());
  EXPECT_EQ(npz["track"]["values"][0], track.name());
  const Json& positions = npz["positions"]["values"];
  const Json& states = npz["states"]["values"];
  std::int64_t compared = 0;
  for (std::int64_t f = 0; f < frames; ++f) {
    EXPECT_EQ(npz["timestamps"]["values"][static_cast<std::size_t>(f)].get<double>(),
              track.timestamp(f));
    for (int j = 0; j < joints; ++j) {
      const auto sample = static_cast<std::size_t>(f * joints + j);
      const TrackingState state = track.states(f)[static_cast<std::size_t>(j)];
      ASSERT_EQ(states[sample].get<int>(), static_cast<int>(state)) << "frame " << f;
      for (int axis = 0; axis < 3; ++axis) {
        const Json& value = positions[sample * 3 + static_cast<std::size_t>(axis)];
        if (state == TrackingState::NotTracked) {
          ASSERT_TRUE(value.is_null()) << "an untracked joint is NaN, frame " << f;
        } else {
          ASSERT_EQ(value.get<float>(), track.position(f, j)[axis]) << "frame " << f;
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 0);
  for (int j = 0; j < joints; ++j) {
    EXPECT_EQ(npz["joint_names"]["values"][static_cast<std::size_t>(j)],
              track.jointSet().joint(j).name);
    EXPECT_EQ(npz["parents"]["values"][static_cast<std::size_t>(j)].get<int>(),
              track.jointSet().parent(j));
  }
}

TEST_F(NumpyArchives, AnExportedTrackHoldsTheCapturesPositionsStatesAndSkeleton) {
  writeTakes();
  const auto file = scratch_ / "first.npz";
  const test::CliRunResult run = test::runSegue(
      "export " + shellQuoted(scratch_ / "first") + " --out " + shellQuoted(file), scratch_.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_NE(run.out.find("(npz)"), std::string::npos) << run.out;
  Result<Capture> capture = openCapture(scratch_ / "first");
  ASSERT_TRUE(capture.isOk()) << capture.status().describe();
  const Json npz = load(file);
  expectTrackArchive(npz, *capture, *capture->track(TrackRole::Sensor));
  // Frames 10..19 lost the left hand: its positions are NaN there, not zeros.
  EXPECT_TRUE(npz["positions"]["values"][static_cast<std::size_t>((10 * 20 + 7) * 3)].is_null());
  EXPECT_EQ(npz["landmarks"]["values"][7], "HandLeft");
}

TEST_F(NumpyArchives, AnMsrc12TakeExportsWithItsKinectSkeletonAndRate) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_10_p06.csv", msrc12);
  const auto file = scratch_ / "take.npz";
  const test::CliRunResult run =
      test::runSegue("export " + shellQuoted(msrc12) + " --format npz --out " + shellQuoted(file),
                     scratch_.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  Result<Capture> capture = openCapture(msrc12);
  ASSERT_TRUE(capture.isOk()) << capture.status().describe();
  const Json npz = load(file);
  expectTrackArchive(npz, *capture, capture->tracks().front());
  EXPECT_EQ(npz["joint_set"]["values"][0], "kinect_v1");
  EXPECT_EQ(npz["parents"]["values"][0].get<int>(), -1);
}

TEST_F(NumpyArchives, ASimilarityArchiveHoldsTheMatrixOfTheNpyAndTheFramesOfItsRowsAndColumns) {
  writeTakes();
  const std::string captures =
      shellQuoted(scratch_ / "first") + " " + shellQuoted(scratch_ / "second");
  ASSERT_EQ(test::runSegue("similarity " + captures + " -q --window 5 --out " +
                               shellQuoted(scratch_ / "m.npy"),
                           scratch_.path())
                .exitCode,
            0);
  const test::CliRunResult run = test::runSegue(
      "similarity " + captures + " -q --window 5 --out " + shellQuoted(scratch_ / "m.npz"),
      scratch_.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const Json npz = load(scratch_ / "m.npz");
  ASSERT_TRUE(npz.contains("distances"));
  EXPECT_EQ(npz["distances"]["shape"], Json::array({240, 240}));
  EXPECT_EQ(npz["window"]["values"][0].get<int>(), 5);
  EXPECT_EQ(npz["row_capture"]["values"][0], "first");
  EXPECT_EQ(npz["col_capture"]["values"][0], "second");
  for (int i = 0; i < 240; ++i) {
    EXPECT_EQ(npz["row_frames"]["values"][static_cast<std::size_t>(i)].get<int>(), i);
    EXPECT_EQ(npz["col_frame_counts"]["values"][static_cast<std::size_t>(i)].get<int>(), 1);
  }
  // The same numbers as the bare .npy of the same command.
  const Json npy = [&] {
    const std::string python = test::pythonWithNumpy();
    const test::PythonRun loaded = test::runPython(
        python,
        "import json, sys, numpy as np\n"
        "a = np.load(sys.argv[1])\n"
        "b = np.load(sys.argv[2])['distances']\n"
        "print(json.dumps({'equal': bool(np.array_equal(a, b, equal_nan=True)), "
        "'defined': int(np.isfinite(b).sum()), 'low': float(np.nanmin(b))}))\n",
        shellQuoted(scratch_ / "m.npy") + " " + shellQuoted(scratch_ / "m.npz"), scratch_.path());
    EXPECT_EQ(loaded.exitCode, 0) << loaded.err;
    return loaded.exitCode == 0 ? Json::parse(loaded.out) : Json();
  }();
  EXPECT_TRUE(npy.value("equal", false));
  EXPECT_GT(npy.value("defined", 0), 200 * 200);
  EXPECT_LT(npy.value("low", 1.0), 0.05);  // the second take replays the first's motion

  // An overview: each row and column stands for a block of frames; the blocks cover every frame.
  ASSERT_EQ(test::runSegue("similarity " + captures + " -q --overview 16 --out " +
                               shellQuoted(scratch_ / "o.npz"),
                           scratch_.path())
                .exitCode,
            0);
  const Json overview = load(scratch_ / "o.npz");
  ASSERT_TRUE(overview.contains("row_frames"));
  const Json& firstFrames = overview["row_frames"]["values"];
  const Json& counts = overview["row_frame_counts"]["values"];
  ASSERT_EQ(firstFrames.size(), overview["distances"]["shape"][0].get<std::size_t>());
  std::int64_t covered = 0;
  for (std::size_t i = 0; i < firstFrames.size(); ++i) {
    EXPECT_EQ(firstFrames[i].get<std::int64_t>(), covered);
    covered += counts[i].get<std::int64_t>();
  }
  EXPECT_EQ(covered, 240);
  EXPECT_LE(firstFrames.size(), 16U);
}

// --frames: the archive holds those frames only; a similarity's rows keep the capture's frame
// numbers.
TEST_F(NumpyArchives, AFrameRangeKeepsItsFramesAndTheirNumbers) {
  writeTakes();
  const test::CliRunResult track =
      test::runSegue("export " + shellQuoted(scratch_ / "first") + " --frames 10:19 --out " +
                         shellQuoted(scratch_ / "part.npz"),
                     scratch_.path());
  ASSERT_EQ(track.exitCode, 0) << track.err;
  const Json part = load(scratch_ / "part.npz");
  ASSERT_TRUE(part.contains("positions"));
  EXPECT_EQ(part["positions"]["shape"], Json::array({10, 20, 3}));
  EXPECT_EQ(part["timestamps"]["values"][0].get<double>(), 0.0);
  // Frames 10..19 are the ones whose left hand was lost: every one of them.
  EXPECT_TRUE(part["positions"]["values"][static_cast<std::size_t>(7 * 3)].is_null());

  const test::CliRunResult matrix = test::runSegue(
      "similarity " + shellQuoted(scratch_ / "first") + " " + shellQuoted(scratch_ / "second") +
          " -q --frames 40:139 --frames-b 100: --out " + shellQuoted(scratch_ / "part-m.npz"),
      scratch_.path());
  ASSERT_EQ(matrix.exitCode, 0) << matrix.err;
  const Json m = load(scratch_ / "part-m.npz");
  ASSERT_TRUE(m.contains("distances"));
  EXPECT_EQ(m["distances"]["shape"], Json::array({100, 140}));
  EXPECT_EQ(m["row_frames"]["values"][0].get<int>(), 40);
  EXPECT_EQ(m["row_frames"]["values"][99].get<int>(), 139);
  EXPECT_EQ(m["col_frames"]["values"][0].get<int>(), 100);
  const test::CliRunResult wrong =
      test::runSegue("similarity " + shellQuoted(scratch_ / "first") +
                         " -q --frames 200:300 --out " + shellQuoted(scratch_ / "x.npz"),
                     scratch_.path());
  EXPECT_EQ(wrong.exitCode, 1);
  EXPECT_NE(wrong.err.find("--frames 200:300"), std::string::npos) << wrong.err;
}

TEST_F(NumpyArchives, AGraphArchiveHoldsTheNodesEdgesAndCostsOfTheGraphsJson) {
  writeTakes();
  const test::CliRunResult run = test::runSegue(
      "graph " + shellQuoted(scratch_ / "first") + " " + shellQuoted(scratch_ / "second") +
          " --all-minima --radius 10 --threshold 0.15 -q --out " +
          shellQuoted(scratch_ / "g.json") + " --npz " + shellQuoted(scratch_ / "g.npz"),
      scratch_.path());
  ASSERT_EQ(run.exitCode, 0) << run.err;
  Result<MotionGraph> graph = readMotionGraphJson(scratch_ / "g.json");
  ASSERT_TRUE(graph.isOk()) << graph.status().describe();
  ASSERT_GT(graph->edgeCount(EdgeKind::Transition), 0);
  const Json npz = load(scratch_ / "g.npz");
  ASSERT_TRUE(npz.contains("nodes"));
  EXPECT_EQ(npz["clip_names"]["values"], Json::array({"first", "second"}));
  EXPECT_EQ(npz["clip_frames"]["values"], Json::array({240, 240}));
  EXPECT_EQ(npz["nodes"]["shape"], Json::array({graph->nodeCount(), 3}));
  EXPECT_EQ(npz["edges"]["shape"], Json::array({graph->edgeCount(), 2}));
  EXPECT_EQ(npz["edge_kind_names"]["values"],
            Json::array({"continuation", "self_loop", "transition"}));
  for (int n = 0; n < graph->nodeCount(); ++n) {
    const GraphNode& node = graph->nodes()[static_cast<std::size_t>(n)];
    const auto at = static_cast<std::size_t>(3 * n);
    EXPECT_EQ(npz["nodes"]["values"][at].get<int>(), node.clip);
    EXPECT_EQ(npz["nodes"]["values"][at + 1].get<std::int64_t>(), node.firstFrame);
    EXPECT_EQ(npz["nodes"]["values"][at + 2].get<std::int64_t>(), node.lastFrame);
  }
  int transitions = 0;
  for (int e = 0; e < graph->edgeCount(); ++e) {
    const GraphEdge& edge = graph->edges()[static_cast<std::size_t>(e)];
    const auto at = static_cast<std::size_t>(e);
    EXPECT_EQ(npz["edges"]["values"][2 * at].get<int>(), edge.source);
    EXPECT_EQ(npz["edges"]["values"][2 * at + 1].get<int>(), edge.target);
    EXPECT_EQ(npz["edge_kinds"]["values"][at].get<int>(), static_cast<int>(edge.kind));
    EXPECT_EQ(npz["edge_frames"]["values"][4 * at + 1].get<std::int64_t>(), edge.sourceFrame);
    EXPECT_EQ(npz["edge_frames"]["values"][4 * at + 3].get<std::int64_t>(), edge.targetFrame);
    // The JSON keeps costs as decimal text; the archive as float32.
    EXPECT_NEAR(npz["edge_costs"]["values"][at].get<double>(), edge.cost, 1e-6);
    transitions += edge.kind == EdgeKind::Transition ? 1 : 0;
  }
  EXPECT_EQ(transitions, graph->edgeCount(EdgeKind::Transition));
}

}  // namespace
}  // namespace segue
