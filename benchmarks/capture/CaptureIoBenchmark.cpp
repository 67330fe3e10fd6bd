// Capture I/O speed: decoding 16-bit PNG depth frames, and decoding plus turning each frame into
// a point cloud, on a generated 640x480 capture and on the sample sessions' captures when they
// have been generated (or on the capture folders given as arguments). Results are in
// docs/benchmarks.md ("Capture I/O").

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

constexpr std::int64_t kGeneratedFrames = 60;

// splitmix64 with Box-Muller normals: the same frames on every machine.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  double uniform() { return (static_cast<double>(next() >> 11U) + 0.5) * 0x1.0p-53; }
  double normal() {
    return std::sqrt(-2.0 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
  }

 private:
  std::uint64_t state_;
};

struct Sphere {
  Eigen::Vector3d centre;
  double radius;
};

// A room (floor 1 m below the camera, wall 4 m ahead) with a figure of spheres swinging its
// arms, with Kinect-like axial noise growing with distance squared and a few missing readings:
// realistic enough that PNG compression and cloud sizes resemble a real capture's.
class SceneDepthSource final : public DepthSource {
 public:
  std::int64_t frameCount() const override { return kGeneratedFrames; }
  Intrinsics intrinsics() const override { return Intrinsics::kinectV1(); }
  std::string describe() const override { return "generated scene"; }

  Result<DepthFrame> read(std::int64_t frame) const override {
    const Intrinsics k = intrinsics();
    const std::vector<Sphere> body = figure(frame);
    // Only rays through the figure's image bounds can hit it.
    double left = 1e9, right = -1e9, top = 1e9, bottom = -1e9;
    for (const Sphere& sphere : body) {
      const double z = sphere.centre.z() - sphere.radius;
      left = std::min(left, k.fx * (sphere.centre.x() - sphere.radius) / z + k.cx);
      right = std::max(right, k.fx * (sphere.centre.x() + sphere.radius) / z + k.cx);
      top = std::min(top, k.fy * (sphere.centre.y() - sphere.radius) / z + k.cy);
      bottom = std::max(bottom, k.fy * (sphere.centre.y() + sphere.radius) / z + k.cy);
    }
    Random random(0x5e9eULL + static_cast<std::uint64_t>(frame));
    DepthFrame depth(k);
    for (int v = 0; v < k.height; ++v) {
      const double ry = (v - k.cy) / k.fy;
      for (int u = 0; u < k.width; ++u) {
        const double rx = (u - k.cx) / k.fx;
        double z = 4.0;                           // wall
        if (ry > 0.0) z = std::min(z, 1.0 / ry);  // floor at y = 1 m
        if (u >= left && u <= right && v >= top && v <= bottom) {
          const double a = rx * rx + ry * ry + 1.0;
          for (const Sphere& sphere : body) {
            const Eigen::Vector3d& c = sphere.centre;
            const double b = -2.0 * (rx * c.x() + ry * c.y() + c.z());
            const double cc = c.squaredNorm() - sphere.radius * sphere.radius;
            const double discriminant = b * b - 4.0 * a * cc;
            if (discriminant >= 0.0) z = std::min(z, (-b - std::sqrt(discriminant)) / (2.0 * a));
          }
        }
        if (random.uniform() < 0.01) continue;  // no reading
        const double noisy = z + (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4)) * random.normal();
        depth.at(u, v) = static_cast<std::uint16_t>(std::lround(noisy * 1000.0));
      }
    }
    return depth;
  }

 private:
  static std::vector<Sphere> figure(std::int64_t frame) {
    const double swing = 0.8 * std::sin(static_cast<double>(frame) * 0.2);
    const Eigen::Vector3d hips(0.0, 0.1, 2.5);
    std::vector<Sphere> spheres{{hips, 0.17},
                                {hips + Eigen::Vector3d(0, -0.25, 0), 0.19},
                                {hips + Eigen::Vector3d(0, -0.5, 0), 0.18},
                                {hips + Eigen::Vector3d(0, -0.78, 0), 0.11}};
    for (double side : {-1.0, 1.0}) {
      for (int i = 1; i <= 5; ++i) {  // arms
        const double t = 0.12 * i;
        spheres.push_back({hips + Eigen::Vector3d(side * (0.2 + t * std::cos(swing)),
                                                  -0.6 + side * t * std::sin(swing), 0.0),
                           0.05});
      }
      for (int i = 0; i <= 6; ++i) {  // legs
        spheres.push_back({hips + Eigen::Vector3d(side * 0.1, 0.12 * i, 0.0), 0.07});
      }
    }
    return spheres;
  }
};

