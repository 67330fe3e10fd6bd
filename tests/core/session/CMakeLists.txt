segue_add_test(test_session SOURCES SessionTest.cpp SessionFileTest.cpp
               LIBS segue_session LABELS io)
# The defaults table against the option structs that use it.
segue_add_test(test_parameter_table SOURCES ParameterTableTest.cpp
               LIBS segue_session segue_analysis segue_animation LABELS unit)
