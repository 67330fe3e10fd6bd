segue_add_test(test_skeleton SOURCES JointSetTest.cpp LIBS segue_skeleton)
segue_add_test(test_rig SOURCES RigTest.cpp LIBS segue_skeleton)
