/* sfg/dgp_masked_mg.c: the masked DGP normal equations L_valid x = b by
 * conjugate gradients preconditioned with a multigrid V-cycle on the
 * masked operator (the live path of sfgblend for frames with holes).
 *
 * Operator. L_valid = sum over valid facets of S_f^T P S_f, P = I - 11^T/4:
 * at vertex v with valid-facet indicators m0 (up-left), m1 (up-right),
 * m2 (down-left), m3 (down-right) its row is 0.75 (m0+m1+m2+m3) on the
 * diagonal, -0.25 (sum of the m of the facets shared) off it. A vertex of
 * no valid facet has an empty row; it is kept at 0 (and is NaN on output).
 *
 * Hierarchy. Vertex-centred coarsening (coarse vertex I at fine 2I,
 * bilinear prolongation P, restriction P^T) with Galerkin coarse operators
 * P^T A P. Because a fine cell lies inside one coarse cell, P^T A P is
 * again a sum of 4x4 cell matrices, one per coarse cell:
 *   A_K = sum_{fine cells c in K} E_c^T A_c E_c,
 * E_c the 4x4 bilinear weights from K's corners to c's corners. So every
 * level is "cell matrices + 9-point stencils", rebuilt per mask in O(N).
 * Holes therefore coarsen exactly (no coefficient averaging).
 *
 * Cycle. Lexicographic Gauss-Seidel, forward before the coarse correction
 * and backward after it, so the V-cycle is a symmetric preconditioner;
 * on the coarsest level (at most 3 vertices along an axis) a fixed number
 * of symmetric sweeps. Each part's constants are the null space; the
 * right-hand side is orthogonal to them on every part (each facet's
 * targets sum to zero), and the preconditioned residual is projected to
 * zero mean per part, so CG works on the range.
 *
 * Vectors carry one padding entry on each side, and a zero row stands in
 * for the rows outside the grid, so the sweeps need no bounds tests. */
#include "sfg/dgp_phases.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LEVELS 24
#define COARSE_SWEEPS 12
#define PRE_SWEEPS 1

typedef struct {
  int nx, ny, nv;
  float *st;            /* 9 nv stencil, offsets (dx+1) + 3 (dy+1) (l >= 1) */
  double *cell;         /* 10 per cell (l >= 1): upper triangle of 4x4 */
  double *inv;          /* nv: 1 / diagonal, 0 on empty rows (l >= 1) */
  double *x, *b, *r;    /* padded vectors (x, b for l >= 1) */
  double *zrow;         /* nx + 2 zeros, padded */
} Level;

struct SrDgpMg {
  int w, h, nlev;
  Level lev[MAX_LEVELS];
  uint8_t *mp;          /* (w+2)(h+2) facet mask with a zero border */
  double *r, *z, *p, *q;        /* PCG vectors (padded) */
  double G[2][2][10];   /* E^T P E of a full fine cell, per position */
  const SrDgpParts *parts;
};

/* corner k of a cell: TL (0,0), TR (1,0), BL (0,1), BR (1,1) */
static const int cdx[4] = { 0, 1, 0, 1 }, cdy[4] = { 0, 0, 1, 1 };

static inline int
sym (int a, int b)
{
  static const int t[4][4] = {
    {0, 1, 2, 3}, {1, 4, 5, 6}, {2, 5, 7, 8}, {3, 6, 8, 9}
  };
  return t[a][b];
}

static double *
vec_new (size_t n)
{
  double *v = calloc (n + 2, sizeof (double));
  return v ? v + 1 : NULL;
}

static void
vec_free (double *v)
{
  if (v)
    free (v - 1);
}

/* Bilinear weights E[a][b][f][c] from corner c of a coarse cell to corner
 * f of its fine cell at position (a, b). */
static double Ew[2][2][4][4];

static void
init_weights (void)
{
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 2; b++)
      for (int f = 0; f < 4; f++) {
        double x = a + cdx[f], y = b + cdy[f];
        for (int c = 0; c < 4; c++)
          Ew[a][b][f][c] = (cdx[c] ? x / 2 : 1 - x / 2) *
              (cdy[c] ? y / 2 : 1 - y / 2);
      }
}

