/* test_rough_curvature.c: angle-deficit curvature (eq. 17) and cotangent
 * roughness (eqs. 18-19) against hand-derived meshes, planes, a sphere and
 * an independent per-triangle evaluation written here. */
#include <check.h>
#include "checkutil.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rough/curvature.h"
#include "rough/roughness.h"
#include "testutil.h"

/* Runs the code under test: z (w x h, tightly packed) -> K, R. */
static void
run (const float *z, int w, int h, double p, double *K, double *R)
{
  SrMeshWork *mw = sr_mesh_work_new (w, h);
  ck_assert_ptr_nonnull (mw);
  ck_assert_int_eq (sr_angle_deficit (mw, z, w, p, K), 0);
  ck_assert_int_eq (sr_cotan_roughness (mw, K, R), 0);
  sr_mesh_work_free (mw);
}

/* ------------------------------------------------- single raised vertex */

/* 7x7 flat grid (p = 1), vertex v = (3,3) raised by hv. By hand, with the
 * contract's triangulation (diagonals (x,y)-(x+1,y+1)):
 *   the six triangles at v have the angles, at v / at the two others,
 *     v,E,SE and v,SE,S and v,W,NW and v,NW,N:  al1 / pi/2, be
 *     v,S,W and v,N,E:                           al2 / ga, ga
 *   with cos al1 = sqrt((1+h^2)/(2+h^2)), cos be = 1/sqrt(2+h^2),
 *        cos al2 = h^2/(1+h^2),          cos ga = 1/sqrt(2(1+h^2)).
 *   K_v = 2pi - 4 al1 - 2 al2; the four neighbours E,S,W,N lose pi/4 and
 *   gain ga: K4 = ga - pi/4; SE and NW lose 2 (pi/4) and gain 2 be:
 *   Kd = 2 be - pi/2; every other vertex 0.
 * Weights: flat interior horizontal/vertical edges 1, flat diagonals 0;
 *   v-E,S,W,N: (cot be + cot ga)/2; v-SE, v-NW: 0 (two right angles);
 *   E-SE, SE-S, W-NW, NW-N: (cot al1 + 1)/2; S-W, N-E: cot al2 / 2. */
#define HW 7
typedef struct {
  double hv, al1, al2, be, ga, K4, Kd, Kv, wA, wB, wC;
} Raised;

static void
raised_init (Raised * r, double hv)
{
  double h2 = hv * hv;
  r->hv = hv;
  r->al1 = acos (sqrt ((1 + h2) / (2 + h2)));
  r->al2 = acos (h2 / (1 + h2));
  r->be = acos (1 / sqrt (2 + h2));
  r->ga = acos (1 / sqrt (2 * (1 + h2)));
  r->Kv = 2 * M_PI - 4 * r->al1 - 2 * r->al2;
  r->K4 = r->ga - M_PI / 4;
  r->Kd = 2 * r->be - M_PI / 2;
  r->wA = (1 / tan (r->be) + 1 / tan (r->ga)) / 2;
  r->wB = (1 / tan (r->al1) + 1) / 2;
  r->wC = 1 / tan (r->al2) / 2;
}

static double
raised_K (const Raised * r, int x, int y)
{
  int dx = x - 3, dy = y - 3;
  if (!dx && !dy)
    return r->Kv;
  if (abs (dx) + abs (dy) == 1)
    return r->K4;
  if ((dx == 1 && dy == 1) || (dx == -1 && dy == -1))
    return r->Kd;
  return 0.0;
}

