# The sample sessions' frames are generated from committed recipes (see synth): each session
# folder holds recipe.json and session.segue.json; `segue synth --recipe` writes the captures
# into <session>/captures (git-ignored) and stamps them, so rebuilding is cheap when current.
set(SEGUE_SAMPLE_SESSIONS gymnastics greetings)
if(SEGUE_GENERATE_SAMPLES)
  set(generate_commands)
  foreach(session ${SEGUE_SAMPLE_SESSIONS})
    set(folder ${CMAKE_CURRENT_SOURCE_DIR}/${session})
    list(APPEND generate_commands
         COMMAND $<TARGET_FILE:segue> synth --recipe ${folder}/recipe.json --out ${folder}/captures)
  endforeach()
  add_custom_target(sample_sessions ALL ${generate_commands}
                    DEPENDS segue
                    COMMENT "Sample sessions: generating frames from their recipes (fast when current)"
                    USES_TERMINAL VERBATIM)
endif()

# Installed as recipes: `segue synth --recipe <share>/segue/sample_sessions/<name>/recipe.json
# --out <folder>/captures` makes the frames beside a copy of session.segue.json.
foreach(session ${SEGUE_SAMPLE_SESSIONS})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/${session}/recipe.json
                ${CMAKE_CURRENT_SOURCE_DIR}/${session}/session.segue.json
          DESTINATION ${CMAKE_INSTALL_DATADIR}/segue/sample_sessions/${session} COMPONENT runtime)
endforeach()
