/* tools/bench/benchutil.c: see benchutil.h. */
#include "benchutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double clock_ms (clockid_t id);

double
sr_bench_now_ms (void)
{
  return clock_ms (CLOCK_MONOTONIC);
}

static double
clock_ms (clockid_t id)
{
  struct timespec ts;
  clock_gettime (id, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double
sr_bench_thread_cpu_ms (void)
{
  return clock_ms (CLOCK_THREAD_CPUTIME_ID);
}

double
sr_bench_process_cpu_ms (void)
{
  return clock_ms (CLOCK_PROCESS_CPUTIME_ID);
}

int
sr_bench_cmp_double (const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;
  return (x > y) - (x < y);
}

double
sr_bench_quantile (const double *v, size_t n, double q)
{
  double *c, r;
  size_t k;
  if (n == 0)
    return NAN;
  c = malloc (n * sizeof *c);
  if (!c)
    return NAN;
  memcpy (c, v, n * sizeof *c);
  qsort (c, n, sizeof *c, sr_bench_cmp_double);
  if (q < 0)
    q = 0;
  if (q > 1)
    q = 1;
  k = (size_t) floor (q * (double) (n - 1) + 0.5);
  r = c[k];
  free (c);
  return r;
}

double
sr_bench_median (const double *v, size_t n)
{
  return sr_bench_quantile (v, n, 0.5);
}
