// Person segmentation per frame: real Kinect v1 frames (shared/data/skeltrack_depth, person
// only) and a synthetic 640x480 stage with floor, wall and a person-sized box, at the default
// options and with a pixel stride of 2.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "segue/cloud/PersonSegmenter.h"

namespace {

using namespace segue;

DepthFrame stageFrame() {
  const Intrinsics k = Intrinsics::kinectV1();
  DepthFrame frame(k);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double rx = (u - k.cx) / k.fx, ry = (v - k.cy) / k.fy;
      double z = ry > 0 ? std::min(4.0, 1.0 / ry) : 4.0;
      if (std::abs(rx * 2.5) < 0.25 && ry * 2.5 > -0.7 && ry * 2.5 < 1.0) z = std::min(z, 2.5);
      frame.at(u, v) = static_cast<std::uint16_t>(z * 1000.0);
    }
  }
  return frame;
}

void segment(benchmark::State& state, const DepthFrame& frame, const Eigen::Vector3f& seed) {
  PersonSegmenterOptions options;
  options.pixelStride = static_cast<int>(state.range(0));
  const PersonSegmenter segmenter(options);
  std::size_t points = 0;
  for (auto _ : state) {
    auto person = segmenter.run(frame, std::span(&seed, 1));
    if (!person) {
      state.SkipWithError(person.status().describe().c_str());
      return;
    }
    points = person->points.size();
  }
  state.counters["person_points"] = static_cast<double>(points);
}

void BM_SegmentStage(benchmark::State& state) {
  static const DepthFrame frame = stageFrame();
  segment(state, frame, Eigen::Vector3f(0, 0.1F, 2.5F));
}

void BM_SegmentSkeltrack(benchmark::State& state) {
  const std::filesystem::path file = std::filesystem::path(SEGUE_SHARED_DATA_DIR) /
                                     "skeltrack_depth" / "depth-data-1051883281.raw";
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("shared data not present");
    return;
  }
  std::vector<std::uint16_t> mm(640 * 480);
  std::ifstream(file, std::ios::binary).read(reinterpret_cast<char*>(mm.data()), 640 * 480 * 2);
  Intrinsics k;
  k.fx = k.fy = 580;
  k.cx = 320;
  k.cy = 240;
  const DepthFrame frame(k, mm);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto all = depthToCloud(frame);
  for (const auto& p : all)
    sum += p.cast<double>();
  segment(state, frame, (sum / static_cast<double>(all.size())).cast<float>());
}

BENCHMARK(BM_SegmentStage)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentSkeltrack)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
