#pragma once
// The names under which the pipeline's parameters are stored in a session file
// ("parameters" object). The workbench's sliders and every command read the same keys, so a
// threshold tuned in the GUI and saved is what `segue graph` or `segue analyze` uses.

namespace segue::parameter_keys {

inline constexpr const char* kFitThreshold = "fit.threshold";          // metres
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
// Paper 000's policy threshold T: cross-fade when the source's normalised time s > T.
inline constexpr const char* kPolicyThreshold = "policy.threshold";
// Connection smoothing: frames replaced on each side of a transition (paper 001 §3.3).
inline constexpr const char* kSmoothFrames = "graph.smooth_frames";

}  // namespace segue::parameter_keys