/* A_K += E^T A E for the fine cell at position (a, b) inside K. */
static void
galerkin_add (const double *A, int a, int b, double *K)
{
  double T[4][4], F[4][4];
  const double (*E)[4] = Ew[a][b];
  if (A[0] == 0.0 && A[4] == 0.0 && A[7] == 0.0 && A[9] == 0.0)
    return;                     /* an empty cell (PSD: zero diagonal) */
  for (int f = 0; f < 4; f++)
    for (int g = 0; g < 4; g++)
      F[f][g] = A[sym (f, g)];
  for (int f = 0; f < 4; f++)
    for (int c = 0; c < 4; c++)
      T[f][c] = F[f][0] * E[0][c] + F[f][1] * E[1][c] + F[f][2] * E[2][c] +
          F[f][3] * E[3][c];
  for (int c = 0; c < 4; c++)
    for (int d = c; d < 4; d++)
      K[sym (c, d)] += E[0][c] * T[0][d] + E[1][c] * T[1][d] +
          E[2][c] * T[2][d] + E[3][c] * T[3][d];
}

double
sr_dgp_mg_bytes (int w, int h)
{
  double nv = (double) (w + 1) * (h + 1);
  /* mask, 4 PCG vectors, level-0 residual; coarse levels (1/3 of nv):
   * stencil, cells, three vectors */
  return nv * (1 + 5 * 8) + nv / 3.0 * (36 + 80 / 1.0 + 24);
}

void
sr_dgp_mg_free (SrDgpMg * m)
{
  if (!m)
    return;
  for (int l = 0; l < m->nlev; l++) {
    Level *L = &m->lev[l];
    free (L->st);
    free (L->cell);
    free (L->inv);
    vec_free (L->x);
    vec_free (L->b);
    vec_free (L->r);
    vec_free (L->zrow);
  }
  free (m->mp);
  vec_free (m->r);
  vec_free (m->z);
  vec_free (m->p);
  vec_free (m->q);
  free (m);
}

SrDgpMg *
sr_dgp_mg_new (int w, int h, SrError * err)
{
  SrDgpMg *m = calloc (1, sizeof *m);
  int nx = w + 1, ny = h + 1, ok = 1;
  size_t nv = (size_t) nx * ny;
  static const double P[10] = { 0.75, -0.25, -0.25, -0.25, 0.75, -0.25,
    -0.25, 0.75, -0.25, 0.75
  };

  if (!m) {
    sr_error_set (err, SR_ERR_NOMEM, "out of memory");
    return NULL;
  }
  m->w = w;
  m->h = h;
  m->mp = calloc ((size_t) (w + 2) * (h + 2), 1);
  m->r = vec_new (nv);
  m->z = vec_new (nv);
  m->p = vec_new (nv);
  m->q = vec_new (nv);
  ok = m->mp && m->r && m->z && m->p && m->q;
  for (int l = 0; ok && l < MAX_LEVELS; l++) {
    Level *L = &m->lev[l];
    L->nx = nx;
    L->ny = ny;
    L->nv = nx * ny;
    L->zrow = vec_new (nx);
    L->r = vec_new (L->nv);
    if (l > 0) {
      L->st = malloc (sizeof (float) * 9 * L->nv);
      L->cell = malloc (sizeof (double) * 10 * (nx - 1) * (ny - 1));
      L->inv = malloc (sizeof (double) * L->nv);
      L->x = vec_new (L->nv);
      L->b = vec_new (L->nv);
      ok = L->st && L->cell && L->inv && L->x && L->b;
    }
    ok = ok && L->zrow && L->r;
    m->nlev = l + 1;
    if (nx <= 3 || ny <= 3)
      break;
    nx = (nx - 1 + 1) / 2 + 1;  /* ceil((nx-1)/2) coarse cells */
    ny = (ny - 1 + 1) / 2 + 1;
  }
  if (!ok) {
    sr_error_set (err, SR_ERR_NOMEM, "out of memory for the masked solver "
        "of a %dx%d field (%.0f MiB)", w, h, sr_dgp_mg_bytes (w, h) / 1048576.0);
    sr_dgp_mg_free (m);
    return NULL;
  }
  init_weights ();
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 2; b++) {
      memset (m->G[a][b], 0, sizeof m->G[a][b]);
      galerkin_add (P, a, b, m->G[a][b]);
    }
  return m;
}

