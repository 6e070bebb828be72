/* sfg/dgp.c: local shaping and global blending of Xie et al. 2014 (eq. 16),
 * solved exactly. See dgp.h and docs/sfgblend.md for the derivation.
 *
 * Normal equations: L z = b with L = sum_f S_f^T P S_f, P = I - 11^T/4,
 * b = sum_f S_f^T d_f. On a full grid L = Dy(x)Dx - Ay(x)Ax (D =
 * diag(1,2,..,2,1), A = (D+S)/2), whose generalised eigenvectors are the
 * DCT-I cosines: one forward and one inverse 2-D REDFT00 solve it.
 * With missing facets the system M = L_valid + pins + isolated vertices is
 * SPD and factorised by CHOLMOD on the fixed full-grid pattern.
 */
#include "sfg/dgp.h"
#include "common/fftw_lock.h"

#include <cholmod.h>
#include <fftw3.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef SuiteSparse_long sr_long;

/* Relative residual of the masked solve above which refinement runs, and
 * above which (after refinement) the factor is rebuilt from scratch. */
#define RESIDUAL_REFINE 1e-12
#define RESIDUAL_REBUILD 1e-10
#define MAX_REFINE 3
#define UPDOWN_BATCH 64   /* columns per cholmod_updown call */

struct SrDgpPlan {
  int w, h, nx, ny, nv, nf;
  unsigned flags;
  int threads;
  char err[256];
  SrDgpStats stats;

  /* full grid: DCT-I */
  double *buf;          /* nv, FFTW-aligned */
  double *fac;          /* nv: N_l N_k / ((1 - ly lk) D_l D_k), 0 at (0,0) */
  double *idx, *idy;    /* 1 / D along x and y */
  fftw_plan dct;

  /* masked grid: CHOLMOD */
  int sparse_ready;
  cholmod_common cc;
  cholmod_sparse *M;    /* upper triangle, full-grid 9-point pattern */
  cholmod_factor *Lsym; /* symbolic analysis, kept for refactorisation */
  cholmod_factor *L;
  int have_factor;
  cholmod_dense *B, *X, *Y, *E, *R, *DX;
  cholmod_sparse *C;    /* UPDOWN_BATCH columns of updown terms */
  uint8_t *mask, *fact_mask;    /* nf: 1 valid */
  uint8_t *tflag, *fact_tflag;  /* nv: 1 pinned or isolated */
  int *comp;            /* nv: component, -1 isolated */
  int *uf;              /* nv: union-find parents, then labels */
  double *csum;         /* nv: per-component sums */
  int *ccount;
  double *mx;           /* nv: M x */
  int ncomp, nisolated;
  int accum;
  int max_rank, max_accum;
  int limits_fixed;     /* set by sr_dgp_plan_set_updown_limits */
  double t_fact, t_col; /* measured ms of a factorisation, of a column */
};

