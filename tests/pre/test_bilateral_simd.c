/* test_bilateral_simd.c: sr_bilateral_simd_f32 against a direct evaluation
 * of eqs. (5)-(6) written here (double sums, reflect-101 index arithmetic
 * in this file), on every code path the CPU offers. cv::bilateralFilter
 * on the same frames is printed for information. */
#include "pre/bilateral_simd.h"
#include "common/cvglue.h"
#include "testutil.h"

#include <check.h>
#include "checkutil.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TOL 1e-5                /* the task's bound */
#define AIM 1e-6                /* what frames in [0, 1] must meet */

static const char *const isas[] = { "generic", "avx2", "avx512f" };

static int
refl (int i, int n)
{
  /* Walk back and forth until inside: ... 2 1 | 0 1 .. n-1 | n-2 ... */
  if (n == 1)
    return 0;
  while (i < 0 || i >= n) {
    if (i < 0)
      i = -i;
    if (i >= n)
      i = 2 * (n - 1) - i;
  }
  return i;
}

/* J(p) = sum_q G_s G_r I(q) / sum_q G_s G_r over dx^2 + dy^2 <= r^2. */
static void
reference (const float *src, double *out, int w, int h, int r, double ss,
    double sr)
{
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      double num = 0, den = 0, ip = src[y * w + x];
      for (int dy = -r; dy <= r; dy++)
        for (int dx = -r; dx <= r; dx++) {
          double iq, g;
          if (dx * dx + dy * dy > r * r)
            continue;
          iq = src[refl (y + dy, h) * w + refl (x + dx, w)];
          g = exp (-(dx * dx + dy * dy) / (2 * ss * ss))
              * exp (-(iq - ip) * (iq - ip) / (2 * sr * sr));
          num += g * iq;
          den += g;
        }
      out[y * w + x] = num / den;
    }
}

enum { RANDOM, RAMP, STEP, CONSTANT, TEXTURE };

static float *
make_frame (int kind, int w, int h, uint64_t seed)
{
  float *f = malloc (sizeof (float) * w * h);
  SrTestRng rng;
  sr_test_rng_seed (&rng, seed);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      double v;
      switch (kind) {
        case RANDOM:
          v = sr_test_rng_uniform (&rng);
          break;
        case RAMP:
          v = (x + 0.5 * y) / (w + 0.5 * h);
          break;
        case STEP:
          v = x < w / 2 ? 0.2 : 0.8;
          break;
        case CONSTANT:
          v = 0.37;
          break;
        default:               /* skin-like: ridges plus noise */
          v = 0.5 + 0.3 * sin (0.21 * x + 0.07 * y) * cos (0.13 * y)
              + 0.05 * sr_test_rng_gauss (&rng);
      }
      f[y * w + x] = (float) v;
    }
  return f;
}

/* Runs every available path on one frame; returns the largest error. */
static double
check_frame (const float *src, int w, int h, int r, double ss, double sr,
    double tol, const char *what)
{
  size_t n = (size_t) w * h;
  double *ref = malloc (sizeof (double) * n);
  float *out = malloc (sizeof (float) * n);
  double worst = 0;
  int ran = 0;
  reference (src, ref, w, h, r, ss, sr);
  for (int i = 0; i < 3; i++) {
    double e = 0;
    if (sr_bilateral_simd_set_isa (isas[i]) != 0)
      continue;
    ran++;
    ck_assert_int_eq (sr_bilateral_simd_f32 (src, out, w, h, r, ss, sr), 0);
    for (size_t k = 0; k < n; k++) {
      double d = fabs ((double) out[k] - ref[k]);
      if (!(d <= e))
        e = isnan (d) ? INFINITY : d;
    }
    ck_assert_msg (e <= tol, "%s %dx%d r=%d ss=%g sr=%g path %s: max error "
        "%.3g > %.3g", what, w, h, r, ss, sr, isas[i], e, tol);
    worst = e > worst ? e : worst;
  }
  sr_bilateral_simd_set_isa (NULL);
  ck_assert_int_ge (ran, 1);
  free (ref);
  free (out);
  return worst;
}

