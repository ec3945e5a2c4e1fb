# Every thread the library starts is counted under the caller's `threads`: 1 starts none.
ss_add_test(threads NAME threads_test SOURCES threads_test.cpp DEPS ss::synth ${CMAKE_DL_LIBS}
            LABELS no_sanitizer)  # it counts pthread_create by standing in for it, which a sanitizer's runtime does too
