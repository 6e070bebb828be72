/* common/fftw_lock.c: see sr_fftw_lock.h. */
#include "common/fftw_lock.h"

#include <fftw3.h>
#include <pthread.h>

static pthread_mutex_t planner_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t planner_once = PTHREAD_ONCE_INIT;
static int threads_ok;

static void
planner_init (void)
{
  /* Also protects planners in libraries we do not control. */
  fftw_make_planner_thread_safe ();
  threads_ok = fftw_init_threads ();
}

void
sr_fftw_lock (int threads)
{
  pthread_once (&planner_once, planner_init);
  pthread_mutex_lock (&planner_lock);
  if (threads_ok)
    fftw_plan_with_nthreads (threads < 1 ? 1 : threads);
}

void
sr_fftw_unlock (void)
{
  pthread_mutex_unlock (&planner_lock);
}
