# libFuzzer targets (clang only): cmake -DSS_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
# scripts/fuzz.sh builds them and runs each for a bounded time. What they find is fixed and kept in
# fuzz/regressions/<target>/, which the regression test below replays in every normal build.

set(SS_FUZZ_TARGETS image_loader atlas_reader png_decoder)
if(TARGET ss_mesh)
  list(APPEND SS_FUZZ_TARGETS mesh_loader)
endif()
# Each app's argument parsing (apps/<app>/cli.hpp), fed NUL-separated command lines.
set(SS_FUZZ_APPS analogy_render sphere_calibrate make_style render_gbuffer ss_imgdiff)
foreach(app ${SS_FUZZ_APPS})
  if(TARGET ${app}_cli)
    list(APPEND SS_FUZZ_TARGETS ${app}_args)
  endif()
endforeach()

if(SS_FUZZ)
  add_executable(fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE ss::core)
  foreach(app ${SS_FUZZ_APPS})
    if(TARGET ${app}_cli)
      # Its --help gives the flags for the target's dictionary.
      target_link_libraries(fuzz_make_seeds PRIVATE ${app}_cli)
      string(TOUPPER ${app} APP)
      target_compile_definitions(fuzz_make_seeds PRIVATE SS_FUZZ_HAVE_${APP}=1)
    endif()
  endforeach()
endif()

foreach(t ${SS_FUZZ_TARGETS})
  set(deps ss::core)
  if(t STREQUAL "mesh_loader")
    set(deps ss::mesh)
  elseif(t STREQUAL "png_decoder")
    set(deps ss::core PkgConfig::DEFLATE)  # it builds its PNGs with libdeflate
  elseif(t MATCHES "^(.*)_args$")
    set(deps ${CMAKE_MATCH_1}_cli)
  endif()
  if(SS_FUZZ)
    add_executable(fuzz_${t} targets/${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${t} PRIVATE ${deps})
  endif()
  if(SS_BUILD_TESTS)
    # The same entry point driven by a plain main() over the saved inputs: every normal build
    # (and the sanitizer build) replays what the fuzzers found.
    add_executable(replay_${t} targets/${t}.cpp replay_main.cpp)
    target_link_libraries(replay_${t} PRIVATE ${deps})
    ss_warnings(replay_${t})
    ss_compile_bound(replay_${t})
    add_test(NAME fuzz.replay.${t}
      COMMAND replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
endforeach()
