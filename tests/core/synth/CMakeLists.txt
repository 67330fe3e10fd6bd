segue_add_test(test_synth
  SOURCES RandomTest.cpp RayCastingTest.cpp DepthNoiseTest.cpp BodyModelTest.cpp MotionTest.cpp
          SensorSkeletonTest.cpp SyntheticCaptureTest.cpp
  LIBS segue_synth OpenMP::OpenMP_CXX
  LABELS unit)
segue_add_test(test_synth_recipe SOURCES SynthRecipeTest.cpp LIBS segue_synth LABELS io)
segue_add_test(test_synth_slow SOURCES SynthRatesTest.cpp LIBS segue_synth LABELS slow)
segue_add_test(test_synth_samples SOURCES SampleSessionsTest.cpp
               LIBS segue_synth segue_session nlohmann_json::nlohmann_json LABELS io)