static double
now_ms (void)
{
  struct timespec t;
  clock_gettime (CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static void
set_err (char *err, size_t len, const char *fmt, ...)
{
  va_list ap;
  if (!err || !len)
    return;
  va_start (ap, fmt);
  vsnprintf (err, len, fmt, ap);
  va_end (ap);
}

void
sr_dgp_local_shaping (double gx, double gy, double d[4])
{
  /* Corners of a unit facet relative to its centre, on the plane of slope
   * (gx, gy): TL (-1/2,-1/2), TR (1/2,-1/2), BR (1/2,1/2), BL (-1/2,1/2). */
  d[0] = -(gx + gy) * 0.5;
  d[1] = (gx - gy) * 0.5;
  d[2] = (gx + gy) * 0.5;
  d[3] = (gy - gx) * 0.5;
}

int
sr_dgp_rhs (int w, int h, const float *gx, const float *gy, double *b)
{
  int nx = w + 1, missing = 0;
  memset (b, 0, sizeof (double) * (size_t) nx * (h + 1));
  for (int j = 0; j < h; j++) {
    const float *px = gx + (size_t) j * w, *py = gy + (size_t) j * w;
    double *top = b + (size_t) j * nx, *bot = top + nx;
    for (int i = 0; i < w; i++) {
      double s, d;
      if (!sr_dgp_facet_valid (px[i], py[i])) {
        missing++;
        continue;
      }
      s = 0.5 * ((double) px[i] + py[i]);
      d = 0.5 * ((double) px[i] - py[i]);
      top[i] -= s;
      top[i + 1] += d;
      bot[i + 1] += s;
      bot[i] -= d;
    }
  }
  return missing;
}

/* ---- full grid ---------------------------------------------------------- */

static int
dct_setup (SrDgpPlan * p)
{
  int nx = p->nx, ny = p->ny;
  double *lx = malloc (sizeof (double) * nx), *ly = malloc (sizeof (double) * ny);
  double *nrx = malloc (sizeof (double) * nx), *nry = malloc (sizeof (double) * ny);
  unsigned pf = (p->flags & SR_DGP_FFTW_ESTIMATE) ? FFTW_ESTIMATE : FFTW_MEASURE;
  int ok = 1;

  p->buf = fftw_malloc (sizeof (double) * p->nv);
  p->fac = malloc (sizeof (double) * p->nv);
  p->idx = malloc (sizeof (double) * nx);
  p->idy = malloc (sizeof (double) * ny);
  if (!lx || !ly || !nrx || !nry || !p->buf || !p->fac || !p->idx || !p->idy) {
    set_err (p->err, sizeof p->err, "out of memory for the %dx%d DCT solver",
        p->w, p->h);
    ok = 0;
    goto done;
  }
  /* Generalised eigenvalues of (A, D) on a path of n vertices:
   * lambda_k = (1 + cos(pi k/(n-1)))/2; D-norm of cos(pi k i/(n-1)) is
   * 2(n-1) at k = 0, n-1 and n-1 otherwise. */
  for (int k = 0; k < nx; k++) {
    lx[k] = 0.5 * (1.0 + cos (M_PI * k / (nx - 1)));
    nrx[k] = (k == 0 || k == nx - 1) ? 1.0 / (2.0 * (nx - 1)) : 1.0 / (nx - 1);
    p->idx[k] = (k == 0 || k == nx - 1) ? 1.0 : 0.5;
  }
  for (int l = 0; l < ny; l++) {
    ly[l] = 0.5 * (1.0 + cos (M_PI * l / (ny - 1)));
    nry[l] = (l == 0 || l == ny - 1) ? 1.0 / (2.0 * (ny - 1)) : 1.0 / (ny - 1);
    p->idy[l] = (l == 0 || l == ny - 1) ? 1.0 : 0.5;
  }
  /* REDFT00 computes C^T D x, so both transforms are preceded by 1/D; the
   * second 1/D (in frequency) is folded in here. */
  for (int l = 0; l < ny; l++)
    for (int k = 0; k < nx; k++) {
      double den = 1.0 - ly[l] * lx[k];
      p->fac[(size_t) l * nx + k] = (l == 0 && k == 0) ? 0.0 :
          nry[l] * nrx[k] / den * p->idy[l] * p->idx[k];
    }

  sr_fftw_lock (p->threads);
  p->dct = fftw_plan_r2r_2d (ny, nx, p->buf, p->buf, FFTW_REDFT00,
      FFTW_REDFT00, pf);
  sr_fftw_unlock ();
  if (!p->dct) {
    set_err (p->err, sizeof p->err, "FFTW could not plan a %dx%d DCT-I",
        nx, ny);
    ok = 0;
  }
done:
  free (lx);
  free (ly);
  free (nrx);
  free (nry);
  return ok;
}

/* Solves L z = b for the b already in p->buf. */
static void
dct_solve (SrDgpPlan * p, double scale, float *z)
{
  int nx = p->nx, ny = p->ny;
  size_t nv = p->nv;
  double *b = p->buf, mean = 0.0;

  for (int l = 0; l < ny; l++) {
    double *row = b + (size_t) l * nx, dy = p->idy[l];
    for (int k = 0; k < nx; k++)
      row[k] *= dy * p->idx[k];
  }
  fftw_execute (p->dct);
  for (size_t v = 0; v < nv; v++)
    b[v] *= p->fac[v];
  fftw_execute (p->dct);
  for (size_t v = 0; v < nv; v++)
    mean += b[v];
  mean /= (double) nv;
  for (size_t v = 0; v < nv; v++)
    z[v] = (float) ((b[v] - mean) * scale);
}

/* ---- masked grid -------------------------------------------------------- */

/* Position of entry (r, c), r <= c, in the upper-triangle pattern. */
static inline sr_long
mpos (const SrDgpPlan * p, sr_long r, sr_long c)
{
  const sr_long *Ap = p->M->p, *Ai = p->M->i;
  for (sr_long q = Ap[c]; q < Ap[c + 1]; q++)
    if (Ai[q] == r)
      return q;
  return -1;                    /* not reached: the pattern is complete */
}

static int
sparse_fail (SrDgpPlan * p, const char *what)
{
  set_err (p->err, sizeof p->err, "CHOLMOD failed to %s for a %dx%d grid "
      "(status %d%s)", what, p->w, p->h, p->cc.status,
      p->cc.status == CHOLMOD_OUT_OF_MEMORY ? ", out of memory" : "");
  return 0;
}

static int
sparse_setup (SrDgpPlan * p)
{
  int nx = p->nx, ny = p->ny;
  sr_long nv = p->nv, nnz = 0;
  cholmod_common *c = &p->cc;

  cholmod_l_start (c);
  c->print = 0;
  p->sparse_ready = 1;          /* cholmod_l_finish is due from now on */

  /* Column c of the upper triangle holds the rows of its neighbours that
   * come first in raster order: (-1,-1), (0,-1), (+1,-1), (-1,0), itself. */
  p->M = cholmod_l_allocate_sparse (nv, nv, (size_t) nv * 5, 1, 1, 1,
      CHOLMOD_REAL, c);
  if (!p->M)
    return sparse_fail (p, "allocate the normal matrix");
  {
    sr_long *Ap = p->M->p, *Ai = p->M->i;
    double *Ax = p->M->x;
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        sr_long col = (sr_long) j * nx + i;
        Ap[col] = nnz;
        if (j > 0) {
          if (i > 0)
            Ai[nnz++] = col - nx - 1;
          Ai[nnz++] = col - nx;
          if (i < nx - 1)
            Ai[nnz++] = col - nx + 1;
        }
        if (i > 0)
          Ai[nnz++] = col - 1;
        Ai[nnz++] = col;
      }
    Ap[nv] = nnz;
    /* The full grid's values, for the analysis only. */
    for (sr_long q = 0; q < nnz; q++)
      Ax[q] = 1.0;
  }
  p->Lsym = cholmod_l_analyze (p->M, c);
  if (!p->Lsym)
    return sparse_fail (p, "analyse the normal matrix");
  p->B = cholmod_l_zeros (nv, 1, CHOLMOD_REAL, c);
  p->R = cholmod_l_zeros (nv, 1, CHOLMOD_REAL, c);
  p->C = cholmod_l_allocate_sparse (nv, UPDOWN_BATCH, 4 * UPDOWN_BATCH, 1, 1,
      0, CHOLMOD_REAL, c);
  p->mask = malloc (p->nf);
  p->fact_mask = malloc (p->nf);
  p->tflag = malloc (nv);
  p->fact_tflag = malloc (nv);
  p->comp = malloc (sizeof (int) * nv);
  p->uf = malloc (sizeof (int) * nv);
  p->csum = malloc (sizeof (double) * nv);
  p->ccount = malloc (sizeof (int) * nv);
  p->mx = malloc (sizeof (double) * nv);
  if (!p->B || !p->R || !p->C || !p->mask || !p->fact_mask || !p->tflag ||
      !p->fact_tflag || !p->comp || !p->uf || !p->csum || !p->ccount || !p->mx)
    return sparse_fail (p, "allocate its workspace");
  return 1;
}

static inline int
uf_find (int *uf, int v)
{
  while (uf[v] != v) {
    uf[v] = uf[uf[v]];
    v = uf[v];
  }
  return v;
}

static inline void
uf_union (int *uf, int a, int b)
{
  a = uf_find (uf, a);
  b = uf_find (uf, b);
  if (a < b)
    uf[b] = a;
  else if (b < a)
    uf[a] = b;
}

/* Labels the connected parts of the valid facets (p->mask) and sets the
 * pin (first vertex in raster order of each part) and isolated flags. */
static void
label_components (SrDgpPlan * p)
{
  int w = p->w, h = p->h, nx = p->nx, nv = p->nv;
  int *uf = p->uf, *comp = p->comp;

  for (int v = 0; v < nv; v++) {
    uf[v] = v;
    comp[v] = -1;               /* -1: no valid facet yet */
  }
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      int tl = j * nx + i;
      if (!p->mask[(size_t) j * w + i])
        continue;
      uf_union (uf, tl, tl + 1);
      uf_union (uf, tl, tl + nx);
      uf_union (uf, tl, tl + nx + 1);
      comp[tl] = comp[tl + 1] = comp[tl + nx] = comp[tl + nx + 1] = 0;
    }
  p->ncomp = 0;
  p->nisolated = 0;
  /* Roots are the smallest vertex of their part, so a raster scan meets
   * every root before the rest of its part. */
  for (int v = 0; v < nv; v++) {
    if (comp[v] < 0) {
      p->tflag[v] = 1;
      p->nisolated++;
      continue;
    }
    {
      int r = uf_find (uf, v);
      if (r == v) {
        comp[v] = p->ncomp++;
        p->tflag[v] = 1;
      } else {
        comp[v] = comp[r];
        p->tflag[v] = 0;
      }
    }
  }
}

