/* sfg/plan.h: what every surface-from-gradients plan shares: the size a
 * gradient field may have, the zeroed allocation of the plan, and the FFTW
 * plan mode that the common flag bits ask for. */
#ifndef SR_SFG_PLAN_H
#define SR_SFG_PLAN_H

#include <stddef.h>

#include "common/status.h"
#include "sfg/fftw_wisdom.h"

/* Flag bits the solvers share (SR_DGP_FFTW_*, SR_SFG_FFTW_* have these
 * values). */
enum { SR_SFG_FLAG_ESTIMATE = 1 << 1, SR_SFG_FLAG_WISDOM = 1 << 5 };

/* SR_OK for a W x H field with 1 <= W, H <= 32767 whose vertex grid fits
 * the solvers' 32-bit indexing; SR_ERR_ARG with the sentence otherwise. */
SrStatus sr_sfg_check_size (int w, int h, SrError * err);

/* The size check, then calloc(1, size); NULL with err set on failure. */
void *sr_sfg_plan_calloc (size_t size, int w, int h, SrError * err);

/* FFTW plan mode of the flags: ESTIMATE, else WISDOM, else MEASURE. */
SrSfgPlanMode sr_sfg_plan_mode (unsigned flags);

#endif