/* Weight of the edge between grid neighbours a and b (hand table). */
static double
raised_w (const Raised * r, int ax, int ay, int bx, int by)
{
  int v0 = (ax == 3 && ay == 3), v1 = (bx == 3 && by == 3);
  int diag = (ax != bx && ay != by);
  if (v0 || v1) {
    int ox = v0 ? bx - 3 : ax - 3, oy = v0 ? by - 3 : ay - 3;
    return (ox && oy) ? 0.0 : r->wA;
  }
  /* first-ring pairs, by offsets from v */
  {
    int a1 = abs (ax - 3) <= 1 && abs (ay - 3) <= 1 && !(ax - 3 == 1 && ay - 3 == -1)
        && !(ax - 3 == -1 && ay - 3 == 1);
    int b1 = abs (bx - 3) <= 1 && abs (by - 3) <= 1 && !(bx - 3 == 1 && by - 3 == -1)
        && !(bx - 3 == -1 && by - 3 == 1);
    if (a1 && b1) {
      /* S-W and N-E are diagonals; the others are ring sides */
      if (diag)
        return r->wC;
      return r->wB;
    }
  }
  return diag ? 0.0 : 1.0;
}

START_TEST (test_raised_vertex)
{
  const double hs[] = { 0.5, 1.0, 0.1, -0.7 };
  for (size_t t = 0; t < sizeof hs / sizeof hs[0]; t++) {
    Raised r;
    float z[HW * HW];
    double K[HW * HW], R[HW * HW];
    static const int nb[6][2] = { {1, 0}, {1, 1}, {0, 1}, {-1, 0}, {-1, -1},
    {0, -1}
    };
    raised_init (&r, hs[t]);
    for (int i = 0; i < HW * HW; i++)
      z[i] = 0.0f;
    z[3 * HW + 3] = (float) hs[t];
    /* the float height is what the mesh sees */
    raised_init (&r, (double) z[3 * HW + 3]);
    run (z, HW, HW, 1.0, K, R);
    for (int y = 0; y < HW; y++)
      for (int x = 0; x < HW; x++) {
        double ek = fabs (raised_K (&r, x, y)), s = 0.0;
        ck_assert_msg (fabs (K[y * HW + x] - ek) < 1e-12,
            "h=%g K(%d,%d)=%.15g expected %.15g", hs[t], x, y, K[y * HW + x], ek);
        for (int k = 0; k < 6; k++) {
          int jx = x + nb[k][0], jy = y + nb[k][1];
          if (jx < 0 || jy < 0 || jx >= HW || jy >= HW)
            continue;
          /* the signed deficits have one sign here, so |K| differences
           * are the hand values' differences */
          s += raised_w (&r, x, y, jx, jy) * (fabs (raised_K (&r, x, y)) -
              fabs (raised_K (&r, jx, jy)));
        }
        ck_assert_msg (fabs (R[y * HW + x] - fabs (s)) < 1e-12,
            "h=%g R(%d,%d)=%.15g expected %.15g", hs[t], x, y, R[y * HW + x],
            fabs (s));
      }
    /* two closed forms on top of the table */
    ck_assert (fabs (R[3 * HW + 5] - fabs (r.K4)) < 1e-12);    /* E of E */
    ck_assert (fabs (R[3 * HW + 3] - fabs (4 * r.wA * (fabs (r.Kv) -
                    fabs (r.K4)))) < 1e-12);
  }
}
END_TEST

/* ------------------------------------------------------------- planes */

START_TEST (test_planes_zero)
{
  /* level and tilted planes along x or y: every fan is planar and the
   * corners keep their right angle, so K = R = 0 everywhere */
  const double tilt[][3] = { {0, 0, 2.5}, {0.375, 0, 1}, {0, -1.625, 0}, {4, 0, -3} };
  const int w = 23, h = 17;
  float *z = malloc (sizeof (float) * w * h);
  double *K = malloc (sizeof (double) * w * h), *R = malloc (sizeof (double) * w * h);
  for (size_t t = 0; t < sizeof tilt / sizeof tilt[0]; t++) {
    for (double p = 0.5; p < 3; p *= 2.5) {
      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          z[y * w + x] = (float) (tilt[t][0] * x * p + tilt[t][1] * y * p + tilt[t][2]);
      run (z, w, h, p, K, R);
      for (int i = 0; i < w * h; i++) {
        ck_assert_msg (fabs (K[i]) < 1e-9, "plane %zu K[%d]=%g", t, i, K[i]);
        ck_assert_msg (fabs (R[i]) < 1e-8, "plane %zu R[%d]=%g", t, i, R[i]);
      }
    }
  }
  free (z);
  free (K);
  free (R);
}
END_TEST

