# Articulated body fitting: a capsule body posed to the person's points (docs/fitting.md).
segue_add_module(fitting
  SOURCES CapsuleBody.cpp PersonSilhouette.cpp ArticulatedFit.cpp SkeletonFitting.cpp
          ReestimationRefinement.cpp CaptureFitting.cpp LiveFitting.cpp
          LivePersonStream.cpp
  DEPENDS analysis cloud skeleton synth
  PRIVATE_LIBS OpenMP::OpenMP_CXX)
