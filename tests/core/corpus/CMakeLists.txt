# Corpora cut into blocks of clip pairs: the graph and overview equal the whole computation,
# checkpoints resume to the same result, and damaged or foreign checkpoints are recomputed.
segue_add_test(test_corpus SOURCES CorpusTest.cpp MotionSearchTest.cpp
               LIBS segue_corpus segue_analysis nlohmann_json::nlohmann_json LABELS unit)
target_include_directories(test_corpus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../analysis)
