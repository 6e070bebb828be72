/* sfg/sfg.c: the surface-from-gradients entry point (sfg.h). */
#include "sfg/sfg.h"
#include "sfg/baselines.h"
#include "sfg/dgp.h"
#include "common/names.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct SrSfgSolver {
  SrSfgMethod method;
  int w, h;
  SrDgpPlan *dgp;
  SrFcPlan *fc;
  SrPoissonPlan *poisson;
  int measured;
};

static const char *const names[SR_SFG_N_METHODS] = { "dgp", "fc", "poisson" };

const char *
sr_sfg_method_name (SrSfgMethod m)
{
  return sr_name_of (names, SR_SFG_N_METHODS, (int) m);
}

int
sr_sfg_method_from_name (const char *name)
{
  return sr_name_index (names, SR_SFG_N_METHODS, name);
}

void
sr_sfg_options_init (SrSfgOptions * o)
{
  memset (o, 0, sizeof *o);
  o->planning = SR_SFG_PLANNING_MEASURE;
  o->masked = SR_SFG_MASKED_MG;
  o->threads = 1;
}

double
sr_sfg_solver_bytes (SrSfgMethod method, int w, int h, int with_holes)
{
  double n = (double) w * h, nv = (double) (w + 1) * (h + 1);
  switch (method) {
    case SR_SFG_METHOD_DGP:
      return sr_dgp_plan_bytes (w, h, with_holes);
    case SR_SFG_METHOD_FC:
      /* gx, gy, zc; two half spectra; vertex scratch */
      return n * 24 + 2.0 * h * (w / 2 + 1) * 16 + nv * 9;
    case SR_SFG_METHOD_POISSON:
      return n * 32 + nv * 9;
  }
  return 0.0;
}

SrStatus
sr_sfg_check_memory (SrSfgMethod method, int w, int h, double limit,
    SrError * err)
{
  double need, have;
  long pages = sysconf (_SC_PHYS_PAGES), psz = sysconf (_SC_PAGESIZE);
  if (w < 1 || h < 1)
    return sr_error_set (err, SR_ERR_ARG, "a gradient field of %dx%d is not "
        "supported (width and height must be positive)", w, h);
  need = sr_sfg_solver_bytes (method, w, h, 0);
  have = pages > 0 && psz > 0 ? (double) pages * psz : 0.0;
  if (w > 32767 || h > 32767 || (double) (w + 1) * (h + 1) > 268435456.0)
    return sr_error_set (err, SR_ERR_NOMEM, "a %dx%d gradient field would "
        "need %.1f GiB for the %s solver; the largest supported is 32767 "
        "pixels a side and 2^28 vertices", w, h, need / 1073741824.0,
        sr_sfg_method_name (method));
  if (limit <= 0.0 && have > 0.0) {
    /* half the machine: the rest of the pipeline holds frames too */
    if (need > 0.5 * have)
      return sr_error_set (err, SR_ERR_NOMEM, "a %dx%d gradient field needs "
          "%.1f GiB for the %s solver, more than half of the %.1f GiB of "
          "this machine", w, h, need / 1073741824.0,
          sr_sfg_method_name (method), have / 1073741824.0);
  } else if (limit > 0.0 && need > limit) {
    return sr_error_set (err, SR_ERR_NOMEM, "a %dx%d gradient field needs "
        "%.1f GiB for the %s solver, more than the %.1f GiB allowed", w, h,
        need / 1073741824.0, sr_sfg_method_name (method),
        limit / 1073741824.0);
  }
  return SR_OK;
}

