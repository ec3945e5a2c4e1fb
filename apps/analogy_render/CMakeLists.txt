# analogy_render: Style Spheres from the command line. The parts other modules provide are wired in
# when their targets exist: --mesh (ss_render, ss_mesh), plain-image styles without --disc
# (ss_calib), --search full-flann | full-exact (ss_analogy).
# analogy_render_cli: the command line as a function (cli.hpp) and the batch it plans (batch.hpp),
# for the app and its fuzz target; stats.hpp, the JSON the app writes about a run; dump.hpp, the
# files of --dump.
add_library(analogy_render_cli STATIC cli.cpp batch.cpp stats.cpp dump.cpp)
target_include_directories(analogy_render_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ss_compile_bound(analogy_render_cli)  # the parser and JSON writers' run time is negligible
target_link_libraries(analogy_render_cli PUBLIC ss::synth ss_app_cli nlohmann_json::nlohmann_json)
# Two programs from main.cpp. analogy_render_full links every part the build has.
# analogy_render (SS_HANDS_OVER) runs the normal-map renders itself and hands meshes, calibrated
# styles and full-image analogies to analogy_render_full; linked --as-needed, it loads only the
# shared libraries its own code uses (not OSMesa and LLVM, Ceres, assimp, OpenMesh, FLANN), which
# took most of a normal-map render's time at start-up.
include(GNUInstallDirs)
add_executable(analogy_render_full main.cpp)
target_link_libraries(analogy_render_full PRIVATE analogy_render_cli ss::synth nlohmann_json::nlohmann_json)
foreach(dep render mesh calib analogy)
  if(TARGET ss_${dep})
    string(TOUPPER ${dep} DEP)
    target_link_libraries(analogy_render_full PRIVATE ss::${dep})
    if(NOT dep STREQUAL "calib")
      target_link_libraries(analogy_render_cli PUBLIC ss::${dep})
    endif()
    target_compile_definitions(analogy_render_cli PUBLIC SS_HAVE_${DEP}=1)
  endif()
endforeach()
# Sequences (sequence_run.hpp) when the sequence module is built; they render meshes, so
# analogy_render hands them to analogy_render_full.
if(TARGET ss_sequence AND TARGET ss_video)
  target_sources(analogy_render_cli PRIVATE sequence_run.cpp)
  target_link_libraries(analogy_render_cli PUBLIC ss::sequence ss::video)
  target_compile_definitions(analogy_render_cli PUBLIC SS_HAVE_SEQUENCE=1)
endif()
# Installed in libexec (StyleSpheresInstall.cmake); in the build, beside analogy_render.
file(RELATIVE_PATH ss_full_program ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_FULL_LIBEXECDIR}/stylespheres/analogy_render_full)
add_executable(analogy_render main.cpp)
target_compile_definitions(analogy_render PRIVATE SS_HANDS_OVER=1 SS_FULL_PROGRAM="${ss_full_program}")
target_link_libraries(analogy_render PRIVATE analogy_render_cli ss::synth nlohmann_json::nlohmann_json)
target_link_options(analogy_render PRIVATE LINKER:--as-needed)
# Every library it loads is the system's: the build's RUNPATH (hdf5's folder from FLANN's pkg-config
# file, and an empty entry, the working folder) only sent the loader to look for each of them in
# about seven places first.
set_target_properties(analogy_render PROPERTIES SKIP_BUILD_RPATH TRUE)
add_dependencies(analogy_render analogy_render_full)  # whoever runs analogy_render may need it
foreach(target analogy_render_cli analogy_render analogy_render_full)
  ss_warnings(${target})
endforeach()
ss_compile_bound(analogy_render)  # thin apps: the work is in the libraries
ss_compile_bound(analogy_render_full)