START_TEST (test_tiny_sizes)
{
  static const int sz[][2] = { {1, 1}, {2, 3}, {1, 7}, {7, 1}, {3, 2} };
  double worst = 0;
  for (size_t s = 0; s < sizeof sz / sizeof sz[0]; s++)
    for (int r = 0; r <= 7; r++)
      for (int kind = RANDOM; kind <= TEXTURE; kind++) {
        float *f = make_frame (kind, sz[s][0], sz[s][1], 11 + s * 8 + r);
        double e = check_frame (f, sz[s][0], sz[s][1], r, 2.0, 0.15, AIM,
            "tiny");
        worst = e > worst ? e : worst;
        free (f);
      }
  /* windows many times the frame: reflection wraps over and over */
  for (size_t s = 0; s < sizeof sz / sizeof sz[0]; s++)
    for (int r = 13; r <= 20; r += 7) {
      float *f = make_frame (TEXTURE, sz[s][0], sz[s][1], 5 + s);
      double e = check_frame (f, sz[s][0], sz[s][1], r, 6.0, 0.3, AIM,
          "tiny, large radius");
      worst = e > worst ? e : worst;
      free (f);
    }
  printf ("tiny sizes, radii 0..7, 13, 20: max error %.3g\n", worst);
}
END_TEST

START_TEST (test_radii_sigmas)
{
  static const double sig[][2] = { {2.0, 0.15}, {1.0, 0.05}, {5.0, 1.0},
  {0.5, 0.01}, {3.0, 0.3}
  };
  double worst = 0;
  float *f = make_frame (TEXTURE, 97, 61, 5);
  for (int r = 0; r <= 7; r++)
    for (size_t s = 0; s < sizeof sig / sizeof sig[0]; s++) {
      double e = check_frame (f, 97, 61, r, sig[s][0], sig[s][1], AIM,
          "texture");
      worst = e > worst ? e : worst;
    }
  free (f);
  printf ("97x61, radii 0..7, 5 sigma pairs: max error %.3g\n", worst);
}
END_TEST

START_TEST (test_kinds_385x289)
{
  static const char *const names[] = { "random", "ramp", "step", "constant",
    "texture"
  };
  for (int kind = RANDOM; kind <= TEXTURE; kind++) {
    float *f = make_frame (kind, 385, 289, 77);
    double e = check_frame (f, 385, 289, 5, 2.0, 0.15, AIM, names[kind]);
    printf ("385x289 %s r=5: max error %.3g\n", names[kind], e);
    free (f);
  }
  {
    /* radii 1..7 on the odd size, random (the hardest case for sums) */
    float *f = make_frame (RANDOM, 385, 289, 78);
    for (int r = 1; r <= 7; r += 2)
      check_frame (f, 385, 289, r, 2.0, 0.15, AIM, "random");
    free (f);
  }
}
END_TEST

START_TEST (test_640x480_and_opencv)
{
  const int w = 640, h = 480;
  size_t n = (size_t) w * h;
  for (int kind = RANDOM; kind <= TEXTURE; kind += TEXTURE - RANDOM) {
    float *f = make_frame (kind, w, h, 99);
    double *ref = malloc (sizeof (double) * n);
    float *cv = malloc (sizeof (float) * n);
    double ecv = 0, e;
    e = check_frame (f, w, h, 5, 2.0, 0.15, AIM, "640x480");
    reference (f, ref, w, h, 5, 2.0, 0.15);
    ck_assert_int_eq (sr_cv_bilateral_f32 (f, sizeof (float) * w, cv,
            sizeof (float) * w, w, h, 5, 0.15, 2.0), 0);
    for (size_t k = 0; k < n; k++)
      ecv = fmax (ecv, fabs (cv[k] - ref[k]));
    printf ("640x480 %s r=5: simd max error %.3g, cv::bilateralFilter "
        "%.3g (information)\n", kind == RANDOM ? "random" : "texture", e, ecv);
    free (f);
    free (ref);
    free (cv);
  }
}
END_TEST

