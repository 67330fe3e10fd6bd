#pragma once
// The names under which the pipeline's parameters are stored in a session file ("parameters"
// object) and their defaults. The workbench's sliders and every command read the same keys, and
// the option structs of core take their defaults from parameter_defaults, so a threshold tuned in
// the GUI and saved is what `segue graph` or `segue analyze` uses, and an unsaved one is the same
// everywhere. ParameterTable.h lists each with its unit and the commands that read it.

namespace segue::parameter_keys {

inline constexpr const char* kFitThreshold = "fit.threshold";  // metres
inline constexpr const char* kFitRefine = "fit.refine";  // flag: refine re-estimation by a body fit
inline constexpr const char* kSimilarityWindow = "similarity.window";  // frames (N)
// DistPose's feature points: landmark names (toString(Anatomy)) and "root" or "camera".
inline constexpr const char* kSimilarityFeatures = "similarity.features";
inline constexpr const char* kSimilarityFeatureFrame = "similarity.featureFrame";
inline constexpr const char* kTransitionThreshold = "transition.threshold";  // metres
inline constexpr const char* kSelfLoopThreshold = "selfloop.threshold";      // metres
inline constexpr const char* kSelfLoopMinSeconds = "selfloop.minLoopSeconds";
inline constexpr const char* kSelfLoopRule = "selfloop.rule";  // "repetition" or "paper"
inline constexpr const char* kSelfLoopMaxPeriodSeconds = "selfloop.maxPeriodSeconds";
// Coverage mode of the motion graph: target share of frames in the largest strongly connected
// component (0: the paper's best pair only).
inline constexpr const char* kGraphCoverage = "graph.coverage";
// The transition paper's policy threshold T: cross-fade when the source's normalised time s > T.
inline constexpr const char* kPolicyThreshold = "policy.threshold";
// Connection smoothing: frames replaced on each side of a transition (the motion-graph paper,
// §3.3).
inline constexpr const char* kSmoothFrames = "graph.smooth_frames";

}  // namespace segue::parameter_keys

namespace segue::parameter_defaults {

inline constexpr double kFitThreshold = 0.1;  // the motion-graph paper, §3.1
inline constexpr int kSimilarityWindow = 5;   // N of eq. 3
inline constexpr const char* kSimilarityFeatureFrame = "root";
inline constexpr double kTransitionThreshold = 0.5;
inline constexpr double kSelfLoopThreshold = 0.5;
inline constexpr double kSelfLoopMinSeconds = 0.5;
inline constexpr const char* kSelfLoopRule = "repetition";
inline constexpr double kSelfLoopMaxPeriodSeconds = 15.0;
inline constexpr double kGraphCoverage = 0.0;
inline constexpr double kPolicyThreshold = 0.6;  // the transition paper's T
inline constexpr int kSmoothFrames = 3;

}  // namespace segue::parameter_defaults
