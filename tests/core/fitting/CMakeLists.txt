# The articulated fit: Jacobians against finite differences, recovery of known poses, the
# silhouette, and whole synthetic captures tracked, lost and refined against ground truth.
segue_add_test(test_fitting
               SOURCES ArticulatedFitTest.cpp PersonSilhouetteTest.cpp SkeletonFittingTest.cpp
                       OccludedFittingTest.cpp LivePersonStreamTest.cpp
               LIBS segue_fitting segue_cloud segue_synth segue_capture LABELS unit)