SrSfgSolver *
sr_sfg_solver_new (SrSfgMethod method, int w, int h, const SrSfgOptions * opt,
    SrError * err)
{
  SrSfgOptions def;
  SrSfgSolver *s;
  unsigned flags = 0;

  if (!opt) {
    sr_sfg_options_init (&def);
    opt = &def;
  }
  if ((unsigned) method >= SR_SFG_N_METHODS) {
    sr_error_set (err, SR_ERR_ARG, "unknown surface-from-gradients method %d",
        (int) method);
    return NULL;
  }
  s = calloc (1, sizeof *s);
  if (!s) {
    sr_error_set (err, SR_ERR_NOMEM, "out of memory");
    return NULL;
  }
  s->method = method;
  s->w = w;
  s->h = h;
  if (opt->planning == SR_SFG_PLANNING_ESTIMATE)
    flags |= SR_SFG_FFTW_ESTIMATE;
  else if (opt->planning == SR_SFG_PLANNING_WISDOM)
    flags |= SR_SFG_FFTW_WISDOM;
  switch (method) {
    case SR_SFG_METHOD_DGP:
      if (opt->masked == SR_SFG_MASKED_CHOLMOD)
        flags |= SR_DGP_MASKED_CHOLMOD;
      s->dgp = sr_dgp_plan_new (w, h, flags, opt->threads, err);
      if (s->dgp && opt->tolerance > 0.0)
        sr_dgp_plan_set_tolerance (s->dgp, opt->tolerance);
      s->measured = s->dgp && sr_dgp_plan_measured (s->dgp);
      break;
    case SR_SFG_METHOD_FC:
      s->fc = sr_fc_plan_new (w, h, flags, opt->threads, err);
      s->measured = opt->planning == SR_SFG_PLANNING_MEASURE;
      break;
    case SR_SFG_METHOD_POISSON:
      s->poisson = sr_poisson_plan_new (w, h, flags, opt->threads, err);
      s->measured = opt->planning == SR_SFG_PLANNING_MEASURE;
      break;
  }
  if (!s->dgp && !s->fc && !s->poisson) {
    free (s);
    return NULL;
  }
  return s;
}

SrStatus
sr_sfg_solver_solve (SrSfgSolver * s, const float *gx, const float *gy,
    double scale, float *z, SrError * err)
{
  switch (s->method) {
    case SR_SFG_METHOD_DGP:
      return sr_dgp_solve (s->dgp, gx, gy, scale, z, err);
    case SR_SFG_METHOD_FC:
      sr_fc_solve (s->fc, gx, gy, scale, z);
      return SR_OK;
    case SR_SFG_METHOD_POISSON:
      sr_poisson_solve (s->poisson, gx, gy, scale, z);
      return SR_OK;
  }
  return sr_error_set (err, SR_ERR_STATE, "no solver");
}

void
sr_sfg_solver_free (SrSfgSolver * s)
{
  if (!s)
    return;
  sr_dgp_plan_free (s->dgp);
  sr_fc_plan_free (s->fc);
  sr_poisson_plan_free (s->poisson);
  free (s);
}

SrSfgMethod
sr_sfg_solver_method (const SrSfgSolver * s)
{
  return s->method;
}

void
sr_sfg_solver_size (const SrSfgSolver * s, int *w, int *h)
{
  *w = s->w;
  *h = s->h;
}

SrStatus
sr_sfg_solver_prepare_holes (SrSfgSolver * s, SrError * err)
{
  return s->dgp ? sr_dgp_plan_prepare_masked (s->dgp, err) : SR_OK;
}

int
sr_sfg_solver_measured (const SrSfgSolver * s)
{
  return s->measured;
}

struct SrDgpPlan *
sr_sfg_solver_dgp (SrSfgSolver * s)
{
  return s->dgp;
}

void
sr_sfg_solver_describe (const SrSfgSolver * s, char *buf, int len)
{
  SrDgpStats st;
  static const char *const path[3] = { "DCT", "CHOLMOD", "MG-PCG" };
  if (!s->dgp) {
    snprintf (buf, len, "%s", sr_sfg_method_name (s->method));
    return;
  }
  sr_dgp_plan_get_stats (s->dgp, &st);
  snprintf (buf, len, "dgp %s path, %d missing facets, %d parts, %d isolated "
      "vertices, %d iterations, refactorised %d, %d updown columns, "
      "residual %.3g", path[st.masked < 3 ? st.masked : 0], st.missing,
      st.components, st.isolated, st.iterations, st.refactorised,
      st.updown_columns, st.residual);
}
