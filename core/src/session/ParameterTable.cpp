#include "segue/session/ParameterTable.h"

#include <array>

#include "segue/session/ParameterKeys.h"

namespace segue {
namespace {

namespace keys = parameter_keys;
namespace defaults = parameter_defaults;

// Texts of the numeric defaults are spelled out once more here; ParameterTableTest checks that
// they parse to defaultValue.
constexpr std::array kTable = {
    ParameterInfo{keys::kFitThreshold, ParameterType::Number, "0.1", defaults::kFitThreshold, "m",
                  "reestimate, analyze, workbench",
                  "a frame's skeleton fits its person points when their mean distance to the "
                  "nearest joint is at most this"},
    ParameterInfo{keys::kFitRefine, ParameterType::Flag, "false", 0.0, "", "reestimate, workbench",
                  "after exemplar re-estimation, fit an articulated body to every frame it "
                  "re-estimated or rejected (docs/fitting.md)"},
    ParameterInfo{keys::kSimilarityWindow, ParameterType::Integer, "5", defaults::kSimilarityWindow,
                  "frames", "smoothness, graph, analyze, workbench",
                  "N of DistMotion: 2N pose distances are averaged"},
    ParameterInfo{keys::kSimilarityFeatures, ParameterType::Names,
                  "[Head, HandLeft, HandRight, FootLeft, FootRight]", 0.0, "",
                  "graph, analyze, workbench", "DistPose's feature points (landmark names)"},
    ParameterInfo{keys::kSimilarityFeatureFrame, ParameterType::Text,
                  defaults::kSimilarityFeatureFrame, 0.0, "", "graph, analyze, workbench",
                  "feature points relative to the hip centre (root) or as the sensor saw them "
                  "(camera)"},
    ParameterInfo{keys::kTransitionThreshold, ParameterType::Number, "0.5",
                  defaults::kTransitionThreshold, "m", "graph, analyze, workbench",
                  "frame pairs of two clips with DistMotion below this are transition candidates"},
    ParameterInfo{keys::kSelfLoopThreshold, ParameterType::Number, "0.5",
                  defaults::kSelfLoopThreshold, "m", "graph, analyze, workbench",
                  "frame pairs of one clip with DistMotion below this may close a self-loop"},
    ParameterInfo{keys::kSelfLoopMinSeconds, ParameterType::Number, "0.5",
                  defaults::kSelfLoopMinSeconds, "s", "graph, analyze, workbench",
                  "shortest self-loop accepted"},
    ParameterInfo{keys::kSelfLoopRule, ParameterType::Text, defaults::kSelfLoopRule, 0.0, "",
                  "graph, analyze, workbench",
                  "repetition (the period of the motion) or paper (the weight W of the "
                  "motion-graph paper)"},
    ParameterInfo{keys::kSelfLoopMaxPeriodSeconds, ParameterType::Number, "15",
                  defaults::kSelfLoopMaxPeriodSeconds, "s", "graph, analyze, workbench",
                  "longest period the repetition rule looks for"},
    ParameterInfo{keys::kGraphCoverage, ParameterType::Number, "0", defaults::kGraphCoverage,
                  "share of frames", "graph",
                  "above 0: extra transitions until the largest strongly connected component "
                  "holds this share of the frames"},
    ParameterInfo{keys::kSmoothFrames, ParameterType::Integer, "3", defaults::kSmoothFrames,
                  "frames", "graph, workbench",
                  "frames replaced on each side of every connection of a stitched walk"},
    ParameterInfo{"graph.track", ParameterType::Text, "", 0.0, "", "graph",
                  "the track of each capture (a role or a name); empty: re-estimated, else "
                  "sensor, else the first"},
    ParameterInfo{"graph.window", ParameterType::Integer, "5", defaults::kSimilarityWindow,
                  "frames", "graph", "the graph's own N, in place of similarity.window"},
    ParameterInfo{"graph.features", ParameterType::Names,
                  "[Head, HandLeft, HandRight, FootLeft, FootRight]", 0.0, "", "graph",
                  "the graph's own feature points, in place of similarity.features"},
    ParameterInfo{"graph.feature_frame", ParameterType::Text, defaults::kSimilarityFeatureFrame,
                  0.0, "", "graph", "the graph's own feature frame"},
    ParameterInfo{"graph.all_minima", ParameterType::Flag, "false", 0.0, "", "graph",
                  "every local minimum below the threshold becomes a transition, not only the "
                  "best pair"},
    ParameterInfo{"graph.radius", ParameterType::Integer, "1", 1.0, "frames", "graph",
                  "neighbourhood of a local minimum (all_minima)"},
    ParameterInfo{"graph.max_per_pair", ParameterType::Integer, "0", 0.0, "", "graph",
                  "most transitions between two clips (all_minima; 0: no limit)"},
    ParameterInfo{"graph.loops", ParameterType::Flag, "true", 1.0, "", "graph",
                  "a self-loop for every clip"},
    ParameterInfo{"graph.prune", ParameterType::Flag, "true", 1.0, "", "graph",
                  "keep the largest strongly connected component only"},
    ParameterInfo{keys::kPolicyThreshold, ParameterType::Number, "0.6", defaults::kPolicyThreshold,
                  "of clip", "transition, transition-lab, workbench",
                  "T of the transition policy: cross-fade when the source has played more than "
                  "this share of its clip, else blend"},
};

}  // namespace

std::string_view toString(ParameterType type) {
  switch (type) {
    case ParameterType::Number:
      return "number";
    case ParameterType::Integer:
      return "integer";
    case ParameterType::Text:
      return "text";
    case ParameterType::Names:
      return "names";
    case ParameterType::Flag:
      return "flag";
  }
  return "number";
}

std::span<const ParameterInfo> sessionParameterTable() {
  return kTable;
}

const ParameterInfo* findSessionParameter(std::string_view key) {
  for (const ParameterInfo& info : kTable) {
    if (info.key == key) return &info;
  }
  return nullptr;
}

}  // namespace segue