START_TEST (test_constant_exact)
{
  /* A constant frame is a fixed point: I + 0 / W must be I exactly. */
  float *f = make_frame (CONSTANT, 45, 33, 1), *o = malloc (sizeof (float)
      * 45 * 33);
  for (int i = 0; i < 3; i++) {
    if (sr_bilateral_simd_set_isa (isas[i]) != 0)
      continue;
    ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 45, 33, 5, 2.0, 0.15), 0);
    for (int k = 0; k < 45 * 33; k++)
      ck_assert_float_eq (o[k], 0.37f);
  }
  sr_bilateral_simd_set_isa (NULL);
  free (f);
  free (o);
}
END_TEST

START_TEST (test_in_place_and_cache)
{
  /* src == dst gives the out-of-place result; sizes alternating between
   * calls (the cache is rebuilt) give the same result as a fresh call. */
  float *f = make_frame (TEXTURE, 130, 70, 3), *g = make_frame (RANDOM, 33,
      90, 4);
  float *a = malloc (sizeof (float) * 130 * 70), *b =
      malloc (sizeof (float) * 130 * 70);
  float *c = malloc (sizeof (float) * 33 * 90), *d =
      malloc (sizeof (float) * 33 * 90);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, a, 130, 70, 5, 2.0, 0.15), 0);
  ck_assert_int_eq (sr_bilateral_simd_f32 (g, c, 33, 90, 3, 1.5, 0.1), 0);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, b, 130, 70, 5, 2.0, 0.15), 0);
  ck_assert_int_eq (sr_bilateral_simd_f32 (g, d, 33, 90, 3, 2.5, 0.1), 0);
  ck_assert_mem_eq (a, b, sizeof (float) * 130 * 70);
  /* sigma-space changed: the window weights must have been recomputed */
  ck_assert (memcmp (c, d, sizeof (float) * 33 * 90) != 0);
  sr_bilateral_simd_release ();
  ck_assert_int_eq (sr_bilateral_simd_f32 (g, d, 33, 90, 3, 1.5, 0.1), 0);
  ck_assert_mem_eq (c, d, sizeof (float) * 33 * 90);
  memcpy (b, f, sizeof (float) * 130 * 70);
  ck_assert_int_eq (sr_bilateral_simd_f32 (b, b, 130, 70, 5, 2.0, 0.15), 0);
  ck_assert_mem_eq (a, b, sizeof (float) * 130 * 70);
  free (f);
  free (g);
  free (a);
  free (b);
  free (c);
  free (d);
}
END_TEST

START_TEST (test_threads_identical)
{
  /* Rows split over threads give the single-threaded bits; odd heights
   * make uneven shares. */
  static const int sz[][2] = { {640, 480}, {385, 289}, {7, 5} };
  for (size_t s = 0; s < sizeof sz / sizeof sz[0]; s++) {
    const int w = sz[s][0], h = sz[s][1];
    float *f = make_frame (TEXTURE, w, h, 21 + s);
    float *a = malloc (sizeof (float) * w * h), *b =
        malloc (sizeof (float) * w * h);
    ck_assert_int_eq (sr_bilateral_simd_f32 (f, a, w, h, 5, 2.0, 0.15), 0);
    for (int t = 2; t <= 3; t++) {
      memset (b, 0, sizeof (float) * w * h);
      ck_assert_int_eq (sr_bilateral_simd_f32_threads (f, b, w, h, 5, 2.0,
              0.15, t), 0);
      ck_assert_mem_eq (a, b, sizeof (float) * w * h);
    }
    free (f);
    free (a);
    free (b);
  }
}
END_TEST

