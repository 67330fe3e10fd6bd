# segue: the command-line tool. Each subcommand lives in its own commands/<Name>Command.cpp.
add_executable(segue
  main.cpp
  CliSupport.cpp
)
target_include_directories(segue PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(segue PRIVATE segue_core CLI11::CLI11 spdlog::spdlog)
target_link_libraries(segue PRIVATE segue_session nlohmann_json::nlohmann_json)  # segue info
target_link_libraries(segue PRIVATE segue_analysis segue_render)  # segue similarity
target_link_libraries(segue PRIVATE segue_cloud segue_fitting)  # segue segment, reestimate, fit
target_link_libraries(segue PRIVATE segue_animation)  # segue transition, transition-lab
target_link_libraries(segue PRIVATE segue_synth segue_session)  # segue synth
segue_target_warnings(segue)
target_link_libraries(segue PRIVATE segue_corpus OpenMP::OpenMP_CXX)  # segue corpus
file(GLOB SEGUE_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*.cpp)
list(FILTER SEGUE_CLI_COMMANDS EXCLUDE REGEX "/CorpusMpi\\.cpp$")
target_sources(segue PRIVATE ${SEGUE_CLI_COMMANDS})
if(SEGUE_WITH_MPI)
  target_sources(segue PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/corpus/CorpusMpi.cpp)
  target_link_libraries(segue PRIVATE MPI::MPI_CXX)
  target_compile_definitions(segue PRIVATE SEGUE_WITH_MPI)
endif()
