#pragma once
// Exemplar re-estimation of every capture of a session as the workbench runs it: person
// clouds segmented once (from the capture's cache when its parameters match) and kept, then the
// re-estimation itself, which is all that reruns when the fit threshold changes. Plain data,
// computed on a worker.

#include <memory>
#include <vector>

#include "segue/analysis/ExemplarReestimator.h"
#include "segue/capture/Capture.h"
#include "segue/cloud/PersonCloudSequence.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue::app {

// The person clouds of the captures, index for index (null where a capture has no depth or
// no sensor track: it is left out of re-estimation).
using PersonClouds = std::vector<std::shared_ptr<const PersonCloudSequence>>;

// Every capture's person clouds, seeded by its sensor skeleton with the default segmentation,
// from the cache file the command line uses where it matches (else segmented and cached). Null
// with `status` set when one fails or the work is cancelled.
std::shared_ptr<const PersonClouds> segmentCaptures(
    const std::vector<std::shared_ptr<const Capture>>& captures, const ProgressReporter& progress,
    Status& status);

struct ReestimationOutcome {
  Status status;
  std::shared_ptr<const PersonClouds> clouds;  // reusable by the next run
  // Per capture of the session (null where it was left out).
  std::vector<std::shared_ptr<const CaptureReestimation>> captures;
  ExemplarReestimatorOptions options;
  bool refined = false;  // refined by a body fit after the exemplars
};

// `clouds` from an earlier run of the same captures, or null to segment. The capture folders
// (for the person-cloud cache) come from each capture's sourcePath(). `refine`: then fit a body
// to the frames the exemplars re-estimated or rejected (segue/fitting/ReestimationRefinement.h).
ReestimationOutcome runReestimation(const std::vector<std::shared_ptr<const Capture>>& captures,
                                    std::shared_ptr<const PersonClouds> clouds,
                                    const ExemplarReestimatorOptions& options, bool refine = false,
                                    const ProgressReporter& progress = {});

}  // namespace segue::app
