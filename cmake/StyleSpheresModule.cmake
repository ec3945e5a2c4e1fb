# ss_add_module(NAME <name> SOURCES <src...> [DEPS <targets...>])
#   A library target ss_<name>, alias ss::<name>, with public headers in include/ss/<name>/.
#   It is installed as stylespheres::<name> (cmake/StyleSpheresInstall.cmake), the name a project
#   that adds this tree as a subfolder can use too.
# ss_add_test(<module> SOURCES <src...> [DEPS <targets...>] [LABELS <labels...>] [TIMEOUT <seconds>])
#   A GoogleTest program whose tests CTest lists as <module>.<Suite>.<Test> (ctest -R <module>),
#   each with the CTest labels given (no_sanitizer: not run again in the sanitizer stage) and the
#   time limit given (for tests whose failure can be a hang).
# ss_add_benchmark(<module> <name> SOURCES <src...> [DEPS <targets...>])
# ss_compile_bound(<target>)
#   For code whose run time is negligible and whose compile time is not: test programs and the
#   apps' CLI11 parsers (header-only CLI11 and GoogleTest's macros). They build at SS_COMPILE_BOUND_OPT.

function(ss_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # GCC 12 reports false -Wrestrict positives inside std::string's operator+ at -O3 (GCC bug 105329).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(SS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Test programs and the apps' CLI11 parsers spend their run time in the libraries they call, which
# keep the build type's flags; -O3 would cost them up to twice the compile CPU (docs/results.md).
set(SS_COMPILE_BOUND_OPT "-O1" CACHE STRING "Optimisation flag for test programs and CLI parsers")
function(ss_compile_bound target)
  if(SS_COMPILE_BOUND_OPT)
    target_compile_options(${target} PRIVATE ${SS_COMPILE_BOUND_OPT})
  endif()
endfunction()

if(SS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SS_FUZZ)
  # Coverage instrumentation for everything the fuzz targets link (libFuzzer's main only in fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

function(ss_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ss_${M_NAME} STATIC ${M_SOURCES})
  add_library(ss::${M_NAME} ALIAS ss_${M_NAME})
  add_library(stylespheres::${M_NAME} ALIAS ss_${M_NAME})
  set_target_properties(ss_${M_NAME} PROPERTIES EXPORT_NAME ${M_NAME})
  set_property(GLOBAL APPEND PROPERTY SS_MODULES ${M_NAME})
  target_include_directories(ss_${M_NAME} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(ss_${M_NAME} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  ss_warnings(ss_${M_NAME})
endfunction()

# Helpers shared by every test program (temporary folders and the like).
if(SS_BUILD_TESTS AND NOT TARGET ss_testing)
  add_library(ss_testing INTERFACE)
  target_include_directories(ss_testing INTERFACE ${PROJECT_SOURCE_DIR}/tests/support)
endif()

function(ss_add_test module)
  if(NOT SS_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT T_NAME)
    set(T_NAME ${module}_test)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} ss_testing GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    SS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ss_warnings(${T_NAME})
  ss_compile_bound(${T_NAME})
  set(properties "")
  if(T_LABELS)
    list(APPEND properties LABELS "${T_LABELS}")
  endif()
  if(T_TIMEOUT)
    list(APPEND properties TIMEOUT ${T_TIMEOUT})
  endif()
  if(properties)
    set(properties PROPERTIES ${properties})
  endif()
  gtest_discover_tests(${T_NAME} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} ${properties})
endfunction()

function(ss_add_benchmark module name)
  if(NOT SS_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE SS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ss_warnings(${name})
endfunction()
