/* bench-sfg: per-frame cost of the surface-from-gradient solvers, side by
 * side in one run (docs/sfgblend.md quotes its output).
 *
 *   bench-sfg [--frames N] [--threads T] [--sizes WxH,WxH...] [--no-gemm]
 *
 * For each size: dgp on a full grid (DCT-I), the same system solved by
 * CHOLMOD per frame after a one-time factorisation (the baseline), the
 * masked path with a static 2% random mask, with 10 of its facets flipped
 * a frame, and with a 2% disc that moves one pixel a frame (the last two
 * by cholmod_updown), the GEMM route of the
 * same eigen-decomposition (four dgemm), fc and poisson. Median and p95 in
 * ms, and ratios to dgp. */
#include "sfg/dgp.h"
#include "sfg/baselines.h"

#include <cblas.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double
now_ms (void)
{
  struct timespec t;
  clock_gettime (CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static int
cmp_double (const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;
  return x < y ? -1 : x > y;
}

typedef struct {
  double median, p95;
} Stat;

static Stat
stat_of (double *t, int n)
{
  Stat s;
  qsort (t, n, sizeof (double), cmp_double);
  s.median = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  s.p95 = t[(int) ceil (0.95 * n) - 1 < 0 ? 0 : (int) ceil (0.95 * n) - 1];
  return s;
}

static unsigned long long rng_state = 88172645463325252ull;
static double
uniform (void)
{
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return (rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static void
field (int w, int h, float *gx, float *gy)
{
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      gx[j * w + i] = (float) (0.3 * sin (0.05 * i) + 0.1 * (uniform () - 0.5));
      gy[j * w + i] = (float) (0.2 * cos (0.07 * j) + 0.1 * (uniform () - 0.5));
    }
}

/* The GEMM route: z = V_y (F o (V_y B V_x)) V_x with the dense cosine
 * matrices V (symmetric) and F = N_y N_x / (1 - l_y l_x). */
typedef struct {
  int nx, ny;
  double *vx, *vy, *f, *t1, *t2, *b;
} Gemm;

static Gemm *
gemm_new (int w, int h)
{
  Gemm *g = calloc (1, sizeof *g);
  int nx = w + 1, ny = h + 1;
  g->nx = nx;
  g->ny = ny;
  g->vx = malloc (sizeof (double) * nx * nx);
  g->vy = malloc (sizeof (double) * ny * ny);
  g->f = malloc (sizeof (double) * nx * ny);
  g->t1 = malloc (sizeof (double) * nx * ny);
  g->t2 = malloc (sizeof (double) * nx * ny);
  g->b = malloc (sizeof (double) * nx * ny);
  for (int k = 0; k < nx; k++)
    for (int i = 0; i < nx; i++)
      g->vx[k * nx + i] = cos (M_PI * k * i / (nx - 1));
  for (int k = 0; k < ny; k++)
    for (int i = 0; i < ny; i++)
      g->vy[k * ny + i] = cos (M_PI * k * i / (ny - 1));
  for (int l = 0; l < ny; l++)
    for (int k = 0; k < nx; k++) {
      double lx = 0.5 * (1 + cos (M_PI * k / (nx - 1)));
      double ly = 0.5 * (1 + cos (M_PI * l / (ny - 1)));
      double nrx = (k == 0 || k == nx - 1) ? 0.5 / (nx - 1) : 1.0 / (nx - 1);
      double nry = (l == 0 || l == ny - 1) ? 0.5 / (ny - 1) : 1.0 / (ny - 1);
      g->f[l * nx + k] = (k == 0 && l == 0) ? 0 : nrx * nry / (1 - lx * ly);
    }
  return g;
}

static void
gemm_solve (Gemm * g, int w, int h, const float *gx, const float *gy, float *z)
{
  int nx = g->nx, ny = g->ny, n = nx * ny;
  double mean = 0;
  sr_dgp_rhs (w, h, gx, gy, g->b);
  /* B is ny x nx row-major */
  cblas_dgemm (CblasRowMajor, CblasNoTrans, CblasNoTrans, ny, nx, ny, 1.0,
      g->vy, ny, g->b, nx, 0.0, g->t1, nx);
  cblas_dgemm (CblasRowMajor, CblasNoTrans, CblasNoTrans, ny, nx, nx, 1.0,
      g->t1, nx, g->vx, nx, 0.0, g->t2, nx);
  for (int v = 0; v < n; v++)
    g->t2[v] *= g->f[v];
  cblas_dgemm (CblasRowMajor, CblasNoTrans, CblasNoTrans, ny, nx, ny, 1.0,
      g->vy, ny, g->t2, nx, 0.0, g->t1, nx);
  cblas_dgemm (CblasRowMajor, CblasNoTrans, CblasNoTrans, ny, nx, nx, 1.0,
      g->t1, nx, g->vx, nx, 0.0, g->t2, nx);
  for (int v = 0; v < n; v++)
    mean += g->t2[v];
  mean /= n;
  for (int v = 0; v < n; v++)
    z[v] = (float) (g->t2[v] - mean);
}

static void
gemm_free (Gemm * g)
{
  free (g->vx);
  free (g->vy);
  free (g->f);
  free (g->t1);
  free (g->t2);
  free (g->b);
  free (g);
}

static void
row (const char *name, Stat s, Stat ref)
{
  printf ("  %-34s median %8.2f ms   p95 %8.2f ms   x%.2f of dgp\n", name,
      s.median, s.p95, s.median / ref.median);
}

static double
max_diff (const float *a, const float *b, int n)
{
  double m = 0;
  for (int v = 0; v < n; v++)
    if (!isnan (a[v]) && !isnan (b[v]))
      m = fmax (m, fabs ((double) a[v] - b[v]));
  return m;
}

static void
bench_size (int w, int h, int frames, int threads, int do_gemm)
{
  int nf = w * h, nv = (w + 1) * (h + 1), slow = frames < 10 ? frames : 10;
  float *gx = malloc (sizeof (float) * nf), *gy = malloc (sizeof (float) * nf);
  float *gm = malloc (sizeof (float) * nf);
  float *z = malloc (sizeof (float) * nv), *z2 = malloc (sizeof (float) * nv);
  double *t = malloc (sizeof (double) * (frames + 1)), t0, t_an, t_fact;
  char err[256];
  Stat dgp, s;
  SrDgpPlan *p, *pc;
  SrDgpStats st;

  field (w, h, gx, gy);
  printf ("%dx%d (%d vertices), %d frames, FFTW threads %d\n", w, h, nv,
      frames, threads);

  t0 = now_ms ();
  p = sr_dgp_plan_new (w, h, SR_DGP_LAZY_CHOLMOD, threads, err, sizeof err);
  if (!p) {
    fprintf (stderr, "bench-sfg: %s\n", err);
    exit (1);
  }
  printf ("  plan dgp (FFTW_MEASURE DCT-I)      %8.1f ms, once per size\n",
      now_ms () - t0);
  sr_dgp_solve (p, gx, gy, 1.0, z);
  for (int k = 0; k < frames; k++) {
    t0 = now_ms ();
    sr_dgp_solve (p, gx, gy, 1.0, z);
    t[k] = now_ms () - t0;
  }
  dgp = stat_of (t, frames);
  row ("dgp full grid (DCT-I)", dgp, dgp);

  /* the baseline: the same system by CHOLMOD, one pinned vertex */
  t0 = now_ms ();
  pc = sr_dgp_plan_new (w, h, SR_DGP_FORCE_CHOLMOD | SR_DGP_FFTW_ESTIMATE, 1,
      err, sizeof err);
  t_an = now_ms () - t0;
  t0 = now_ms ();
  sr_dgp_solve (pc, gx, gy, 1.0, z2);
  t_fact = now_ms () - t0;
  for (int k = 0; k < slow; k++) {
    t0 = now_ms ();
    sr_dgp_solve (pc, gx, gy, 1.0, z2);
    t[k] = now_ms () - t0;
  }
  s = stat_of (t, slow);
  printf ("  CHOLMOD analyse %.0f ms, factorise + first solve %.0f ms "
      "(once)\n", t_an, t_fact);
  row ("CHOLMOD per-frame solve", s, dgp);
  printf ("  dgp vs CHOLMOD: %.2fx faster, max |diff| %.2g\n",
      s.median / dgp.median, max_diff (z, z2, nv));
  sr_dgp_plan_free (pc);

  /* masked, static 2% random facets: one factorisation, then solves */
  memcpy (gm, gx, sizeof (float) * nf);
  for (int f = 0; f < nf; f++)
    if (uniform () < 0.02)
      gm[f] = NAN;
  t0 = now_ms ();
  sr_dgp_solve (p, gm, gy, 1.0, z);
  printf ("  masked: analyse + factorise + solve %.0f ms (first frame)\n",
      now_ms () - t0);
  for (int k = 0; k < slow; k++) {
    t0 = now_ms ();
    sr_dgp_solve (p, gm, gy, 1.0, z);
    t[k] = now_ms () - t0;
  }
  row ("masked 2% random, static mask", stat_of (t, slow), dgp);

  /* the same mask with 10 facets flipped a frame: a mask that barely
   * changes */
  {
    int cols = 0, refs = 0;
    for (int k = 0; k < slow; k++) {
      for (int q = 0; q < 10; q++) {
        int f = (int) (uniform () * nf);
        gm[f] = isnan (gm[f]) ? gx[f] : NAN;
      }
      t0 = now_ms ();
      sr_dgp_solve (p, gm, gy, 1.0, z);
      t[k] = now_ms () - t0;
      sr_dgp_plan_get_stats (p, &st);
      cols += st.updown_columns;
      refs += st.refactorised;
    }
    row ("masked 2%, 10 facets flip a frame", stat_of (t, slow), dgp);
    printf ("    (%d updown columns a frame, %d of %d frames "
        "refactorised)\n", cols / slow, refs, slow);
  }

  /* masked, a 2% disc moving one pixel a frame: cholmod_updown */
  {
    double rad = sqrt (0.02 * nf / M_PI);
    int cols = 0, refs = 0;
    for (int k = -1; k < slow; k++) {
      memcpy (gm, gx, sizeof (float) * nf);
      for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
          double dx = i + 0.5 - (0.4 * w + k + 1), dy = j + 0.5 - 0.5 * h;
          if (dx * dx + dy * dy < rad * rad)
            gm[j * w + i] = NAN;
        }
      t0 = now_ms ();
      sr_dgp_solve (p, gm, gy, 1.0, z);
      if (k >= 0) {
        t[k] = now_ms () - t0;
        sr_dgp_plan_get_stats (p, &st);
        cols += st.updown_columns;
        refs += st.refactorised;
      }
    }
    s = stat_of (t, slow);
    row ("masked 2% disc moving 1 px/frame", s, dgp);
    printf ("    (%d updown columns a frame, %d of %d frames "
        "refactorised)\n", cols / slow, refs, slow);
  }
  sr_dgp_plan_free (p);

  if (do_gemm) {
    Gemm *g = gemm_new (w, h);
    gemm_solve (g, w, h, gx, gy, z2);
    for (int k = 0; k < slow; k++) {
      t0 = now_ms ();
      gemm_solve (g, w, h, gx, gy, z2);
      t[k] = now_ms () - t0;
    }
    row ("GEMM route (4 dgemm, OpenBLAS)", stat_of (t, slow), dgp);
    {
      SrDgpPlan *q = sr_dgp_plan_new (w, h, SR_DGP_LAZY_CHOLMOD, 1, err,
          sizeof err);
      sr_dgp_solve (q, gx, gy, 1.0, z);
      printf ("    (GEMM vs DCT max |diff| %.2g)\n", max_diff (z, z2, nv));
      sr_dgp_plan_free (q);
    }
    gemm_free (g);
  }

  {
    SrFcPlan *f = sr_fc_plan_new (w, h, 0, threads, err, sizeof err);
    SrPoissonPlan *q = sr_poisson_plan_new (w, h, 0, threads, err, sizeof err);
    sr_fc_solve (f, gx, gy, 1.0, z);
    for (int k = 0; k < frames; k++) {
      t0 = now_ms ();
      sr_fc_solve (f, gx, gy, 1.0, z);
      t[k] = now_ms () - t0;
    }
    row ("fc (Frankot-Chellappa)", stat_of (t, frames), dgp);
    sr_poisson_solve (q, gx, gy, 1.0, z);
    for (int k = 0; k < frames; k++) {
      t0 = now_ms ();
      sr_poisson_solve (q, gx, gy, 1.0, z);
      t[k] = now_ms () - t0;
    }
    row ("poisson (DCT-II, Neumann)", stat_of (t, frames), dgp);
    sr_fc_plan_free (f);
    sr_poisson_plan_free (q);
  }
  free (gx);
  free (gy);
  free (gm);
  free (z);
  free (z2);
  free (t);
}

int
main (int argc, char **argv)
{
  int frames = 30, threads = 1, do_gemm = 1;
  const char *sizes = "640x480,1280x720";
  char *copy, *tok, *save = NULL;

  for (int a = 1; a < argc; a++) {
    if (!strcmp (argv[a], "--frames") && a + 1 < argc)
      frames = atoi (argv[++a]);
    else if (!strcmp (argv[a], "--threads") && a + 1 < argc)
      threads = atoi (argv[++a]);
    else if (!strcmp (argv[a], "--sizes") && a + 1 < argc)
      sizes = argv[++a];
    else if (!strcmp (argv[a], "--no-gemm"))
      do_gemm = 0;
    else {
      fprintf (stderr, "usage: %s [--frames N] [--threads T] "
          "[--sizes WxH,...] [--no-gemm]\n", argv[0]);
      return 2;
    }
  }
  if (frames < 1 || threads < 1) {
    fprintf (stderr, "bench-sfg: --frames and --threads must be >= 1\n");
    return 2;
  }
  setvbuf (stdout, NULL, _IOLBF, 0);
  copy = strdup (sizes);
  for (tok = strtok_r (copy, ",", &save); tok; tok = strtok_r (NULL, ",", &save)) {
    int w, h;
    if (sscanf (tok, "%dx%d", &w, &h) != 2 || w < 1 || h < 1) {
      fprintf (stderr, "bench-sfg: size '%s' is not WxH\n", tok);
      return 2;
    }
    bench_size (w, h, frames, threads, do_gemm);
  }
  free (copy);
  return 0;
}