/* A plane tilted both ways: the contract's corner value pi/2 differs from
 * the corner angle in 3D, acos(ab / sqrt((1+a^2)(1+b^2))) at all four
 * corners; everything else is 0. With holes (NaN vertices) inside, the
 * vertices around them count as flat: K stays 0. */
START_TEST (test_tilted_plane_holes)
{
  const int w = 31, h = 26;
  /* dyadic numbers: the float heights lie exactly on the plane */
  const double a = 0.625, b = -0.4375, p = 0.75;
  float *z = malloc (sizeof (float) * w * h);
  double *K = malloc (sizeof (double) * w * h), *R = malloc (sizeof (double) * w * h);
  double kc = fabs (M_PI / 2 - acos (a * b / sqrt ((1 + a * a) * (1 + b * b))));
  SrTestRng rng;
  sr_test_rng_seed (&rng, 5);
  for (int pass = 0; pass < 2; pass++) {
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++)
        z[y * w + x] = (float) (a * x * p + b * y * p + 0.25);
    if (pass == 1) {
      /* single holes, a block, a hole on the border row and column */
      for (int k = 0; k < 25; k++) {
        int x = 3 + (int) (sr_test_rng_uniform (&rng) * (w - 6));
        int y = 3 + (int) (sr_test_rng_uniform (&rng) * (h - 6));
        z[y * w + x] = NAN;
      }
      for (int y = 10; y < 14; y++)
        for (int x = 12; x < 17; x++)
          z[y * w + x] = NAN;
      z[0 * w + 9] = NAN;
      z[15 * w + 0] = NAN;
      z[(h - 1) * w + 20] = NAN;
    }
    run (z, w, h, p, K, R);
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++) {
        int i = y * w + x;
        int corner = (x == 0 || x == w - 1) && (y == 0 || y == h - 1);
        int near_corner = (x <= 1 || x >= w - 2) && (y <= 1 || y >= h - 2);
        if (isnan (z[i])) {
          ck_assert (isnan (K[i]) && isnan (R[i]));
          continue;
        }
        if (corner)
          ck_assert_msg (fabs (K[i] - kc) < 1e-10, "corner K %g vs %g", K[i], kc);
        else
          ck_assert_msg (fabs (K[i]) < 1e-10, "pass %d K(%d,%d)=%g", pass, x,
              y, K[i]);
        if (!near_corner)
          ck_assert_msg (fabs (R[i]) < 1e-9, "pass %d R(%d,%d)=%g", pass, x,
              y, R[i]);
      }
  }
  free (z);
  free (K);
  free (R);
}
END_TEST

/* ------------------------------------------------------------- sphere */

/* The deficits of the inner vertices add up to the integral of the
 * Gaussian curvature 1/r^2 over what they stand for: the spherical patch
 * above the square of their dual cells, area / r^2 (Gauss-Bonnet). The
 * area is integrated here numerically (midpoint rule, fine grid). */
static double
patch_area (double r, double a)
{
  const int n = 1500;
  double hh = 2 * a / n, s = 0.0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double x = -a + (i + 0.5) * hh, y = -a + (j + 0.5) * hh;
      s += r / sqrt (r * r - x * x - y * y);
    }
  return s * hh * hh;
}