void
sr_dgp_mg_touch (SrDgpMg * m)
{
  size_t nv = (size_t) (m->w + 1) * (m->h + 1);
  memset (m->mp, 0, (size_t) (m->w + 2) * (m->h + 2));
  memset (m->r, 0, sizeof (double) * nv);
  memset (m->z, 0, sizeof (double) * nv);
  memset (m->p, 0, sizeof (double) * nv);
  memset (m->q, 0, sizeof (double) * nv);
  for (int l = 0; l < m->nlev; l++) {
    Level *L = &m->lev[l];
    memset (L->r, 0, sizeof (double) * L->nv);
    if (l > 0) {
      memset (L->st, 0, sizeof (float) * 9 * L->nv);
      memset (L->cell, 0, sizeof (double) * 10 * (L->nx - 1) * (L->ny - 1));
      memset (L->inv, 0, sizeof (double) * L->nv);
      memset (L->x, 0, sizeof (double) * L->nv);
      memset (L->b, 0, sizeof (double) * L->nv);
    }
  }
}

/* ---- operators per mask ------------------------------------------------- */

static void
stencils_from_cells (Level * L)
{
  int nx = L->nx, cx = L->nx - 1, cy = L->ny - 1;
  memset (L->st, 0, sizeof (float) * 9 * L->nv);
  for (int j = 0; j < cy; j++)
    for (int i = 0; i < cx; i++) {
      const double *A = L->cell + 10 * ((size_t) j * cx + i);
      size_t v0 = (size_t) j * nx + i;
      for (int a = 0; a < 4; a++) {
        float *s = L->st + 9 * (v0 + cdx[a] + (size_t) cdy[a] * nx);
        for (int b = 0; b < 4; b++)
          s[(cdx[b] - cdx[a] + 1) + 3 * (cdy[b] - cdy[a] + 1)] +=
              (float) A[sym (a, b)];
      }
    }
  for (int v = 0; v < L->nv; v++) {
    float c = L->st[9 * v + 4];
    L->inv[v] = c > 0.0f ? 1.0 / c : 0.0;
  }
}

static void
build_levels (SrDgpMg * m)
{
  int w = m->w, h = m->h;
  const uint8_t *mask = m->parts->mask;

  for (int j = 0; j < h; j++)
    memcpy (m->mp + (size_t) (j + 1) * (w + 2) + 1, mask + (size_t) j * w, w);
  for (int l = 1; l < m->nlev; l++) {
    Level *C = &m->lev[l], *F = &m->lev[l - 1];
    int ccx = C->nx - 1, ccy = C->ny - 1, fcx = F->nx - 1, fcy = F->ny - 1;
    memset (C->cell, 0, sizeof (double) * 10 * ccx * ccy);
    for (int J = 0; J < ccy; J++)
      for (int I = 0; I < ccx; I++) {
        double *K = C->cell + 10 * ((size_t) J * ccx + I);
        for (int b = 0; b < 2; b++)
          for (int a = 0; a < 2; a++) {
            int fi = 2 * I + a, fj = 2 * J + b;
            if (fi >= fcx || fj >= fcy)
              continue;
            if (l == 1) {
              if (mask[(size_t) fj * w + fi])
                for (int k = 0; k < 10; k++)
                  K[k] += m->G[a][b][k];
            } else {
              galerkin_add (F->cell + 10 * ((size_t) fj * fcx + fi), a, b, K);
            }
          }
      }
    stencils_from_cells (C);
  }
}

/* ---- smoothing, residual, transfer -------------------------------------- */

/* Gauss-Seidel in four colours (the parities of i and j): no two vertices
 * of one colour are neighbours in the 9-point stencil, so each colour is
 * a vectorisable Jacobi step; colours 0..3 forward, 3..0 backward. */

/* 1 / (0.75 c) for c valid facets around a vertex, 0 for none */
static const double inv_diag[5] = { 0.0, 4.0 / 3, 2.0 / 3, 4.0 / 9, 1.0 / 3 };

