# analogy_render: Style Spheres from the command line. The parts other modules provide are wired in
# when their targets exist: --mesh (ss_render, ss_mesh), plain-image styles without --disc
# (ss_calib), --search full-flann | full-exact (ss_analogy).
# analogy_render_cli: the command line as a function (cli.hpp) and the batch it plans (batch.hpp),
# for the app and its fuzz target; stats.hpp, the JSON the app writes about a run.
add_library(analogy_render_cli STATIC cli.cpp batch.cpp stats.cpp)
target_include_directories(analogy_render_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ss_compile_bound(analogy_render_cli)  # the parser and JSON writers' run time is negligible
target_link_libraries(analogy_render_cli PUBLIC ss::synth ss_app_cli nlohmann_json::nlohmann_json)
add_executable(analogy_render main.cpp)
target_link_libraries(analogy_render PRIVATE analogy_render_cli ss::synth nlohmann_json::nlohmann_json)
foreach(dep render mesh calib analogy)
  if(TARGET ss_${dep})
    string(TOUPPER ${dep} DEP)
    target_link_libraries(analogy_render PRIVATE ss::${dep})
    if(NOT dep STREQUAL "calib")
      target_link_libraries(analogy_render_cli PUBLIC ss::${dep})
    endif()
    target_compile_definitions(analogy_render_cli PUBLIC SS_HAVE_${DEP}=1)
  endif()
endforeach()
# Sequences (sequence_run.hpp) when the sequence module is built.
if(TARGET ss_sequence AND TARGET ss_video)
  target_sources(analogy_render_cli PRIVATE sequence_run.cpp)
  target_link_libraries(analogy_render_cli PUBLIC ss::sequence ss::video)
  target_compile_definitions(analogy_render_cli PUBLIC SS_HAVE_SEQUENCE=1)
endif()
ss_warnings(analogy_render_cli)
ss_warnings(analogy_render)
ss_compile_bound(analogy_render)  # a thin app: the work is in the libraries
