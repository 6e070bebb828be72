/* common/grid.c: see grid.h. */
#include "common/grid.h"

#include <stdint.h>
#include <string.h>

int
sr_reflect101 (int i, int n)
{
  int period;
  if (n <= 1)
    return 0;
  period = 2 * (n - 1);
  i %= period;
  if (i < 0)
    i += period;
  return i < n ? i : period - i;
}

int
sr_has_nonfinite_f32 (const float *data, size_t n)
{
  /* NaN and +-Inf are the floats whose exponent bits are all ones; adding
   * one exponent step to those bits carries into bit 31 exactly then. An
   * integer OR reduction vectorises, unlike a float test. */
  uint32_t acc = 0;
  for (size_t i = 0; i < n; i++) {
    uint32_t u;
    memcpy (&u, &data[i], sizeof u);
    acc |= (u & 0x7f800000u) + 0x00800000u;
  }
  return (acc & 0x80000000u) != 0;
}