START_TEST (test_sphere_cap)
{
  const double r = 10.0, L = 6.0;
  double prev_err = 1e9;
  const int ns[] = { 24, 48, 96 };
  for (int t = 0; t < 3; t++) {
    int n = ns[t], w = n + 1;
    double p = 2 * L / n, sum = 0.0, expect, err;
    float *z = malloc (sizeof (float) * w * w);
    double *K = malloc (sizeof (double) * w * w), *R = malloc (sizeof (double) * w * w);
    /* z kept near zero so float rounding stays small next to the deficits */
    for (int y = 0; y < w; y++)
      for (int x = 0; x < w; x++) {
        double X = -L + x * p, Y = -L + y * p;
        z[y * w + x] = (float) (sqrt (r * r - X * X - Y * Y) - r);
      }
    run (z, w, w, p, K, R);
    for (int y = 1; y < w - 1; y++)
      for (int x = 1; x < w - 1; x++)
        sum += K[y * w + x];
    expect = patch_area (r, L - p / 2) / (r * r);
    err = fabs (sum - expect) / expect;
    ck_assert_msg (err < (t == 2 ? 2e-3 : 2e-2), "n=%d deficit %g vs %g (%g)",
        n, sum, expect, err);
    ck_assert_msg (err < prev_err || err < 1e-4, "no convergence at n=%d", n);
    prev_err = err;
    free (z);
    free (K);
    free (R);
  }
}
END_TEST

/* ---------------------------------------- independent direct evaluation */

/* Straight from the contract: per triangle, the three angles by acos of
 * normalised dot products and their cotangents by cos/sin, added to the
 * vertices and to a per-edge map; then the deficits and the Laplacian by
 * a loop over each vertex's neighbours. */
typedef struct {
  int w, h;
  double *sum, *cnt, *wt;       /* wt: 6 slots a vertex, by neighbour */
} Direct;

static const int dnb[6][2] = { {1, 0}, {1, 1}, {0, 1}, {-1, 0}, {-1, -1}, {0, -1} };

static int
nb_slot (int dx, int dy)
{
  for (int k = 0; k < 6; k++)
    if (dnb[k][0] == dx && dnb[k][1] == dy)
      return k;
  return -1;
}

static void
add_edge (Direct * d, int ax, int ay, int bx, int by, double c)
{
  d->wt[(ay * d->w + ax) * 6 + nb_slot (bx - ax, by - ay)] += c / 2;
  d->wt[(by * d->w + bx) * 6 + nb_slot (ax - bx, ay - by)] += c / 2;
}

static void
direct_eval (const float *z, int w, int h, double p, double *K, double *R)
{
  Direct d = { w, h, calloc (w * h, sizeof (double)),
    calloc (w * h, sizeof (double)), calloc (w * h * 6, sizeof (double))
  };
  for (int y = 0; y + 1 < h; y++)
    for (int x = 0; x + 1 < w; x++) {
      int tx[2][3] = { {x, x + 1, x + 1}, {x, x + 1, x} };
      int ty[2][3] = { {y, y, y + 1}, {y, y + 1, y + 1} };
      for (int t = 0; t < 2; t++) {
        double P[3][3];
        int ok = 1;
        for (int k = 0; k < 3; k++) {
          P[k][0] = tx[t][k] * p;
          P[k][1] = ty[t][k] * p;
          P[k][2] = z[ty[t][k] * w + tx[t][k]];
          ok = ok && !isnan (P[k][2]);
        }
        if (!ok)
          continue;
        for (int k = 0; k < 3; k++) {
          const double *o = P[k], *a = P[(k + 1) % 3], *b = P[(k + 2) % 3];
          double u[3], v[3], uu = 0, vv = 0, uv = 0;
          for (int c = 0; c < 3; c++) {
            u[c] = a[c] - o[c];
            v[c] = b[c] - o[c];
            uu += u[c] * u[c];
            vv += v[c] * v[c];
            uv += u[c] * v[c];
          }
          double ang = acos (uv / sqrt (uu * vv));
          d.sum[ty[t][k] * w + tx[t][k]] += ang;
          d.cnt[ty[t][k] * w + tx[t][k]] += 1;
          add_edge (&d, tx[t][(k + 1) % 3], ty[t][(k + 1) % 3],
              tx[t][(k + 2) % 3], ty[t][(k + 2) % 3], cos (ang) / sin (ang));
        }
      }
    }
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      int bx = x == 0 || x == w - 1, by = y == 0 || y == h - 1;
      double flat = (bx && by) ? M_PI / 2 : (bx || by) ? M_PI : 2 * M_PI;
      K[y * w + x] = d.cnt[y * w + x] > 0 ? fabs (flat - d.sum[y * w + x]) : NAN;
    }
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      double s = 0;
      int i = y * w + x;
      if (isnan (K[i])) {
        R[i] = NAN;
        continue;
      }
      for (int k = 0; k < 6; k++) {
        int jx = x + dnb[k][0], jy = y + dnb[k][1];
        if (jx < 0 || jy < 0 || jx >= w || jy >= h || d.wt[i * 6 + k] == 0)
          continue;
        s += d.wt[i * 6 + k] * (K[i] - K[jy * w + jx]);
      }
      R[i] = fabs (s);
    }
  free (d.sum);
  free (d.cnt);
  free (d.wt);
}