/* One colour sweep on the finest level, matrix-free from the mask. */
static void
gs_fine_colour (SrDgpMg * m, const double *b, double *x, int pi, int pj)
{
  int w = m->w, nx = w + 1, ny = m->h + 1;
  const double *zr = m->lev[0].zrow;
  for (int j = pj; j < ny; j += 2) {
    double *cur = x + (size_t) j * nx;
    const double *up = j > 0 ? cur - nx : zr, *dn = j < ny - 1 ? cur + nx : zr;
    const double *bb = b + (size_t) j * nx;
    const uint8_t *mu = m->mp + (size_t) j * (w + 2),
        *md = m->mp + (size_t) (j + 1) * (w + 2);
    for (int i = pi; i < nx; i += 2) {
      int m0 = mu[i], m1 = mu[i + 1], m2 = md[i], m3 = md[i + 1];
      double s = (m0 + m1) * up[i] + (m2 + m3) * dn[i] +
          (m0 + m2) * cur[i - 1] + (m1 + m3) * cur[i + 1] + m0 * up[i - 1] +
          m1 * up[i + 1] + m2 * dn[i - 1] + m3 * dn[i + 1];
      cur[i] = (bb[i] + 0.25 * s) * inv_diag[m0 + m1 + m2 + m3];
    }
  }
}

/* r = b - L_valid x on the finest level, matrix-free from the mask. */
static void
residual_fine (SrDgpMg * m, const double *b, const double *x, double *r)
{
  int w = m->w, nx = w + 1, ny = m->h + 1;
  const double *zr = m->lev[0].zrow;
  for (int j = 0; j < ny; j++) {
    const double *cur = x + (size_t) j * nx;
    const double *up = j > 0 ? cur - nx : zr, *dn = j < ny - 1 ? cur + nx : zr;
    const double *bb = b + (size_t) j * nx;
    double *rr = r + (size_t) j * nx;
    const uint8_t *mu = m->mp + (size_t) j * (w + 2),
        *md = m->mp + (size_t) (j + 1) * (w + 2);
    for (int i = 0; i < nx; i++) {
      int m0 = mu[i], m1 = mu[i + 1], m2 = md[i], m3 = md[i + 1];
      double s = (m0 + m1) * up[i] + (m2 + m3) * dn[i] +
          (m0 + m2) * cur[i - 1] + (m1 + m3) * cur[i + 1] + m0 * up[i - 1] +
          m1 * up[i + 1] + m2 * dn[i - 1] + m3 * dn[i + 1];
      rr[i] = bb[i] + 0.25 * s - 0.75 * (m0 + m1 + m2 + m3) * cur[i];
    }
  }
}

/* y = L_valid x on the finest level; returns x.y. */
static double
apply_fine (SrDgpMg * m, const double *x, double *y)
{
  int w = m->w, nx = w + 1, ny = m->h + 1;
  const double *zr = m->lev[0].zrow;
  double xy = 0.0;
  for (int j = 0; j < ny; j++) {
    const double *cur = x + (size_t) j * nx;
    const double *up = j > 0 ? cur - nx : zr, *dn = j < ny - 1 ? cur + nx : zr;
    double *yy = y + (size_t) j * nx;
    const uint8_t *mu = m->mp + (size_t) j * (w + 2),
        *md = m->mp + (size_t) (j + 1) * (w + 2);
    for (int i = 0; i < nx; i++) {
      int m0 = mu[i], m1 = mu[i + 1], m2 = md[i], m3 = md[i + 1];
      double s = (m0 + m1) * up[i] + (m2 + m3) * dn[i] +
          (m0 + m2) * cur[i - 1] + (m1 + m3) * cur[i + 1] + m0 * up[i - 1] +
          m1 * up[i + 1] + m2 * dn[i - 1] + m3 * dn[i + 1];
      yy[i] = 0.75 * (m0 + m1 + m2 + m3) * cur[i] - 0.25 * s;
      xy += cur[i] * yy[i];
    }
  }
  return xy;
}

static void
gs_fine (SrDgpMg * m, const double *b, double *x, int backward)
{
  for (int k = 0; k < 4; k++) {
    int c = backward ? 3 - k : k;
    gs_fine_colour (m, b, x, c & 1, c >> 1);
  }
}

