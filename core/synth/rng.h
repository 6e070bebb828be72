/* synth/rng.h: the random stream of the synthetic scenes (splitmix64,
 * fixed for reproducibility: a seed gives the same scene everywhere).
 * Internal to core/synth. */
#ifndef SR_SYNTH_RNG_H
#define SR_SYNTH_RNG_H

#include <stdint.h>

static inline uint64_t
sr_synth_rng_u64 (uint64_t * s)
{
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/* Uniform in [lo, hi). */
static inline double
sr_synth_rng_uniform (uint64_t * s, double lo, double hi)
{
  return lo + (hi - lo) * ((sr_synth_rng_u64 (s) >> 11)
      * (1.0 / 9007199254740992.0));
}

#endif