static double
max_abs (const double *v, size_t n)
{
  double m = 0;
  for (size_t i = 0; i < n; i++)
    if (!isnan (v[i]) && fabs (v[i]) > m)
      m = fabs (v[i]);
  return m;
}

/* n heights z and two evaluations of K and R on them: the code's (K, R)
 * and the test's direct one or a second run (K2, R2). */
typedef struct {
  float *z;
  double *K, *R, *K2, *R2;
} Fields;

static void
fields_new (Fields * f, size_t n)
{
  f->z = malloc (n * sizeof (float));
  f->K = malloc (n * sizeof (double));
  f->R = malloc (n * sizeof (double));
  f->K2 = malloc (n * sizeof (double));
  f->R2 = malloc (n * sizeof (double));
}

static void
fields_free (Fields * f)
{
  free (f->z);
  free (f->K);
  free (f->R);
  free (f->K2);
  free (f->R2);
}

START_TEST (test_random_vs_direct)
{
  const int sizes[][2] = { {64, 48}, {33, 71}, {2, 2}, {2, 9}, {120, 3},
  {200, 150}
  };
  const double amps[] = { 0.02, 0.5, 3.0 };
  SrTestRng rng;
  sr_test_rng_seed (&rng, 1234);
  for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
    for (size_t a = 0; a < 3; a++) {
      int w = sizes[s][0], h = sizes[s][1];
      size_t n = (size_t) w * h;
      double p = 0.2 + sr_test_rng_uniform (&rng) * 2;
      Fields f;
      /* smooth part plus noise: a field the code has never seen */
      double fx = sr_test_rng_uniform (&rng) * 0.3, fy = sr_test_rng_uniform (&rng) * 0.3;
      fields_new (&f, n);
      for (size_t i = 0; i < n; i++) {
        int x = i % w, y = i / w;
        f.z[i] = (float) (amps[a] * (sin (fx * x + 0.3) * cos (fy * y) +
                0.3 * sr_test_rng_gauss (&rng)));
      }
      run (f.z, w, h, p, f.K, f.R);
      direct_eval (f.z, w, h, p, f.K2, f.R2);
      double mk = max_abs (f.K2, n), mr = max_abs (f.R2, n);
      double ek = sr_test_max_abs_diff_d (f.K, f.K2, n);
      double er = sr_test_max_abs_diff_d (f.R, f.R2, n);
      ck_assert_msg (ek <= 1e-3 * mk + 1e-12, "%dx%d amp %g: K diff %g of max %g",
          w, h, amps[a], ek, mk);
      ck_assert_msg (er <= 1e-3 * mr + 1e-12, "%dx%d amp %g: R diff %g of max %g",
          w, h, amps[a], er, mr);
      /* the double evaluation agrees far better than the criterion */
      ck_assert_msg (ek <= 1e-9 * (mk + 1), "K diff %g", ek);
      fields_free (&f);
    }
}
END_TEST

/* Random fields with NaN vertices: away from the holes (vertex and all its
 * neighbours with a complete fan) K and R match the direct evaluation; NaN
 * vertices are NaN. */
