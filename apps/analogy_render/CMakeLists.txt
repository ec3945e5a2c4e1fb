# analogy_render: Style Spheres from the command line. The parts other modules provide are wired in
# when their targets exist: --mesh (ss_render, ss_mesh), plain-image styles without --disc
# (ss_calib), --search full-flann | full-exact (ss_analogy).
add_executable(analogy_render main.cpp)
target_link_libraries(analogy_render PRIVATE ss::synth CLI11::CLI11 nlohmann_json::nlohmann_json)
foreach(dep render mesh calib analogy)
  if(TARGET ss_${dep})
    string(TOUPPER ${dep} DEP)
    target_link_libraries(analogy_render PRIVATE ss::${dep})
    target_compile_definitions(analogy_render PRIVATE SS_HAVE_${DEP}=1)
  endif()
endforeach()
ss_warnings(analogy_render)