static int
refactorise (SrDgpPlan * p)
{
  cholmod_common *c = &p->cc;
  int w = p->w, h = p->h, nx = p->nx;
  double *Ax = p->M->x;
  sr_long nnz = ((sr_long *) p->M->p)[p->nv];

  memset (Ax, 0, sizeof (double) * nnz);
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      sr_long v[4];
      if (!p->mask[(size_t) j * w + i])
        continue;
      v[0] = (sr_long) j * nx + i;
      v[1] = v[0] + 1;
      v[2] = v[0] + nx;         /* BL */
      v[3] = v[0] + nx + 1;     /* BR */
      for (int a = 0; a < 4; a++) {
        Ax[mpos (p, v[a], v[a])] += 0.75;
        for (int b = a + 1; b < 4; b++)
          Ax[mpos (p, v[a], v[b])] -= 0.25;
      }
    }
  for (sr_long v = 0; v < p->nv; v++)
    if (p->tflag[v])
      Ax[mpos (p, v, v)] += 1.0;

  double t0 = now_ms ();

  if (p->L)
    cholmod_l_free_factor (&p->L, c);
  p->have_factor = 0;
  p->L = cholmod_l_copy_factor (p->Lsym, c);
  if (!p->L)
    return sparse_fail (p, "copy the symbolic factor");
  if (!cholmod_l_factorize (p->M, p->L, c) || c->status != CHOLMOD_OK)
    return sparse_fail (p, "factorise the normal matrix");
  memcpy (p->fact_mask, p->mask, p->nf);
  memcpy (p->fact_tflag, p->tflag, p->nv);
  p->have_factor = 1;
  p->accum = 0;
  p->t_fact = now_ms () - t0;
  p->stats.refactorised = 1;
  return 1;
}

