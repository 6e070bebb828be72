/* sfg/sfg.h: surface from gradients, the one entry point of the stage.
 *
 * The caller names a method; the stage picks the code:
 *   dgp      discrete geometry processing (Xie et al. 2014, section 2.3),
 *            the exact minimiser of eq. (16), holes allowed (dgp.h)
 *   fc       Frankot-Chellappa, periodic borders (baseline A1)
 *   poisson  DCT Poisson with Neumann borders (baseline A2)
 *
 * In:  gx, gy, W x H float planes, row-major; a facet whose gx or gy is
 *      not finite is missing.
 * Out: z, (W+1) x (H+1) vertex heights, times scale (see dgp.h and
 *      baselines.h for each method's vertex and NaN rules).
 *
 * new() does all the work that depends on the size only (FFTW plans, from
 * the wisdom cache when the options ask for it); solve() runs a frame and,
 * after the first frame of its kind, allocates nothing. A solver is used by
 * one thread at a time; solvers may be made in several threads.
 */
#ifndef SR_SFG_SFG_H
#define SR_SFG_SFG_H

#include "common/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  SR_SFG_METHOD_DGP = 0,
  SR_SFG_METHOD_FC,
  SR_SFG_METHOD_POISSON
} SrSfgMethod;

#define SR_SFG_N_METHODS 3

typedef enum {
  SR_SFG_PLANNING_MEASURE = 0,  /* FFTW_MEASURE, seeded by and saved to the
                                   wisdom cache (slow the first time) */
  SR_SFG_PLANNING_ESTIMATE,     /* FFTW_ESTIMATE: instant, somewhat slower
                                   transforms */
  SR_SFG_PLANNING_WISDOM        /* measured plans if the cache has them,
                                   else FFTW_ESTIMATE: never slow */
} SrSfgPlanning;

typedef enum {
  SR_SFG_MASKED_MG = 0,         /* CG preconditioned by a multigrid V-cycle */
  SR_SFG_MASKED_CHOLMOD         /* CHOLMOD factorisation (exact reference,
                                   slow first frame with holes) */
} SrSfgMasked;

typedef struct {
  SrSfgPlanning planning;
  SrSfgMasked masked;           /* dgp only */
  int threads;                  /* FFTW threads, 0 or 1 = none */
  double tolerance;             /* dgp MG-PCG relative residual, 0 = 1e-6 */
} SrSfgOptions;

/* Default options: measured plans, MG-PCG for holes, one thread. */
void sr_sfg_options_init (SrSfgOptions * o);

typedef struct SrSfgSolver SrSfgSolver;

/* Makes a solver of `method` for a W x H gradient field (opt NULL: the
 * defaults). Returns NULL with a sentence in err (size, memory, FFTW). */
SrSfgSolver *sr_sfg_solver_new (SrSfgMethod method, int w, int h,
    const SrSfgOptions * opt, SrError * err);
SrStatus sr_sfg_solver_solve (SrSfgSolver * s, const float *gx,
    const float *gy, double scale, float *z, SrError * err);
void sr_sfg_solver_free (SrSfgSolver * s);

SrSfgMethod sr_sfg_solver_method (const SrSfgSolver * s);
/* The gradient field size the solver was made for. */
void sr_sfg_solver_size (const SrSfgSolver * s, int *w, int *h);
/* Prepares now what the first frame with holes would otherwise allocate
 * (dgp's masked solver; nothing for the baselines). */
SrStatus sr_sfg_solver_prepare_holes (SrSfgSolver * s, SrError * err);
/* 1 if every FFTW plan of the solver is a measured one. */
int sr_sfg_solver_measured (const SrSfgSolver * s);
/* One line on what the last solve did (dgp: path, holes, iterations). */
void sr_sfg_solver_describe (const SrSfgSolver * s, char *buf, int len);
/* The DGP plan inside (NULL for the baselines), for statistics. */
struct SrDgpPlan *sr_sfg_solver_dgp (SrSfgSolver * s);

/* "dgp", "fc", "poisson"; from_name returns -1 for an unknown name. */
const char *sr_sfg_method_name (SrSfgMethod m);
int sr_sfg_method_from_name (const char *name);

/* Bytes a solver of `method` needs at W x H, counting the masked solver
 * of dgp that the first hole brings in when with_holes. */
double sr_sfg_solver_bytes (SrSfgMethod method, int w, int h,
    int with_holes);
/* Checks that a solver of W x H fits in `limit` bytes (0: half of this
 * machine's memory, the rest being for the pipeline's frames): SR_OK, or
 * SR_ERR_NOMEM with a sentence naming the size, the memory it would need
 * and the limit. */
SrStatus sr_sfg_check_memory (SrSfgMethod method, int w, int h, double limit,
    SrError * err);

#ifdef __cplusplus
}
#endif
#endif
