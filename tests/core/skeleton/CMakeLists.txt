segue_add_test(test_skeleton SOURCES JointSetTest.cpp LIBS segue_skeleton)