/* Appends one column with up to 4 entries (original vertex numbers) to C,
 * in the factor's permuted row order, rows sorted. */
static void
c_add_column (SrDgpPlan * p, int n, const sr_long * v, const double *x)
{
  cholmod_sparse *C = p->C;
  sr_long *Cp = C->p, *Ci = C->i, col = C->ncol, q = Cp[col];
  double *Cx = C->x;
  sr_long r[4];
  double y[4];
  for (int a = 0; a < n; a++) {
    r[a] = p->uf[v[a]];         /* inverse permutation, see updown () */
    y[a] = x[a];
  }
  for (int a = 1; a < n; a++)
    for (int b = a; b > 0 && r[b - 1] > r[b]; b--) {
      sr_long t = r[b];
      double u = y[b];
      r[b] = r[b - 1];
      y[b] = y[b - 1];
      r[b - 1] = t;
      y[b - 1] = u;
    }
  for (int a = 0; a < n; a++) {
    Ci[q + a] = r[a];
    Cx[q + a] = y[a];
  }
  Cp[col + 1] = q + n;
  C->ncol = col + 1;
}

static int
c_flush (SrDgpPlan * p, int update)
{
  int ok = 1;
  if (p->C->ncol == 0)
    return 1;
  p->C->nzmax = 4 * UPDOWN_BATCH;
  ok = cholmod_l_updown (update, p->C, p->L, &p->cc) && p->cc.status == CHOLMOD_OK;
  p->stats.updown_columns += (int) p->C->ncol;
  p->C->ncol = 0;
  ((sr_long *) p->C->p)[0] = 0;
  return ok;
}

