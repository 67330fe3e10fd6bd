segue_add_module(synth
  SOURCES BodyModel.cpp BodyKinematics.cpp Motion.cpp MotionLibrary.cpp RayCasting.cpp
          StageGeometry.cpp DepthRenderer.cpp SensorSkeletonModel.cpp SyntheticCapture.cpp
          SynthRecipe.cpp
  DEPENDS capture
  PRIVATE_LIBS OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
# The per-pixel code is optimised in every build type: the sample sessions are rendered at
# build time, which an unoptimised renderer makes an hour's work instead of a minute's.
# (ISO C++ mode keeps -ffp-contract=off, so the frames are bit-identical across build types.)
set_source_files_properties(DepthRenderer.cpp RayCasting.cpp
                            PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Debug>:-O2>")
