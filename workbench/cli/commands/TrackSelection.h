#pragma once
// What the similarity and graph commands share: picking a capture's skeleton track from a
// --track selector, and DistPose's feature points from landmark names and a frame.

#include <initializer_list>
#include <string>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/capture/Capture.h"
#include "segue/session/ParameterKeys.h"
#include "segue/session/Session.h"

namespace segue::cli {

// `selector` empty: the first track whose role is in `preferred` (by default the re-estimated,
// else the sensor's), else the first track. Otherwise a role (sensor, reestimated, truth) or a
// track name.
inline Result<const SkeletonTrack*> chooseTrack(const Capture& capture, const std::string& selector,
                                                std::initializer_list<TrackRole> preferred = {
                                                    TrackRole::Reestimated, TrackRole::Sensor}) {
  if (capture.tracks().empty()) {
    return Status(StatusCode::InvalidArgument,
                  "capture '" + capture.name() + "' has no skeleton track");
  }
  if (selector.empty()) {
    for (const TrackRole role : preferred) {
      if (const SkeletonTrack* t = capture.track(role)) return t;
    }
    return &capture.tracks().front();
  }
  if (const auto role = trackRoleFromString(selector)) {
    if (const SkeletonTrack* t = capture.track(*role)) return t;
  }
  if (const SkeletonTrack* t = capture.track(selector)) return t;
  return Status(StatusCode::InvalidArgument, "capture '" + capture.name() + "' has no track '" +
                                                 selector + "' (by role or name)");
}

// `landmarks` empty: the default five. `frame` is "root" or "camera"; `frameFlag` names the
// option in the message.
inline Result<FeatureSpec> featureSpecFrom(const std::vector<std::string>& landmarks,
                                           const std::string& frame, const char* frameFlag) {
  auto spec = FeatureSpec::fromNames(landmarks, frame);
  if (!spec && frame != "root" && frame != "camera") {
    return Status(StatusCode::InvalidArgument,
                  std::string(frameFlag) + " must be root or camera, got '" + frame + "'");
  }
  return spec;
}

// The feature points a session file names (what the workbench's parameters panel saves); the
// default five relative to the hip centre when it names none.
inline Result<FeatureSpec> featureSpecFromSession(const ParameterSet& parameters) {
  auto spec =
      FeatureSpec::fromNames(parameters.getStrings(parameter_keys::kSimilarityFeatures, {}),
                             parameters.getString(parameter_keys::kSimilarityFeatureFrame, "root"));
  if (!spec) {
    return Status(spec.status().code(), "session parameter " +
                                            std::string(parameter_keys::kSimilarityFeatures) +
                                            ": " + spec.status().message());
  }
  return spec;
}

}  // namespace segue::cli
