// Self-loops against tagged repetitions: on MSRC-12 sequences (each about ten repetitions of one
// gesture, every repetition's action point tagged), a loop spans one repetition when its length
// is within 20 % of the median tag interval. Prints every sequence, the figure per person and per
// gesture, and with --lopo the leave-one-person-out choice of the rule's parameters from a grid
// (tune on the other people, measure on the held-out one).
//
//   evaluate_self_loops <folder of MSRC-12 .csv + .tagstream> [--lopo] [--quiet]

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "segue/analysis/SelfLoop.h"
#include "segue/capture/Msrc12Reader.h"

namespace segue {
namespace {

struct Sequence {
  std::string name;
  Msrc12Name id;
  double fps = 30.0;
  double interval = 0.0;  // median tag interval, frames
  PoseFeatures features;
};

struct Outcome {
  bool hit = false;
  double error = 1.0;  // |loop length / interval - 1|, 1 without a loop
  std::string text;    // loop or reason
};

constexpr double kTolerance = 0.2;

Outcome evaluate(const Sequence& sequence, const SelfLoopOptions& options) {
  Result<SelfLoop> loop = detectSelfLoop(sequence.features, sequence.fps, options);
  Outcome outcome;
  if (!loop) {
    outcome.text = loop.status().message();
    return outcome;
  }
  const double ratio = static_cast<double>(loop->length) / sequence.interval;
  outcome.error = std::min(1.0, std::abs(ratio - 1.0));
  outcome.hit = outcome.error <= kTolerance;
  char text[256];
  std::snprintf(text, sizeof text, "%lld -> %lld: %lld frames, %.2f x, cost %.3f, period %.0f%s%s",
                static_cast<long long>(loop->to), static_cast<long long>(loop->from),
                static_cast<long long>(loop->length), ratio, static_cast<double>(loop->cost),
                loop->periodFrames, loop->note.empty() ? "" : "; ", loop->note.c_str());
  outcome.text = text;
  return outcome;
}

std::vector<SelfLoopOptions> grid(const SelfLoopOptions& base) {
  std::vector<SelfLoopOptions> all;
  for (const double maxPeriod : {base.maxPeriodSeconds}) {
    for (const double strong : {0.2, 0.3, 0.35, 0.4, 0.5}) {
      for (const double depth : {0.05, 0.1, 0.15, 0.25}) {
        for (const double tolerance : {0.05, 0.1, 0.15}) {
          for (const double margin : {0.0, 0.1, 0.15, 0.2}) {
            SelfLoopOptions options = base;
            options.submultipleMargin = margin;
            options.maxPeriodSeconds = maxPeriod;
            options.strongMinimum = strong;
            options.minRepetitionDepth = depth;
            options.periodTolerance = tolerance;
            all.push_back(options);
          }
        }
      }
    }
  }
  return all;
}

std::string describe(const SelfLoopOptions& o) {
  char text[200];
  std::snprintf(text, sizeof text,
                "max period %.0f s, strong %.2f, depth %.2f, tolerance %.2f, submultiple %.2f",
                o.maxPeriodSeconds, o.strongMinimum, o.minRepetitionDepth, o.periodTolerance,
                o.submultipleMargin);
  return text;
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: evaluate_self_loops <msrc12 folder> [--lopo] [--quiet]\n";
    return 2;
  }
  const std::filesystem::path folder = argv[1];
  bool lopo = false;
  bool quiet = false;
  for (int i = 2; i < argc; ++i) {
    lopo = lopo || std::string(argv[i]) == "--lopo";
    quiet = quiet || std::string(argv[i]) == "--quiet";
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Sequence> sequences;
  for (const auto& file : files) {
    const auto id = parseMsrc12Name(file.stem().string());
    Result<Capture> capture = readMsrc12(file);
    if (!id || !capture) {
      std::cerr << file << ": skipped ("
                << (capture ? "not an MSRC-12 name" : capture.status().describe()) << ")\n";
      continue;
    }
    const std::optional<double> interval = medianMarkerInterval(capture->markers());
    Result<PoseFeatures> features = PoseFeatures::extract(capture->tracks()[0], FeatureSpec{});
    if (!interval || !features) {
      std::cerr << file << ": skipped (fewer than two tags or no features)\n";
      continue;
    }
    sequences.push_back(
        {file.stem().string(), *id, capture->fps(), *interval, std::move(*features)});
  }
  std::cout << sequences.size() << " tagged sequences\n";
  // --profile <name>: the lag profile the repetition rule reads, one lag per line.
  for (int i = 2; i + 1 < argc; ++i) {
    if (std::string(argv[i]) != "--profile") continue;
    for (const Sequence& s : sequences) {
      if (s.name != argv[i + 1]) continue;
      Result<LagProfile> profile = computeLagProfile(s.features, s.fps, SelfLoopOptions{});
      if (!profile) return 1;
      for (std::size_t lag = 0; lag < profile->meanDistMotion.size(); ++lag)
        std::printf("%zu %.4f\n", lag, profile->meanDistMotion[lag]);
      std::printf("period %lld\n", static_cast<long long>(profile->periodFrames));
    }
    return 0;
  }

  // Defaults: every sequence, then per person and per gesture.
  SelfLoopOptions defaults;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--strong") defaults.strongMinimum = std::stod(argv[i + 1]);
    if (std::string(argv[i]) == "--max-period") defaults.maxPeriodSeconds = std::stod(argv[i + 1]);
    if (std::string(argv[i]) == "--tolerance") defaults.periodTolerance = std::stod(argv[i + 1]);
    if (std::string(argv[i]) == "--depth") defaults.minRepetitionDepth = std::stod(argv[i + 1]);
    if (std::string(argv[i]) == "--submultiple")
      defaults.submultipleMargin = std::stod(argv[i + 1]);
  }
  std::map<int, std::pair<int, int>> byPerson;
  std::map<int, std::pair<int, int>> byGesture;
  int hits = 0;
  for (const Sequence& s : sequences) {
    const Outcome outcome = evaluate(s, defaults);
    hits += outcome.hit ? 1 : 0;
    byPerson[s.id.person].first += outcome.hit ? 1 : 0;
    ++byPerson[s.id.person].second;
    byGesture[s.id.gesture].first += outcome.hit ? 1 : 0;
    ++byGesture[s.id.gesture].second;
    if (!quiet || !outcome.hit) {
      std::printf("%-14s G%-2d p%02d %5lld frames, interval %5.1f: %s %s\n", s.name.c_str(),
                  s.id.gesture, s.id.person, static_cast<long long>(s.features.frameCount()),
                  s.interval, outcome.hit ? "hit " : "MISS", outcome.text.c_str());
    }
  }
  std::printf("defaults: %d of %zu (%.1f %%)\n", hits, sequences.size(),
              100.0 * hits / static_cast<double>(sequences.size()));
  for (const auto& [person, count] : byPerson)
    std::printf("  person %d: %d of %d\n", person, count.first, count.second);
  for (const auto& [gesture, count] : byGesture)
    std::printf("  G%d: %d of %d\n", gesture, count.first, count.second);
  if (!lopo) return 0;

