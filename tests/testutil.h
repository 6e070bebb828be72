/* testutil.h: small helpers shared by the tests (deterministic random
 * numbers, comparisons). Nothing here computes an expected value. */
#ifndef SR_TESTUTIL_H
#define SR_TESTUTIL_H

#include <stddef.h>
#include <stdint.h>

typedef struct { uint64_t s; } SrTestRng;

void sr_test_rng_seed (SrTestRng * r, uint64_t seed);
uint64_t sr_test_rng_u64 (SrTestRng * r);
double sr_test_rng_uniform (SrTestRng * r);            /* [0, 1) */
double sr_test_rng_gauss (SrTestRng * r);              /* N(0, 1) */

/* Largest |a-b| over n values; NaN in both counts as equal, NaN in one as
 * infinity. */
double sr_test_max_abs_diff_f (const float *a, const float *b, size_t n);
double sr_test_max_abs_diff_d (const double *a, const double *b, size_t n);

/* Path of a file in the test data folder ($SR_TEST_DATA), static buffer. */
const char *sr_test_data_path (const char *name);

#endif