static inline double
stencil_off (const float *s, const double *up, const double *cur,
    const double *dn, int i)
{
  return s[0] * up[i - 1] + s[1] * up[i] + s[2] * up[i + 1] +
      s[3] * cur[i - 1] + s[5] * cur[i + 1] + s[6] * dn[i - 1] +
      s[7] * dn[i] + s[8] * dn[i + 1];
}

static void
gs_coarse (Level * L, int backward)
{
  int nx = L->nx, ny = L->ny;
  for (int k = 0; k < 4; k++) {
    int c = backward ? 3 - k : k, pi = c & 1, pj = c >> 1;
    for (int j = pj; j < ny; j += 2) {
      double *cur = L->x + (size_t) j * nx;
      const double *up = j > 0 ? cur - nx : L->zrow,
          *dn = j < ny - 1 ? cur + nx : L->zrow, *bb = L->b + (size_t) j * nx,
          *iv = L->inv + (size_t) j * nx;
      const float *srow = L->st + 9 * (size_t) j * nx;
      for (int i = pi; i < nx; i += 2)
        cur[i] = (bb[i] - stencil_off (srow + 9 * i, up, cur, dn, i)) * iv[i];
    }
  }
}

static void
residual_coarse (Level * L)
{
  int nx = L->nx, ny = L->ny;
  for (int j = 0; j < ny; j++) {
    const double *cur = L->x + (size_t) j * nx;
    const double *up = j > 0 ? cur - nx : L->zrow,
        *dn = j < ny - 1 ? cur + nx : L->zrow, *bb = L->b + (size_t) j * nx;
    const float *srow = L->st + 9 * (size_t) j * nx;
    double *rr = L->r + (size_t) j * nx;
    for (int i = 0; i < nx; i++) {
      const float *s = srow + 9 * i;
      rr[i] = bb[i] - stencil_off (s, up, cur, dn, i) - s[4] * cur[i];
    }
  }
}

/* bc = P^T rf */
static void
restrict_to (const Level * F, const double *rf, Level * C)
{
  int fnx = F->nx, fny = F->ny, cnx = C->nx;
  double *bc = C->b;
  memset (bc, 0, sizeof (double) * C->nv);
  for (int j = 0; j < fny; j++) {
    int J0 = j >> 1, J1 = (j + 1) >> 1;
    double wj = (j & 1) ? 0.5 : 1.0;
    const double *row = rf + (size_t) j * fnx;
    for (int i = 0; i < fnx; i++) {
      int I0 = i >> 1, I1 = (i + 1) >> 1;
      double wi = (i & 1) ? 0.5 : 1.0, v = row[i] * wi * wj;
      if (v == 0.0)
        continue;
      bc[(size_t) J0 * cnx + I0] += v;
      if (i & 1)
        bc[(size_t) J0 * cnx + I1] += v;
      if (j & 1) {
        bc[(size_t) J1 * cnx + I0] += v;
        if (i & 1)
          bc[(size_t) J1 * cnx + I1] += v;
      }
    }
  }
}

/* xf += P xc */
static void
prolong_add (const Level * C, Level * F, double *xf)
{
  int fnx = F->nx, fny = F->ny, cnx = C->nx;
  const double *xc = C->x;
  for (int j = 0; j < fny; j++) {
    const double *c0 = xc + (size_t) (j >> 1) * cnx,
        *c1 = xc + (size_t) ((j + 1) >> 1) * cnx;
    double *row = xf + (size_t) j * fnx;
    if (j & 1) {
      for (int i = 0; i < fnx; i++)
        row[i] += (i & 1) ?
            0.25 * (c0[i >> 1] + c0[(i + 1) >> 1] + c1[i >> 1] +
            c1[(i + 1) >> 1]) : 0.5 * (c0[i >> 1] + c1[i >> 1]);
    } else {
      for (int i = 0; i < fnx; i++)
        row[i] += (i & 1) ? 0.5 * (c0[i >> 1] + c0[(i + 1) >> 1]) :
            c0[i >> 1];
    }
  }
}

