segue_add_test(bvh_test SOURCES BvhTest.cpp LIBS segue_bvh_formats LABELS io)
