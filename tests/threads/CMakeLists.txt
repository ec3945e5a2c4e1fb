# Every thread the library starts is counted under the caller's `threads`: 1 starts none.
set(ss_threads_deps ss::synth ${CMAKE_DL_LIBS})
set(ss_threads_sequence FALSE)
if(TARGET ss_sequence AND TARGET ss_render AND TARGET ss_mesh)
  set(ss_threads_sequence TRUE)
  list(APPEND ss_threads_deps ss::sequence ss::render ss::mesh)
endif()
ss_add_test(threads NAME threads_test SOURCES threads_test.cpp DEPS ${ss_threads_deps}
            LABELS no_sanitizer)  # it counts pthread_create by standing in for it, which a sanitizer's runtime does too
if(TARGET threads_test AND ss_threads_sequence)
  target_compile_definitions(threads_test PRIVATE SS_TEST_SEQUENCE=1)
endif()

# analogy_render --threads 1 as a whole process: thread_counter.c, preloaded, counts the threads
# it starts (a sanitizer's runtime must come first among the preloaded: the Release stage only).
if(SS_BUILD_TESTS AND TARGET analogy_render_full AND ss_threads_sequence)
  add_library(thread_counter MODULE thread_counter.c)
  target_link_libraries(thread_counter PRIVATE ${CMAKE_DL_LIBS})
  ss_add_test(threads NAME app_threads_test SOURCES app_threads_test.cpp LABELS no_sanitizer)
  add_dependencies(app_threads_test analogy_render analogy_render_full thread_counter)  # meshes run the full program
  target_compile_definitions(app_threads_test PRIVATE ANALOGY_RENDER="$<TARGET_FILE:analogy_render>"
                             THREAD_COUNTER="$<TARGET_FILE:thread_counter>")
endif()