static void
vcycle_coarse (SrDgpMg * m, int l)
{
  Level *L = &m->lev[l];
  memset (L->x, 0, sizeof (double) * L->nv);
  if (l == m->nlev - 1) {
    for (int s = 0; s < COARSE_SWEEPS; s++) {
      gs_coarse (L, 0);
      gs_coarse (L, 1);
    }
    return;
  }
  for (int s = 0; s < PRE_SWEEPS; s++)
    gs_coarse (L, 0);
  residual_coarse (L);
  restrict_to (L, L->r, &m->lev[l + 1]);
  vcycle_coarse (m, l + 1);
  prolong_add (&m->lev[l + 1], L, L->x);
  for (int s = 0; s < PRE_SWEEPS; s++)
    gs_coarse (L, 1);
}

/* x = B b on the finest level (one V-cycle from zero). */
static void
precondition (SrDgpMg * m, const double *b, double *x)
{
  Level *L = &m->lev[0];
  size_t nv = L->nv;
  memset (x, 0, sizeof (double) * nv);
  if (m->nlev == 1) {
    for (int s = 0; s < COARSE_SWEEPS; s++) {
      gs_fine (m, b, x, 0);
      gs_fine (m, b, x, 1);
    }
    return;
  }
  for (int s = 0; s < PRE_SWEEPS; s++)
    gs_fine (m, b, x, 0);
  residual_fine (m, b, x, L->r);
  restrict_to (L, L->r, &m->lev[1]);
  vcycle_coarse (m, 1);
  prolong_add (&m->lev[1], L, x);
  for (int s = 0; s < PRE_SWEEPS; s++)
    gs_fine (m, b, x, 1);
}

static double
dot (const double *a, const double *b, size_t n)
{
  double s = 0.0;
  for (size_t i = 0; i < n; i++)
    s += a[i] * b[i];
  return s;
}

SrStatus
sr_dgp_mg_solve (SrDgpMg * m, const SrDgpParts * pt, const double *b,
    double *x, double tol, int max_iter, SrDgpStats * st, SrError * err)
{
  size_t nv = pt->nv;
  double *r = m->r, *z = m->z, *p = m->p, *q = m->q;
  double bn, rz, rn;
  int it = 0;

  m->parts = pt;
  build_levels (m);
  for (size_t v = 0; v < nv; v++)
    if (pt->comp[v] < 0 || !isfinite (x[v]))
      x[v] = 0.0;
  bn = sqrt (dot (b, b, nv));
  residual_fine (m, b, x, r);
  rn = sqrt (dot (r, r, nv));
  if (bn == 0.0) {
    memset (x, 0, sizeof (double) * nv);
    st->residual = 0.0;
    return SR_OK;
  }
  /* No projection inside the loop: r stays orthogonal to each part's
   * constants, so what B adds along them never reaches L p or r.z; the
   * output removes each part's mean. */
  if (rn <= tol * bn) {
    st->iterations = 0;
    st->residual = rn / bn;
    return SR_OK;               /* the warm start already solves it */
  }
  precondition (m, r, z);
  memcpy (p, z, sizeof (double) * nv);
  rz = dot (r, z, nv);
  while (rn > tol * bn && it < max_iter) {
    double pq, alpha, rz1;
    pq = apply_fine (m, p, q);
    if (!(pq > 0.0))
      break;
    alpha = rz / pq;
    rn = 0.0;
    for (size_t v = 0; v < nv; v++) {
      x[v] += alpha * p[v];
      r[v] -= alpha * q[v];
      rn += r[v] * r[v];
    }
    rn = sqrt (rn);
    it++;
    if (rn <= tol * bn)
      break;
    precondition (m, r, z);
    rz1 = dot (r, z, nv);
    if (!(rz1 > 0.0))
      break;
    for (size_t v = 0; v < nv; v++)
      p[v] = z[v] + (rz1 / rz) * p[v];
    rz = rz1;
  }
  st->iterations = it;
  st->residual = rn / bn;
  if (!isfinite (st->residual))
    return sr_error_set (err, SR_ERR_NUMERIC, "the masked solver of a %dx%d "
        "field diverged", m->w, m->h);
  return SR_OK;
}