/* P = Q Q^T over TL, TR, BR, BL with the three Hadamard columns. */
static const double hadamard[3][4] = {
  {0.5, -0.5, 0.5, -0.5}, {0.5, 0.5, -0.5, -0.5}, {0.5, -0.5, -0.5, 0.5}
};

static int
updown (SrDgpPlan * p)
{
  int w = p->w, h = p->h, nx = p->nx, timed = !p->L->is_super;
  const sr_long *perm = p->L->Perm;
  double t0 = now_ms ();

  /* uf is free after labelling: hold the inverse permutation in it (the
   * rows of C are in the factor's permuted order). */
  for (sr_long k = 0; k < p->nv; k++)
    p->uf[perm[k]] = (int) k;
  p->C->ncol = 0;
  ((sr_long *) p->C->p)[0] = 0;
  /* Updates first, so the matrix stays positive definite throughout. */
  for (int update = 1; update >= 0; update--) {
    uint8_t want = update ? 1 : 0;
    for (int j = 0; j < h; j++)
      for (int i = 0; i < w; i++) {
        size_t f = (size_t) j * w + i;
        sr_long v[4];
        if (p->mask[f] == p->fact_mask[f] || p->mask[f] != want)
          continue;
        v[0] = (sr_long) j * nx + i;
        v[1] = v[0] + 1;
        v[2] = v[0] + nx + 1;
        v[3] = v[0] + nx;
        for (int q = 0; q < 3; q++) {
          if (p->C->ncol == UPDOWN_BATCH && !c_flush (p, update))
            return 0;
          c_add_column (p, 4, v, hadamard[q]);
        }
      }
    for (sr_long v = 0; v < p->nv; v++) {
      static const double one = 1.0;
      if (p->tflag[v] == p->fact_tflag[v] || p->tflag[v] != want)
        continue;
      if (p->C->ncol == UPDOWN_BATCH && !c_flush (p, update))
        return 0;
      c_add_column (p, 1, &v, &one);
    }
    if (!c_flush (p, update))
      return 0;
  }
  memcpy (p->fact_mask, p->mask, p->nf);
  memcpy (p->fact_tflag, p->tflag, p->nv);
  /* the first updown after a factorisation also converts the factor to
   * simplicial LDL': not a fair sample of the cost of a column */
  if (timed && p->stats.updown_columns >= 16) {
    double tc = (now_ms () - t0) / p->stats.updown_columns;
    p->t_col = p->t_col > 0.0 ? 0.5 * (p->t_col + tc) : tc;
  }
  return 1;
}

/* y = M x, matrix-free from the current mask and flags. */
static void
apply_m (const SrDgpPlan * p, const double *x, double *y)
{
  int w = p->w, h = p->h, nx = p->nx;
  for (int v = 0; v < p->nv; v++)
    y[v] = p->tflag[v] ? x[v] : 0.0;
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      size_t tl = (size_t) j * nx + i;
      double m;
      if (!p->mask[(size_t) j * w + i])
        continue;
      m = 0.25 * (x[tl] + x[tl + 1] + x[tl + nx] + x[tl + nx + 1]);
      y[tl] += x[tl] - m;
      y[tl + 1] += x[tl + 1] - m;
      y[tl + nx] += x[tl + nx] - m;
      y[tl + nx + 1] += x[tl + nx + 1] - m;
    }
}

static double
residual (SrDgpPlan * p, const double *b, const double *x, double *r)
{
  double rn = 0.0, bn = 0.0;
  apply_m (p, x, p->mx);
  for (int v = 0; v < p->nv; v++) {
    r[v] = b[v] - p->mx[v];
    rn += r[v] * r[v];
    bn += b[v] * b[v];
  }
  return bn > 0.0 ? sqrt (rn / bn) : sqrt (rn);
}

/* With a simplicial factor, cholmod_solve2 asks for a 4 x n workspace Y
 * but leaves it shaped 1 x n, so the next call would reallocate it. Give
 * it back the shape it asks for; the storage is already there. */
