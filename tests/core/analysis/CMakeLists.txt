segue_add_test(test_similarity
               SOURCES SimilarityMatrixTest.cpp SimilarityOverviewTest.cpp SelfLoopTest.cpp
               LIBS segue_analysis LABELS unit)
# Real MSRC-12 recordings from shared/data (skipped when absent) and small files written here.
segue_add_test(test_msrc12 SOURCES Msrc12ReaderTest.cpp SelfLoopMsrc12Test.cpp SelfLoopMsrc12DevTest.cpp
                                 GestureRecognitionMsrc12Test.cpp
               LIBS segue_analysis segue_session LABELS io)
# Transition edges, motion graph, exports, walks and connection smoothing.
find_package(EXPAT REQUIRED)  # GraphML export is checked with a real XML parser
segue_add_test(test_motion_graph
               SOURCES TransitionEdgesTest.cpp MotionGraphTest.cpp MotionGraphExportTest.cpp
                       GraphWalkTest.cpp MotionGraphCoverageTest.cpp GestureRecognitionTest.cpp
                       GestureSubsequenceDtwTest.cpp
               LIBS segue_analysis nlohmann_json::nlohmann_json EXPAT::EXPAT LABELS unit)
# Fit accuracy and exemplar re-estimation on synthetic scenes (pruned search == brute force).
segue_add_test(test_reestimation SOURCES FitAccuracyTest.cpp ExemplarReestimatorTest.cpp
               LIBS segue_analysis LABELS unit)
# Smoothness (the motion-graph paper §4.1) and the Kinect SDK's Holt joint filter.
segue_add_test(test_smoothness SOURCES SmoothnessTest.cpp LIBS segue_analysis LABELS unit)