START_TEST (test_errors)
{
  float f[12] = { 0 }, o[12];
  for (int i = 0; i < 12; i++)
    f[i] = i * 0.1f;
  ck_assert_int_eq (sr_bilateral_simd_f32 (NULL, o, 4, 3, 2, 2, .1),
      SR_BILATERAL_SIMD_EARGS);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, NULL, 4, 3, 2, 2, .1),
      SR_BILATERAL_SIMD_EARGS);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 0, 3, 2, 2, .1),
      SR_BILATERAL_SIMD_EARGS);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, -1, 2, 2, .1),
      SR_BILATERAL_SIMD_EARGS);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, -1, 2, .1),
      SR_BILATERAL_SIMD_EARGS);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 2, 0, .1),
      SR_BILATERAL_SIMD_EARGS);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 2, 2, NAN),
      SR_BILATERAL_SIMD_EARGS);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 2, INFINITY, .1),
      SR_BILATERAL_SIMD_EARGS);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 256, 2, .1),
      SR_BILATERAL_SIMD_EUNSUPPORTED);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 2, 2, 1e-20),
      SR_BILATERAL_SIMD_EUNSUPPORTED);
  memset (o, 0x55, sizeof o);
  f[7] = NAN;
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 2, 2, .1),
      SR_BILATERAL_SIMD_ENONFINITE);
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 0, 2, .1),
      SR_BILATERAL_SIMD_ENONFINITE);
  f[7] = -INFINITY;
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 2, 2, .1),
      SR_BILATERAL_SIMD_ENONFINITE);
  f[7] = 3e18f;
  ck_assert_int_eq (sr_bilateral_simd_f32 (f, o, 4, 3, 2, 2, .1),
      SR_BILATERAL_SIMD_EUNSUPPORTED);
  /* dst untouched on error */
  for (int i = 0; i < 12; i++) {
    uint32_t u;
    memcpy (&u, &o[i], sizeof u);
    ck_assert_uint_eq (u, 0x55555555u);
  }
  ck_assert (strstr (sr_bilateral_simd_strerror (SR_BILATERAL_SIMD_ENONFINITE),
          "NaN") != NULL);
  ck_assert (strstr (sr_bilateral_simd_strerror (SR_BILATERAL_SIMD_EARGS),
          "sigma") != NULL);
  ck_assert_int_eq (sr_bilateral_simd_set_isa ("no-such-isa"), -1);
  ck_assert_int_eq (sr_bilateral_simd_set_isa ("generic"), 0);
  ck_assert_str_eq (sr_bilateral_simd_isa (), "generic");
  ck_assert_int_eq (sr_bilateral_simd_set_isa (NULL), 0);
}
END_TEST

START_TEST (test_large_values)
{
  /* Values far from [0, 1] with sigma-range scaled alike: the error scales
   * with the frame's range, 1e-6 relative. */
  float *f = make_frame (TEXTURE, 64, 48, 8);
  for (int i = 0; i < 64 * 48; i++)
    f[i] = f[i] * 1000.0f - 300.0f;
  check_frame (f, 64, 48, 5, 2.0, 150.0, AIM * 1000.0, "scaled x1000");
  free (f);
}
END_TEST

static Suite *
suite (void)
{
  Suite *s = suite_create ("bilateral_simd");
  sr_check_tcase (s, "core", 120, test_tiny_sizes, test_radii_sigmas,
      test_kinds_385x289, test_640x480_and_opencv, test_constant_exact,
      test_in_place_and_cache, test_threads_identical, test_errors,
      test_large_values, NULL);
  return s;
}

int
main (void)
{
  Suite *s = suite ();
  printf ("paths on this CPU:");
  for (int i = 0; i < 3; i++)
    if (sr_bilateral_simd_set_isa (isas[i]) == 0)
      printf (" %s", isas[i]);
  sr_bilateral_simd_set_isa (NULL);
  printf (" (automatic: %s)\n", sr_bilateral_simd_isa ());
  return sr_check_run (s);
}
