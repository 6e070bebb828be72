/* testutil.c: see testutil.h. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void
sr_test_rng_seed (SrTestRng * r, uint64_t seed)
{
  r->s = seed;
}

uint64_t
sr_test_rng_u64 (SrTestRng * r)
{
  /* splitmix64 */
  uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double
sr_test_rng_uniform (SrTestRng * r)
{
  return (sr_test_rng_u64 (r) >> 11) * (1.0 / 9007199254740992.0);
}

double
sr_test_rng_gauss (SrTestRng * r)
{
  double u1 = sr_test_rng_uniform (r), u2 = sr_test_rng_uniform (r);
  if (u1 < 1e-300)
    u1 = 1e-300;
  return sqrt (-2.0 * log (u1)) * cos (2.0 * M_PI * u2);
}

#define MAX_ABS_DIFF(a, b, n, acc) do {                         \
    for (size_t i_ = 0; i_ < (n); i_++) {                       \
      int na_ = isnan ((double) (a)[i_]), nb_ = isnan ((double) (b)[i_]); \
      double d_;                                                 \
      if (na_ && nb_) continue;                                  \
      if (na_ || nb_) return INFINITY;                           \
      d_ = fabs ((double) (a)[i_] - (double) (b)[i_]);           \
      if (d_ > (acc)) (acc) = d_;                                \
    }                                                            \
  } while (0)

double
sr_test_max_abs_diff_f (const float *a, const float *b, size_t n)
{
  double m = 0;
  MAX_ABS_DIFF (a, b, n, m);
  return m;
}

double
sr_test_max_abs_diff_d (const double *a, const double *b, size_t n)
{
  double m = 0;
  MAX_ABS_DIFF (a, b, n, m);
  return m;
}

const char *
sr_test_data_path (const char *name)
{
  static char buf[4096];
  const char *d = getenv ("SR_TEST_DATA");
  snprintf (buf, sizeof buf, "%s/%s", d ? d : "tests/data", name);
  return buf;
}
