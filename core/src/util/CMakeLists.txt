segue_add_module(util SOURCES Status.cpp NpyWriter.cpp XmlText.cpp AtomicFile.cpp MemoryBudget.cpp
                         CacheFolder.cpp)
