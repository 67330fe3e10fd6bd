#pragma once
// How a motion graph's self-loops and transitions are searched, as flags: `segue graph`,
// `animate` and `corpus` take them alike, and turn them into the same options here.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "TrackSelection.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/TransitionEdges.h"
#include "segue/session/ParameterKeys.h"

namespace segue::cli {

struct GraphSearchFlags {
  std::string track;  // role or track name; empty: re-estimated, else sensor, else the first
  int window = parameter_defaults::kSimilarityWindow;
  double threshold = kDefaultTransitionThreshold;
  int radius = 1;
  int maxPerPair = 0;
  std::vector<std::string> features;  // landmark names; empty: the default five
  std::string featureFrame = parameter_defaults::kSimilarityFeatureFrame;
  bool noLoops = false;
  std::string loopRule = parameter_defaults::kSelfLoopRule;
  double loopThreshold = SelfLoopOptions{}.threshold;
  double minLoopSeconds = SelfLoopOptions{}.minLoopSeconds;
  double maxPeriodSeconds = SelfLoopOptions{}.maxPeriodSeconds;
};

// `maxPerPairHelp` says what --max-per-pair keeps in this command.
inline void addGraphSearchFlags(CLI::App* app, GraphSearchFlags& f,
                                const std::string& maxPerPairHelp) {
  app->add_option("--track", f.track,
                  "Skeleton track: a role (sensor, reestimated, truth) or a track name "
                  "[default: reestimated, else sensor]");
  app->add_option("--window", f.window, "DistMotion window N (eq. 3)")->capture_default_str();
  app->add_option("--threshold", f.threshold, "Transition threshold: DistMotion in metres")
      ->capture_default_str();
  app->add_option("--radius", f.radius, "Local-minimum neighbourhood radius, frames")
      ->capture_default_str();
  app->add_option("--max-per-pair", f.maxPerPair, maxPerPairHelp)->capture_default_str();
  app->add_option("--features", f.features,
                  "Feature landmarks [default: Head HandLeft HandRight FootLeft FootRight]");
  app->add_option("--feature-frame", f.featureFrame, "root (hip-relative) or camera")
      ->capture_default_str();
  app->add_flag("--no-loops", f.noLoops, "Do not detect self-loops");
  app->add_option("--loop-rule", f.loopRule, "Self-loop rule: repetition or paper")
      ->capture_default_str();
  app->add_option("--loop-threshold", f.loopThreshold, "Self-loop DistMotion threshold, metres")
      ->capture_default_str();
  app->add_option("--min-loop", f.minLoopSeconds, "Shortest self-loop, seconds")
      ->capture_default_str();
  app->add_option("--max-period", f.maxPeriodSeconds,
                  "Repetition rule: longest repetition looked for, seconds")
      ->capture_default_str();
}

struct GraphSearchSettings {
  FeatureSpec features;
  TransitionOptions transitions;  // mode BestPair; the caller says otherwise
  SelfLoopOptions loops;
};

// The options the flags say, each validated; the message names the flag where one is wrong.
inline Result<GraphSearchSettings> graphSearchSettings(const GraphSearchFlags& f) {
  GraphSearchSettings s;
  auto spec = featureSpecFrom(f.features, f.featureFrame, "--feature-frame");
  if (!spec) return spec.status();
  s.features = std::move(spec).value();
  s.transitions.threshold = f.threshold;
  s.transitions.window = f.window;
  s.transitions.neighbourhoodRadius = f.radius;
  s.transitions.maxEdgesPerPair = f.maxPerPair;
  SEGUE_RETURN_IF_ERROR(s.transitions.validate());
  const auto rule = selfLoopRuleFromString(f.loopRule);
  if (!rule) return Status(StatusCode::InvalidArgument, "--loop-rule must be paper or repetition");
  s.loops.rule = *rule;
  s.loops.window = f.window;
  s.loops.threshold = f.loopThreshold;
  s.loops.minLoopSeconds = f.minLoopSeconds;
  s.loops.maxPeriodSeconds = f.maxPeriodSeconds;
  SEGUE_RETURN_IF_ERROR(s.loops.validate());
  return s;
}

}  // namespace segue::cli