static void
reshape_workspace (SrDgpPlan * p)
{
  cholmod_dense *Y = p->Y;
  if (Y && !p->L->is_super && Y->nzmax >= 4 * (size_t) p->nv) {
    Y->nrow = 4;
    Y->ncol = p->nv;
    Y->d = 4;
  }
}

static int
sparse_solve_once (SrDgpPlan * p, double *res)
{
  cholmod_common *c = &p->cc;
  const double *b = p->B->x;
  double *x, *r = p->R->x;

  reshape_workspace (p);
  if (!cholmod_l_solve2 (CHOLMOD_A, p->L, p->B, NULL, &p->X, NULL, &p->Y,
          &p->E, c))
    return sparse_fail (p, "solve the normal equations");
  x = p->X->x;
  *res = residual (p, b, x, r);
  for (int it = 0; it < MAX_REFINE && *res > RESIDUAL_REFINE; it++) {
    double *dx;
    reshape_workspace (p);
    if (!cholmod_l_solve2 (CHOLMOD_A, p->L, p->R, NULL, &p->DX, NULL, &p->Y,
            &p->E, c))
      return sparse_fail (p, "refine the solution");
    dx = p->DX->x;
    for (int v = 0; v < p->nv; v++)
      x[v] += dx[v];
    *res = residual (p, b, x, r);
    p->stats.refinements++;
  }
  return 1;
}

static int
sparse_solve (SrDgpPlan * p, const float *gx, const float *gy, double scale,
    float *z)
{
  int nv = p->nv, nf = p->nf, missing = 0;
  double res;
  const double *x;

  if (!p->sparse_ready && !sparse_setup (p))
    return -1;
  for (int f = 0; f < nf; f++) {
    p->mask[f] = sr_dgp_facet_valid (gx[f], gy[f]);
    missing += !p->mask[f];
  }
  p->stats.masked = 1;
  p->stats.missing = missing;
  if (missing == nf) {
    for (int v = 0; v < nv; v++)
      z[v] = NAN;
    p->stats.components = 0;
    p->stats.isolated = nv;
    return 0;
  }
  if (!p->have_factor || memcmp (p->mask, p->fact_mask, nf) != 0) {
    int rank = 0;
    label_components (p);
    if (!p->limits_fixed && p->t_fact > 0.0 && p->t_col > 0.0) {
      /* cost model measured on this machine: updown while it is cheaper
       * than a factorisation (with a margin for the slower simplicial
       * solves that follow) */
      double r = 0.7 * p->t_fact / p->t_col;
      p->max_rank = r < 64 ? 64 : r > 1e7 ? 10000000 : (int) r;
      p->max_accum = 10 * p->max_rank;
    }
    if (p->have_factor) {
      for (int f = 0; f < nf; f++)
        rank += 3 * (p->mask[f] != p->fact_mask[f]);
      for (int v = 0; v < nv; v++)
        rank += p->tflag[v] != p->fact_tflag[v];
    }
    if (!p->have_factor || (p->flags & SR_DGP_NO_UPDOWN) ||
        rank > p->max_rank || p->accum + rank > p->max_accum) {
      if (!refactorise (p))
        return -1;
    } else {
      if (updown (p))
        p->accum += rank;
      else if (!refactorise (p))
        return -1;
    }
  }
  p->stats.components = p->ncomp;
  p->stats.isolated = p->nisolated;

  sr_dgp_rhs (p->w, p->h, gx, gy, p->B->x);
  if (!sparse_solve_once (p, &res))
    return -1;
  if (res > RESIDUAL_REBUILD && !p->stats.refactorised) {
    /* accumulated updown drift: start again from the mask itself */
    if (!refactorise (p) || !sparse_solve_once (p, &res))
      return -1;
  }
  p->stats.residual = res;

  x = p->X->x;
  memset (p->csum, 0, sizeof (double) * p->ncomp);
  memset (p->ccount, 0, sizeof (int) * p->ncomp);
  for (int v = 0; v < nv; v++)
    if (p->comp[v] >= 0) {
      p->csum[p->comp[v]] += x[v];
      p->ccount[p->comp[v]]++;
    }
  for (int k = 0; k < p->ncomp; k++)
    p->csum[k] /= p->ccount[k];
  for (int v = 0; v < nv; v++)
    z[v] = p->comp[v] < 0 ? NAN :
        (float) ((x[v] - p->csum[p->comp[v]]) * scale);
  return 0;
}

