segue_add_module(util SOURCES Status.cpp NpyWriter.cpp NpzWriter.cpp XmlText.cpp AtomicFile.cpp MemoryBudget.cpp
                         CacheFolder.cpp
  PRIVATE_LIBS PkgConfig::LIBZIP)
