/* sfg/fftw_wisdom.h: how the surface solvers get their FFTW plans.
 *
 * FFTW_MEASURE planning of a 1281x721 DCT takes seconds; the plans it finds
 * are kept as FFTW wisdom in the user's cache folder
 * ($XDG_CACHE_HOME/skinrough/fftw-wisdom, else ~/.cache/skinrough/...), so
 * only the first start on a machine pays for them. When the folder cannot
 * be read or written, planning falls back cleanly to what the mode allows.
 */
#ifndef SR_SFG_FFTW_WISDOM_H
#define SR_SFG_FFTW_WISDOM_H

#include <fftw3.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  SR_SFG_PLAN_MEASURE = 0,  /* FFTW_MEASURE (seeded by the cache), then
                               the cache is updated */
  SR_SFG_PLAN_ESTIMATE,     /* FFTW_ESTIMATE: instant, the cache unused */
  SR_SFG_PLAN_WISDOM        /* measured plan if the cache has it, else
                               FFTW_ESTIMATE; never slow */
} SrSfgPlanMode;

/* Makes a plan with make(ctx, fftw_flags) under the planner lock, in the
 * given mode. *measured (may be NULL) tells whether the plan is a
 * measured one (from the cache or just planned). */
fftw_plan sr_sfg_fftw_plan (SrSfgPlanMode mode, int threads,
    fftw_plan (*make) (void *ctx, unsigned flags), void *ctx, int *measured);

/* Destroys a plan under the planner lock (NULL is fine). */
void sr_sfg_fftw_destroy (fftw_plan p);

/* The wisdom file in use ("" when there is no usable cache folder). */
const char *sr_sfg_fftw_wisdom_path (void);

#ifdef __cplusplus
}
#endif
#endif
