segue_add_module(session
  SOURCES OpenCapture.cpp ParameterTable.cpp Session.cpp SessionJson.cpp SessionReader.cpp SessionWriter.cpp
  DEPENDS capture
  PRIVATE_LIBS nlohmann_json::nlohmann_json)
