segue_add_test(test_util SOURCES StatusTest.cpp LIBS segue_util)
