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
  # End-to-end: the app writes a loadable atlas and a ground truth; bad flags fail with exit code 2 (ss/core/exit_codes.hpp).
  add_test(NAME procedural.make_style.WritesAtlasAndTruth
    COMMAND make_style --kind stipple --outline --seed 5 --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_stipple.json
            --target-shape torus --width 200 --height 160 --radius 60 --minor_radius 25 --rotation 50,0,0
            --truth ${CMAKE_CURRENT_BINARY_DIR}/e2e_torus.png --target_normals ${CMAKE_CURRENT_BINARY_DIR}/e2e_torus_normals.png)
  add_test(NAME procedural.make_style.RedrawsABundledStyleOnATarget
    COMMAND make_style --from ${PROJECT_SOURCE_DIR}/data/styles/pencil_hatching.json --seed 2 --target-shape blob
            --width 300 --height 300 --smoothness 20 --truth ${CMAKE_CURRENT_BINARY_DIR}/e2e_blob_floor.png)
  add_test(NAME procedural.make_style.RefusesBadKind COMMAND make_style --kind crayon --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_x.json)
  add_test(NAME procedural.make_style.RefusesBadValue COMMAND make_style --hatch_spacing 0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_x.json)
  # The names sphere_calibrate gives another meaning are refused, naming the new ones.
  add_test(NAME procedural.make_style.RefusesTheRenamedShapeAndSize COMMAND make_style --shape torus --size 64
           --truth ${CMAKE_CURRENT_BINARY_DIR}/e2e_x.png)
  set_tests_properties(procedural.make_style.RefusesTheRenamedShapeAndSize PROPERTIES PASS_REGULAR_EXPRESSION
                       "--shape is now --target-shape here")
  set_tests_properties(procedural.make_style.RefusesBadKind PROPERTIES PASS_REGULAR_EXPRESSION "kind = 'crayon'")
  set_tests_properties(procedural.make_style.RefusesBadValue PROPERTIES PASS_REGULAR_EXPRESSION "hatch_spacing = 0.5")
endif()