/* ---- plan --------------------------------------------------------------- */

SrDgpPlan *
sr_dgp_plan_new (int w, int h, unsigned flags, int threads, char *err,
    size_t errlen)
{
  SrDgpPlan *p;
  if (w < 1 || h < 1 || w > 32767 || h > 32767) {
    set_err (err, errlen, "a gradient field of %dx%d is not supported "
        "(width and height must be 1..32767)", w, h);
    return NULL;
  }
  if ((double) (w + 1) * (h + 1) > (double) INT32_MAX / 8) {
    set_err (err, errlen, "a gradient field of %dx%d is too large", w, h);
    return NULL;
  }
  p = calloc (1, sizeof *p);
  if (!p) {
    set_err (err, errlen, "out of memory");
    return NULL;
  }
  p->w = w;
  p->h = h;
  p->nx = w + 1;
  p->ny = h + 1;
  p->nv = p->nx * p->ny;
  p->nf = w * h;
  p->flags = flags;
  p->threads = threads < 1 ? 1 : threads;
  /* Measured (docs/sfgblend.md): a factorisation costs as much as about
   * 800 updown columns at 160x120, 2400 at 320x240 and 1500-2000 at
   * 640x480; min(1000, nv/100) stays below that at every size. */
  p->max_rank = p->nv / 100;
  p->max_rank = p->max_rank < 64 ? 64 : p->max_rank > 1000 ? 1000 : p->max_rank;
  p->max_accum = 10 * p->max_rank;
  if (!dct_setup (p) ||
      (!(flags & SR_DGP_LAZY_CHOLMOD) && !sparse_setup (p))) {
    set_err (err, errlen, "%s", p->err);
    sr_dgp_plan_free (p);
    return NULL;
  }
  return p;
}

void
sr_dgp_plan_free (SrDgpPlan * p)
{
  if (!p)
    return;
  if (p->dct) {
    sr_fftw_lock (1);
    fftw_destroy_plan (p->dct);
    sr_fftw_unlock ();
  }
  fftw_free (p->buf);
  free (p->fac);
  free (p->idx);
  free (p->idy);
  if (p->sparse_ready) {
    cholmod_common *c = &p->cc;
    cholmod_l_free_sparse (&p->M, c);
    cholmod_l_free_sparse (&p->C, c);
    cholmod_l_free_factor (&p->Lsym, c);
    cholmod_l_free_factor (&p->L, c);
    cholmod_l_free_dense (&p->B, c);
    cholmod_l_free_dense (&p->X, c);
    cholmod_l_free_dense (&p->Y, c);
    cholmod_l_free_dense (&p->E, c);
    cholmod_l_free_dense (&p->R, c);
    cholmod_l_free_dense (&p->DX, c);
    cholmod_l_finish (c);
  }
  free (p->mask);
  free (p->fact_mask);
  free (p->tflag);
  free (p->fact_tflag);
  free (p->comp);
  free (p->uf);
  free (p->csum);
  free (p->ccount);
  free (p->mx);
  free (p);
}

int
sr_dgp_solve (SrDgpPlan * p, const float *gx, const float *gy, double scale,
    float *z)
{
  int missing = 0;
  memset (&p->stats, 0, sizeof p->stats);
  p->err[0] = '\0';
  if (!(p->flags & SR_DGP_FORCE_CHOLMOD)) {
    /* the scatter also finds the missing facets */
    missing = sr_dgp_rhs (p->w, p->h, gx, gy, p->buf);
    if (!missing) {
      dct_solve (p, scale, z);
      p->stats.components = 1;
      return 0;
    }
  }
  return sparse_solve (p, gx, gy, scale, z);
}

const char *
sr_dgp_plan_error (const SrDgpPlan * p)
{
  return p->err;
}

void
sr_dgp_plan_get_stats (const SrDgpPlan * p, SrDgpStats * s)
{
  *s = p->stats;
}

void
sr_dgp_plan_set_updown_limits (SrDgpPlan * p, int max_rank, int max_accum)
{
  p->max_rank = max_rank;
  p->max_accum = max_accum;
  p->limits_fixed = 1;
}