void readDepth(benchmark::State& state, const Capture* capture) {
  const DepthSource& source = *capture->depthSource();
  std::int64_t frame = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto depth = source.read(frame);
    if (!depth) {
      state.SkipWithError(depth.status().describe().c_str());
      break;
    }
    bytes += depth->byteSize();
    benchmark::DoNotOptimize(depth->millimetres().data());
    frame = (frame + 1) % source.frameCount();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void readDepthAndCloud(benchmark::State& state, const Capture* capture) {
  const DepthSource& source = *capture->depthSource();
  std::vector<Eigen::Vector3f> points;
  std::int64_t frame = 0;
  double pointCount = 0.0;
  for (auto _ : state) {
    auto depth = source.read(frame);
    if (!depth) {
      state.SkipWithError(depth.status().describe().c_str());
      break;
    }
    depthToCloud(*depth, points);
    pointCount += static_cast<double>(points.size());
    benchmark::DoNotOptimize(points.data());
    frame = (frame + 1) % source.frameCount();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["points/frame"] = pointCount / static_cast<double>(state.iterations());
}

void writeDepth(benchmark::State& state, const Capture* capture, std::filesystem::path folder) {
  auto depth = capture->depthSource()->read(0);
  if (!depth) {
    state.SkipWithError(depth.status().describe().c_str());
    return;
  }
  const auto level = static_cast<int>(state.range(0));
  const auto file = folder / ("written_" + std::to_string(level) + ".png");
  for (auto _ : state) {
    if (Status written = writeDepthPng(*depth, file, level); !written) {
      state.SkipWithError(written.describe().c_str());
      break;
    }
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["KiB/frame"] = static_cast<double>(std::filesystem::file_size(file)) / 1024.0;
}

void openCapture(benchmark::State& state, std::filesystem::path folder) {
  for (auto _ : state) {
    auto capture = readNativeCapture(folder);
    if (!capture) {
      state.SkipWithError(capture.status().describe().c_str());
      break;
    }
    benchmark::DoNotOptimize(capture->frameCount());
  }
}

void registerCapture(const std::string& label, const Capture* capture) {
  benchmark::RegisterBenchmark(("ReadDepthPng/" + label).c_str(), readDepth, capture)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("ReadDepthAndCloud/" + label).c_str(), readDepthAndCloud, capture)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("OpenCapture/" + label).c_str(), openCapture, capture->sourcePath())
      ->Unit(benchmark::kMillisecond);
}

}  // namespace
}  // namespace segue

int main(int argc, char** argv) {
  using namespace segue;
  benchmark::Initialize(&argc, argv);
  std::random_device device;  // only names the temporary folder
  const std::filesystem::path scratch = std::filesystem::temp_directory_path() /
                                        ("segue-bench-capture-io-" + std::to_string(device()));
  std::filesystem::create_directories(scratch);

  Capture generated("generated_640x480", 30.0);
  generated.addTrack(SkeletonTrack::zeros(
      "sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()), kGeneratedFrames, 30.0));
  generated.setDepthSource(std::make_shared<SceneDepthSource>());
  if (Status written = writeNativeCapture(generated, scratch / "generated"); !written) {
    std::cerr << "cannot write the generated capture: " << written.describe() << "\n";
    return 1;
  }
  std::vector<std::unique_ptr<Capture>> captures;
  auto opened = readNativeCapture(scratch / "generated");
  if (!opened) {
    std::cerr << opened.status().describe() << "\n";
    return 1;
  }
  captures.push_back(std::make_unique<Capture>(std::move(opened).value()));
  registerCapture("generated_640x480", captures.back().get());
  for (int level : {1, 3, 6}) {
    benchmark::RegisterBenchmark("WriteDepthPng/generated_640x480", writeDepth,
                                 captures.back().get(), scratch)
        ->Arg(level)
        ->Unit(benchmark::kMillisecond);
  }

  // Capture folders named on the command line, else the gymnastics sample session's captures
  // when their frames have been generated.
  std::vector<std::filesystem::path> folders;
  std::error_code error;
  for (int i = 1; i < argc; ++i)
    folders.emplace_back(argv[i]);
  if (folders.empty()) {
    const std::filesystem::path samples =
        std::filesystem::path(SEGUE_SAMPLE_SESSIONS_DIR) / "gymnastics" / "captures";
    if (std::filesystem::is_directory(samples, error)) {
      for (const auto& entry : std::filesystem::directory_iterator(samples, error)) {
        if (isNativeCapture(entry.path())) folders.push_back(entry.path());
      }
    }
    std::sort(folders.begin(), folders.end());
  }
  for (const auto& folder : folders) {
    auto capture = readNativeCapture(folder);
    if (!capture || !capture->hasDepth()) {
      std::cerr << "skipping " << folder << ": "
                << (capture ? std::string("no depth stream") : capture.status().describe()) << "\n";
      continue;
    }
    captures.push_back(std::make_unique<Capture>(std::move(capture).value()));
    // "gymnastics/stretching_arms" for <session>/captures/stretching_arms.
    std::filesystem::path group = folder.parent_path();
    if (group.filename() == "captures") group = group.parent_path();
    registerCapture(group.filename().string() + "/" + folder.filename().string(),
                    captures.back().get());
  }

  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  captures.clear();
  std::filesystem::remove_all(scratch, error);
  return 0;
}