  // Leave one person out: the grid's best setting on the other people, measured on this one.
  const std::vector<SelfLoopOptions> settings = grid(defaults);
  std::vector<std::vector<char>> hit(settings.size(), std::vector<char>(sequences.size(), 0));
  std::vector<std::vector<double>> error(settings.size(), std::vector<double>(sequences.size()));
  for (std::size_t k = 0; k < settings.size(); ++k) {
    for (std::size_t i = 0; i < sequences.size(); ++i) {
      const Outcome outcome = evaluate(sequences[i], settings[k]);
      hit[k][i] = outcome.hit ? 1 : 0;
      error[k][i] = outcome.error;
    }
  }
  int heldOutHits = 0;
  for (const auto& [person, count] : byPerson) {
    // Most hits on the other people; ties go to loops closer to the interval.
    std::size_t best = 0;
    int bestTrain = -1;
    double bestError = 0.0;
    for (std::size_t k = 0; k < settings.size(); ++k) {
      int train = 0;
      double trainError = 0.0;
      for (std::size_t i = 0; i < sequences.size(); ++i) {
        if (sequences[i].id.person == person) continue;
        train += hit[k][i];
        trainError += error[k][i];
      }
      if (train > bestTrain || (train == bestTrain && trainError < bestError)) {
        bestTrain = train;
        bestError = trainError;
        best = k;
      }
    }
    int test = 0;
    for (std::size_t i = 0; i < sequences.size(); ++i)
      if (sequences[i].id.person == person) test += hit[best][i];
    heldOutHits += test;
    std::printf("held out person %d: %d of %d (trained on the others: %d of %zu) with %s\n", person,
                test, count.second, bestTrain,
                sequences.size() - static_cast<std::size_t>(count.second),
                describe(settings[best]).c_str());
  }
  std::printf("leave-one-person-out: %d of %zu (%.1f %%)\n", heldOutHits, sequences.size(),
              100.0 * heldOutHits / static_cast<double>(sequences.size()));
  return 0;
}

}  // namespace
}  // namespace segue

int main(int argc, char** argv) {
  return segue::run(argc, argv);
}
