segue_add_test(test_session SOURCES SessionTest.cpp SessionFileTest.cpp
               LIBS segue_session LABELS io)
