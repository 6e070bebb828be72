/* tools/bench/benchutil.h: what every benchmark shares: a monotonic clock
 * in milliseconds, sorting, medians and percentiles of a sample. */
#ifndef SR_BENCHUTIL_H
#define SR_BENCHUTIL_H

#include <stddef.h>

/* CLOCK_MONOTONIC in milliseconds. */
double sr_bench_now_ms (void);

/* CPU time of the calling thread, and of the whole process (all its
 * threads), in milliseconds: what work costs when other processes share
 * the cores. */
double sr_bench_thread_cpu_ms (void);
double sr_bench_process_cpu_ms (void);

/* qsort comparator for doubles (ascending). */
int sr_bench_cmp_double (const void *a, const void *b);

/* The q-quantile (0 <= q <= 1, nearest rank on a sorted copy) of n values;
 * the values are not reordered. NaN when n is 0. */
double sr_bench_quantile (const double *v, size_t n, double q);

/* Median of n values (the 0.5 quantile above). */
double sr_bench_median (const double *v, size_t n);

#endif
