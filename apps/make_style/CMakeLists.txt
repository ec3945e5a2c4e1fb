# make_style_cli: the command line as a function (cli.hpp), for the app and its fuzz target.
add_library(make_style_cli STATIC cli.cpp)
target_include_directories(make_style_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ss_compile_bound(make_style_cli)  # CLI11 is header-only: compile-bound, not run-time-bound
target_link_libraries(make_style_cli PUBLIC ss::procedural PRIVATE ss_app_cli)
ss_warnings(make_style_cli)
add_executable(make_style make_style.cpp)
target_link_libraries(make_style PRIVATE make_style_cli ss::procedural)
ss_warnings(make_style)
ss_compile_bound(make_style)  # a thin app: the work is in the libraries

if(SS_BUILD_TESTS)
  # End-to-end: the app writes a loadable atlas and a ground truth of the promised sizes; bad flags
  # fail with exit code 2 (ss/core/exit_codes.hpp), one line naming the field, and no file.
  # check_run.cmake runs each command and checks its exit code and files.
  set(d ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME procedural.make_style.WritesAtlasAndTruth COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:make_style>|--kind|stipple|--outline|--seed|5|--out|${d}/e2e_stipple.json|--target-shape|torus|--width|200|--height|160|--radius|60|--minor_radius|25|--rotation|50,0,0|--truth|${d}/e2e_torus.png|--target_normals|${d}/e2e_torus_normals.png"
    -DEXIT=0 "-DREMOVE=${d}/e2e_stipple.json|${d}/e2e_stipple.png|${d}/e2e_torus.png|${d}/e2e_torus_normals.png"
    "-DPNG=${d}/e2e_stipple.png:256x256:8:2|${d}/e2e_torus.png:200x160:8:2|${d}/e2e_torus_normals.png:200x160:16:2"
    -DJSON_FILE=${d}/e2e_stipple.json
    "-DJSON=format=stylespheres-atlas|atlas.image=e2e_stipple.png|procedural.kind=stipple|procedural.seed=5|procedural.outline=ON"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)
  add_test(NAME procedural.make_style.RedrawsABundledStyleOnATarget COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:make_style>|--from|${PROJECT_SOURCE_DIR}/data/styles/pencil_hatching.json|--seed|2|--target-shape|blob|--width|300|--height|300|--smoothness|20|--truth|${d}/e2e_blob_floor.png"
    -DEXIT=0 -DREMOVE=${d}/e2e_blob_floor.png -DPNG=${d}/e2e_blob_floor.png:300x300:8:2
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)
  add_test(NAME procedural.make_style.RefusesBadKind COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:make_style>|--kind|crayon|--out|${d}/e2e_kind.json" -DEXIT=2
    "-DSTDERR=^make_style: --kind = 'crayon': expected one of [^\n]*\n$" -DREMOVE=${d}/e2e_kind.json
    "-DABSENT=${d}/e2e_kind.json|${d}/e2e_kind.png" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)
  add_test(NAME procedural.make_style.RefusesBadValue COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:make_style>|--hatch_spacing|0.5|--out|${d}/e2e_value.json" -DEXIT=2
    "-DSTDERR=^make_style: hatch_spacing = 0.5: expected [^\n]*\n$" -DREMOVE=${d}/e2e_value.json
    "-DABSENT=${d}/e2e_value.json|${d}/e2e_value.png" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)
  # The names sphere_calibrate gives another meaning are refused, naming the new ones.
  add_test(NAME procedural.make_style.RefusesTheRenamedShapeAndSize COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:make_style>|--shape|torus|--size|64|--truth|${d}/e2e_renamed.png" -DEXIT=2
    "-DSTDERR=^make_style: [^\n]*--shape is now --target-shape here[^\n]*\n$" -DREMOVE=${d}/e2e_renamed.png
    "-DABSENT=${d}/e2e_renamed.png" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)
endif()
