// Loaded into a program by LD_PRELOAD, it stands in for pthread_create and counts the calls: at the
// program's exit it writes the count to the file SS_THREADS_STARTED_FILE names.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

static int started;

int pthread_create(pthread_t* thread, const pthread_attr_t* attr, void* (*start)(void*), void* arg) {
  typedef int (*Create)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);
  static Create next;
  if (!next) next = (Create)dlsym(RTLD_NEXT, "pthread_create");
  __atomic_fetch_add(&started, 1, __ATOMIC_SEQ_CST);
  return next(thread, attr, start, arg);
}

__attribute__((destructor)) static void write_count(void) {
  const char* path = getenv("SS_THREADS_STARTED_FILE");
  FILE* f = path ? fopen(path, "w") : NULL;
  if (!f) return;
  fprintf(f, "%d\n", __atomic_load_n(&started, __ATOMIC_SEQ_CST));
  fclose(f);
}