START_TEST (test_random_nan_vs_direct)
{
  const int w = 90, h = 70;
  size_t n = (size_t) w * h;
  SrTestRng rng;
  Fields f;
  char *full = malloc (n);
  fields_new (&f, n);
  sr_test_rng_seed (&rng, 77);
  for (size_t i = 0; i < n; i++)
    f.z[i] = (float) sr_test_rng_gauss (&rng);
  for (int k = 0; k < 150; k++)
    f.z[(size_t) (sr_test_rng_uniform (&rng) * n)] = NAN;
  run (f.z, w, h, 1.3, f.K, f.R);
  direct_eval (f.z, w, h, 1.3, f.K2, f.R2);
  /* a vertex whose 3x3 block has no NaN has a complete fan */
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      int ok = 1;
      for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
          int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < w && yy < h && isnan (f.z[yy * w + xx]))
            ok = 0;
        }
      full[y * w + x] = ok;
    }
  double mk = max_abs (f.K2, n), mr = max_abs (f.R2, n);
  int checked = 0;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      int i = y * w + x, all = full[i];
      if (isnan (f.z[i])) {
        ck_assert (isnan (f.K[i]) && isnan (f.R[i]));
        continue;
      }
      if (full[i])
        ck_assert_msg (fabs (f.K[i] - f.K2[i]) <= 1e-3 * mk, "K(%d,%d)", x, y);
      for (int k = 0; k < 6 && all; k++) {
        int jx = x + dnb[k][0], jy = y + dnb[k][1];
        if (jx >= 0 && jy >= 0 && jx < w && jy < h && !full[jy * w + jx])
          all = 0;
      }
      if (all) {
        ck_assert_msg (fabs (f.R[i] - f.R2[i]) <= 1e-3 * mr, "R(%d,%d)", x, y);
        checked++;
      }
    }
  ck_assert_int_gt (checked, (int) n / 2);
  fields_free (&f);
  free (full);
}
END_TEST

/* Scale: (x p, y p, z) and (x sp, y sp, s z) are similar meshes, so K and
 * R (angles, cotangents) do not change. */
START_TEST (test_scale_invariance)
{
  const int w = 40, h = 30;
  size_t n = (size_t) w * h;
  SrTestRng rng;
  Fields f;
  float *zs = malloc (n * sizeof (float));
  fields_new (&f, n);
  sr_test_rng_seed (&rng, 9);
  for (size_t i = 0; i < n; i++) {
    f.z[i] = (float) sr_test_rng_gauss (&rng);
    zs[i] = f.z[i] * 0.015625f;   /* exact power of two */
  }
  run (f.z, w, h, 1.0, f.K, f.R);
  run (zs, w, h, 0.015625, f.K2, f.R2);
  ck_assert (sr_test_max_abs_diff_d (f.K, f.K2, n) < 1e-12);
  ck_assert (sr_test_max_abs_diff_d (f.R, f.R2, n) < 1e-11);
  fields_free (&f);
  free (zs);
}
END_TEST

START_TEST (test_degenerate_sizes)
{
  float z[7] = { 0, 1, 2, 3, 4, 5, 6 };
  double K[7], R[7];
  /* a single row or column has no triangles: all NaN, no crash */
  run (z, 7, 1, 1.0, K, R);
  for (int i = 0; i < 7; i++)
    ck_assert (isnan (K[i]) && isnan (R[i]));
  run (z, 1, 7, 1.0, K, R);
  run (z, 1, 1, 1.0, K, R);
  ck_assert (isnan (K[0]));
  ck_assert_ptr_null (sr_mesh_work_new (0, 5));
  {
    SrMeshWork *mw = sr_mesh_work_new (3, 2);
    ck_assert_int_eq (sr_angle_deficit (mw, z, 3, 0.0, K), -1);
    ck_assert_int_eq (sr_angle_deficit (mw, z, 3, NAN, K), -1);
    ck_assert_int_eq (sr_angle_deficit (mw, z, 2, 1.0, K), -1);
    sr_mesh_work_free (mw);
  }
}
END_TEST

SR_CHECK_MAIN ("rough_curvature", "core", 120, test_raised_vertex,
    test_planes_zero, test_tilted_plane_holes, test_sphere_cap,
    test_random_vs_direct, test_random_nan_vs_direct, test_scale_invariance,
    test_degenerate_sizes)
