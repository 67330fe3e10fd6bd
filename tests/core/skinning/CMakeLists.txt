# Clouds bound to skeletons and played along motion-graph walks: skinning against exact rigid
# motions, the binding and its cache, and synthetic walks against the true body surface.
segue_add_test(test_skinning
               SOURCES CloudBindingTest.cpp WalkCloudsTest.cpp
               LIBS segue_skinning segue_cloud segue_synth segue_analysis LABELS unit)
