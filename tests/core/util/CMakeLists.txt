segue_add_test(test_util SOURCES StatusTest.cpp LIBS segue_util)
segue_add_test(test_npy_writer SOURCES NpyWriterTest.cpp LIBS segue_util LABELS io)
segue_add_test(test_atomic_file SOURCES AtomicFileTest.cpp
               LIBS segue_util segue_capture segue_cloud LABELS io)
segue_add_test(test_npz_writer SOURCES NpzWriterTest.cpp
               LIBS segue_util nlohmann_json::nlohmann_json LABELS io)
