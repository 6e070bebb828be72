/* test_pre_core.c: core pre-processing (stretch, bilateral, sobel) against
 * the direct evaluations of preref.h. */
#include <check.h>
#include "checkutil.h"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pre/stretch.h"
#include "pre/bilateral.h"
#include "pre/sobel.h"
#include "common/cvglue.h"
#include "testutil.h"
#include "preref.h"

static const int sizes[][2] = {
  {385, 289}, {1, 1}, {2, 3}, {1, 7}, {7, 1}, {3, 1}, {3, 2}, {37, 23}
};
#define N_SIZES ((int) (sizeof sizes / sizeof sizes[0]))

/* ---------------------------------------------------------------- stretch */

typedef struct {
  SrPixelLayout layout;
  int bpp;                      /* bytes a pixel */
  int r, g, b;                  /* byte offsets; grey: r = offset, g = b = -1 */
  int depth16;
} LayoutDesc;

static const LayoutDesc layouts[] = {
  {SR_PIXEL_GRAY8, 1, 0, -1, -1, 0},
  {SR_PIXEL_GRAY16_LE, 2, 0, -1, -1, 1},
  {SR_PIXEL_RGB, 3, 0, 1, 2, 0},
  {SR_PIXEL_BGR, 3, 2, 1, 0, 0},
  {SR_PIXEL_RGBX, 4, 0, 1, 2, 0},
  {SR_PIXEL_BGRX, 4, 2, 1, 0, 0},
  {SR_PIXEL_YUY2, 2, 0, -1, -1, 0},
};

/* The test's own reading of a pixel: luma of the bytes it placed. */
static double
expected_luma (const LayoutDesc * L, const uint8_t * p)
{
  if (L->depth16)
    return (p[0] + 256.0 * p[1]) / 65535.0;
  if (L->g < 0)
    return p[L->r] / 255.0;
  return ref_luma (p[L->r] / 255.0, p[L->g] / 255.0, p[L->b] / 255.0);
}

START_TEST (test_stretch_layouts)
{
  SrTestRng rng;
  sr_test_rng_seed (&rng, 11);
  for (size_t li = 0; li < sizeof layouts / sizeof layouts[0]; li++) {
    const LayoutDesc *L = &layouts[li];
    for (int si = 0; si < N_SIZES; si++) {
      int w = sizes[si][0], h = sizes[si][1];
      size_t stride = (size_t) w * L->bpp + 5;   /* padded rows */
      uint8_t *img = malloc (stride * h);
      float *out = malloc (sizeof (float) * w * h);
      float *luma = malloc (sizeof (float) * w * h);
      double *exp_i = malloc (sizeof (double) * w * h);
      double c, d;
      for (size_t i = 0; i < stride * h; i++)
        img[i] = (uint8_t) (sr_test_rng_u64 (&rng) & 0xff);
      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          exp_i[y * w + x] = expected_luma (L, img + y * stride + x * L->bpp);
      ck_assert_int_eq (sr_luma_image (L->layout, img, stride, w, h, luma), 0);
      ck_assert_double_le (ref_max_diff_fd (luma, exp_i, (size_t) w * h), 1e-7);
      ref_stretch (exp_i, (size_t) w * h);
      ck_assert_int_eq (sr_stretch_image (sr_luma_row_func (L->layout), img,
              stride, w, h, out, NULL, &c, &d), 0);
      ck_assert_msg (ref_max_diff_fd (out, exp_i, (size_t) w * h) <= 1e-6,
          "%s %dx%d: max diff %g", sr_pixel_layout_name (L->layout), w, h,
          ref_max_diff_fd (out, exp_i, (size_t) w * h));
      if (w * h > 1) {
        ck_assert_double_ge (d, c);
      }
      free (img);
      free (out);
      free (luma);
      free (exp_i);
    }
  }
}
END_TEST

START_TEST (test_stretch_constant_and_tiny_contrast)
{
  /* Constant frame -> zeros. */
  uint8_t rgb[4 * 3 * 3];
  float out[12];
  double scratch[4];
  memset (rgb, 200, sizeof rgb);
  ck_assert_int_eq (sr_stretch_image (sr_luma_row_func (SR_PIXEL_RGB), rgb,
          12, 4, 3, out, scratch, NULL, NULL), 0);
  for (int i = 0; i < 12; i++)
    ck_assert_float_eq (out[i], 0.0f);

  /* Two 16-bit grey levels one step apart: exactly 0 and 1 (the stretch
   * amplifies 65535 times, so any float rounding of g would show). */
  {
    uint8_t g16[2 * 5];
    float o[5];
    for (int i = 0; i < 5; i++) {
      unsigned v = 40000 + (i & 1);
      g16[2 * i] = v & 0xff;
      g16[2 * i + 1] = v >> 8;
    }
    ck_assert_int_eq (sr_stretch_image (sr_luma_row_func (SR_PIXEL_GRAY16_LE),
            g16, 10, 5, 1, o, NULL, NULL, NULL), 0);
    for (int i = 0; i < 5; i++)
      ck_assert_float_eq (o[i], (float) (i & 1));
  }
  /* RGB whose lumas differ by 0.001/255: the smallest step. */
  {
    uint8_t p[6] = { 100, 100, 100, 101, 99, 104 };   /* +.299 -.587 +.456? */
    double g0 = ref_luma (100 / 255.0, 100 / 255.0, 100 / 255.0);
    double g1 = ref_luma (101 / 255.0, 99 / 255.0, 104 / 255.0);
    float o[2];
    ck_assert_int_eq (sr_stretch_image (sr_luma_row_func (SR_PIXEL_RGB), p, 6,
            2, 1, o, NULL, NULL, NULL), 0);
    ck_assert_float_eq (o[0], g0 < g1 ? 0.0f : 1.0f);
    ck_assert_float_eq (o[1], g0 < g1 ? 1.0f : 0.0f);
  }
}
END_TEST

START_TEST (test_stretch_f32_and_errors)
{
  float v[5] = { 2.0f, NAN, 4.0f, INFINITY, 3.0f };
  sr_stretch_f32 (v, 5);
  ck_assert_float_eq (v[0], 0.0f);
  ck_assert (isnan (v[1]));
  ck_assert_float_eq (v[2], 1.0f);
  ck_assert (isinf (v[3]));
  ck_assert_float_eq_tol (v[4], 0.5f, 1e-7f);
  ck_assert_ptr_null (sr_luma_row_func (SR_PIXEL_N_LAYOUTS));
  ck_assert_int_lt (sr_stretch_image (NULL, (const uint8_t *) v, 4, 1, 1,
          v, NULL, NULL, NULL), 0);
  ck_assert_int_lt (sr_luma_image (SR_PIXEL_RGB, (const uint8_t *) v, 4, 0,
          1, v), 0);
}
END_TEST

/* -------------------------------------------------------------- bilateral */

static void
fill_random (SrTestRng * rng, float *f, double *d, size_t n)
{
  for (size_t i = 0; i < n; i++) {
    f[i] = (float) sr_test_rng_uniform (rng);
    d[i] = f[i];
  }
}

static double
bilateral_case (const float *src, const double *srcd, int w, int h, int r,
    double ss, double sr, int direct)
{
  float *out = malloc (sizeof (float) * w * h);
  double *ref = malloc (sizeof (double) * w * h), m;
  /* mode 0: the filter, 1: its direct C path, 2: plain cv::bilateralFilter */
  int rc = direct == 1 ? sr_bilateral_direct_f32 (src, out, w, h, r, ss, sr)
      : direct == 2 ? sr_cv_bilateral_f32 (src, 4 * w, out, 4 * w, w, h, r, sr,
      ss) : sr_bilateral_f32 (src, out, w, h, r, ss, sr);
  ck_assert_int_eq (rc, 0);
  ref_bilateral (srcd, ref, w, h, r, ss, sr);
  m = ref_max_diff_fd (out, ref, (size_t) w * h);
  free (out);
  free (ref);
  return m;
}

START_TEST (test_bilateral_random)
{
  static const struct { int r; double ss, sr; } params[] = {
    {5, 2.0, 0.15}, {1, 1.0, 0.05}, {3, 5.0, 0.5}, {10, 3.0, 0.1}, {2, 0.5, 1.0}
  };
  SrTestRng rng;
  double worst = 0;
  sr_test_rng_seed (&rng, 5);
  for (int si = 0; si < N_SIZES; si++) {
    int w = sizes[si][0], h = sizes[si][1];
    size_t n = (size_t) w * h;
    float *f = malloc (sizeof (float) * n);
    double *d = malloc (sizeof (double) * n);
    fill_random (&rng, f, d, n);
    for (size_t pi = 0; pi < sizeof params / sizeof params[0]; pi++) {
      /* Large windows on the big frame only with the default radius:
       * the reference is a plain quadruple loop. */
      if (w * h > 10000 && pi > 1)
        continue;
      for (int direct = 0; direct < 3; direct++) {
        double m = bilateral_case (f, d, w, h, params[pi].r, params[pi].ss,
            params[pi].sr, direct);
        ck_assert_msg (m <= 1e-4, "%s %dx%d r=%d ss=%g sr=%g: max diff %g",
            direct == 1 ? "direct" : direct == 2 ? "cv" : "filter", w, h, params[pi].r, params[pi].ss,
            params[pi].sr, m);
        worst = fmax (worst, m);
      }
    }
    free (f);
    free (d);
  }
  fprintf (stderr, "bilateral random: worst |filter, direct or cv - ref| "
      "%g\n", worst);
}
END_TEST

/* Luma + stretch of the photograph, by the test (decoder: OpenCV). */
static int
load_photo_intensity (double **out, float **outf, int *w, int *h)
{
  uint8_t *px = NULL;
  SrError err = { SR_OK, "" };
  size_t n;
  int rc = sr_cv_imread (ref_photo_path (), 3, &px, w, h, &err);
  ck_assert_msg (rc == 0, "cannot read the test photograph %s (install "
      "opencv-doc or set SR_PRE_PHOTO): %s", ref_photo_path (), err.msg);
  n = (size_t) *w * *h;
  *out = malloc (sizeof (double) * n);
  *outf = malloc (sizeof (float) * n);
  for (size_t i = 0; i < n; i++)
    (*out)[i] = ref_luma (px[3 * i] / 255.0, px[3 * i + 1] / 255.0,
        px[3 * i + 2] / 255.0);
  ref_stretch (*out, n);
  for (size_t i = 0; i < n; i++) {
    (*outf)[i] = (float) (*out)[i];
    (*out)[i] = (*outf)[i];
  }
  free (px);
  return 0;
}

START_TEST (test_bilateral_photo)
{
  double *d;
  float *f;
  int w, h;
  double m;
  load_photo_intensity (&d, &f, &w, &h);
  m = bilateral_case (f, d, w, h, 5, 2.0, 0.15, 2);
  fprintf (stderr, "bilateral photo %dx%d: max |cv - direct double sum| %g\n",
      w, h, m);
  ck_assert_double_le (m, 1e-4);
  ck_assert_double_le (bilateral_case (f, d, w, h, 5, 2.0, 0.15, 0), 1e-4);
  free (d);
  free (f);
}
END_TEST

/* A frame built to defeat a binned range kernel: isolated pixels at 0.5
 * among pixels t*sigma_r above it, each difference in the middle of one of
 * OpenCV's 4096 bins over [0, 1]. With a small sigma-range cv's table errs
 * by more than 1e-4 here; sr_bilateral_f32 must not. */
START_TEST (test_bilateral_small_sigma_range)
{
  const int w = 66, h = 44;
  const double sigmas[] = { 1.15e-4, 3.06e-4, 1e-3, 3.8e-3, 0.01, 0.15 };
  float *f = malloc (sizeof (float) * w * h), *o = malloc (sizeof (float) * w * h);
  double *d = malloc (sizeof (double) * w * h), *r = malloc (sizeof (double) * w * h);
  double worst_cv = 0, worst = 0;
  for (size_t k = 0; k < sizeof sigmas / sizeof sigmas[0]; k++)
    for (double t = 1.0; t <= 3.0; t += 0.5) {
      double dv = (floor (t * sigmas[k] * 4096.0) + 0.5) / 4096.0, e;
      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          f[y * w + x] = (x % 11 == 5 && y % 11 == 5) ? 0.5f : (float) (0.5 + dv);
      f[0] = 0.0f;
      f[1] = 1.0f;
      for (int i = 0; i < w * h; i++)
        d[i] = f[i];
      ref_bilateral (d, r, w, h, 5, 2.0, sigmas[k]);
      ck_assert_int_eq (sr_bilateral_f32 (f, o, w, h, 5, 2.0, sigmas[k]), 0);
      e = ref_max_diff_fd (o, r, (size_t) w * h);
      ck_assert_msg (e <= 1e-4, "sigma-range %g t %g: max diff %g", sigmas[k],
          t, e);
      worst = fmax (worst, e);
      ck_assert_int_eq (sr_cv_bilateral_f32 (f, 4 * w, o, 4 * w, w, h, 5,
              sigmas[k], 2.0), 0);
      worst_cv = fmax (worst_cv, ref_max_diff_fd (o, r, (size_t) w * h));
    }
  fprintf (stderr, "small sigma-range: worst sr_bilateral_f32 %g, plain "
      "cv::bilateralFilter %g\n", worst, worst_cv);
  free (f);
  free (o);
  free (d);
  free (r);
}
END_TEST

START_TEST (test_bilateral_nonfinite)
{
  const int w = 17, h = 13;
  float f[17 * 13], out[17 * 13];
  double d[17 * 13], ref[17 * 13];
  SrTestRng rng;
  sr_test_rng_seed (&rng, 99);
  fill_random (&rng, f, d, (size_t) w * h);
  f[0] = NAN;
  f[5 * w + 6] = NAN;
  f[7 * w + 7] = INFINITY;
  f[12 * w + 16] = -INFINITY;
  for (int i = 0; i < w * h; i++)
    d[i] = f[i];
  ck_assert_int_eq (sr_bilateral_f32 (f, out, w, h, 5, 2.0, 0.15), 0);
  ref_bilateral (d, ref, w, h, 5, 2.0, 0.15);
  ck_assert (isnan (out[0]) && isnan (out[5 * w + 6]));
  ck_assert (isnan (out[7 * w + 7]) && isnan (out[12 * w + 16]));
  ck_assert (isfinite (out[5 * w + 5]));
  ck_assert_double_le (ref_max_diff_fd (out, ref, (size_t) w * h), 1e-5);
  /* All NaN: all NaN, no crash. */
  for (int i = 0; i < w * h; i++)
    f[i] = NAN;
  ck_assert_int_eq (sr_bilateral_f32 (f, out, w, h, 5, 2.0, 0.15), 0);
  for (int i = 0; i < w * h; i++)
    ck_assert (isnan (out[i]));
}
END_TEST

START_TEST (test_bilateral_identity_constant_errors)
{
  float f[6] = { 0.1f, 0.9f, 0.3f, 0.4f, 0.5f, 0.6f }, o[6];
  float c[20], oc[20];
  ck_assert_int_eq (sr_bilateral_f32 (f, o, 3, 2, 0, 2.0, 0.15), 0);
  ck_assert_int_eq (memcmp (f, o, sizeof f), 0);
  for (int i = 0; i < 20; i++)
    c[i] = 0.25f;
  ck_assert_int_eq (sr_bilateral_f32 (c, oc, 5, 4, 5, 2.0, 0.15), 0);
  for (int i = 0; i < 20; i++)
    ck_assert_float_eq_tol (oc[i], 0.25f, 1e-7f);
  ck_assert_int_lt (sr_bilateral_f32 (f, o, 3, 2, -1, 2.0, 0.15), 0);
  ck_assert_int_lt (sr_bilateral_f32 (f, o, 3, 2, 1, 0.0, 0.15), 0);
  ck_assert_int_lt (sr_bilateral_f32 (f, o, 3, 2, 1, 2.0, -1.0), 0);
  ck_assert_int_lt (sr_bilateral_f32 (f, o, 3, 2, 1, 2.0, NAN), 0);
  ck_assert_int_lt (sr_bilateral_f32 (f, f, 3, 2, 1, 2.0, 0.15), 0);
  ck_assert_int_lt (sr_bilateral_f32 (f, o, 0, 2, 1, 2.0, 0.15), 0);
  /* Reflect-101 index agrees with the mirror walk, far outside too. */
  for (int n = 1; n < 6; n++)
    for (int i = -40; i < 40; i++)
      ck_assert_int_eq (sr_reflect101 (i, n), ref_mirror (i, n));
}
END_TEST

/* ------------------------------------------------------------------ sobel */

START_TEST (test_sobel_ramp_quadratic)
{
  const int w = 41, h = 29;
  float *f = malloc (sizeof (float) * w * h);
  float *gx = malloc (sizeof (float) * w * h), *gy = malloc (sizeof (float) * w * h);
  const double a = 0.013, b = -0.007;
  const double qc = 2e-4, qd = -3e-4, qe = 1e-4;
  /* Ramp: gx = a, gy = b everywhere away from the borders. */
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      f[y * w + x] = (float) (0.3 + a * x + b * y);
  ck_assert_int_eq (sr_sobel_f32 (f, w, h, 0.125, gx, gy, NULL), 0);
  for (int y = 1; y < h - 1; y++)
    for (int x = 1; x < w - 1; x++) {
      ck_assert_double_le (fabs (gx[y * w + x] - a), 2e-6);
      ck_assert_double_le (fabs (gy[y * w + x] - b), 2e-6);
    }
  /* Quadratic: Sobel is exact for it, gx = 2cx + ey, gy = 2dy + ex. */
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      f[y * w + x] = (float) (0.5 + qc * x * x + qd * y * y + qe * x * y);
  ck_assert_int_eq (sr_sobel_f32 (f, w, h, 0.125, gx, gy, NULL), 0);
  for (int y = 1; y < h - 1; y++)
    for (int x = 1; x < w - 1; x++) {
      ck_assert_double_le (fabs (gx[y * w + x] - (2 * qc * x + qe * y)), 2e-6);
      ck_assert_double_le (fabs (gy[y * w + x] - (2 * qd * y + qe * x)), 2e-6);
    }
  /* Borders of a ramp: reflect-101 mirrors, so the normal derivative is 0. */
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      f[y * w + x] = (float) (a * x);
  ck_assert_int_eq (sr_sobel_f32 (f, w, h, 0.125, gx, gy, NULL), 0);
  ck_assert_float_eq (gx[5 * w], 0.0f);
  ck_assert_float_eq (gx[5 * w + w - 1], 0.0f);
  free (f);
  free (gx);
  free (gy);
}
END_TEST

START_TEST (test_sobel_stencil_all_sizes)
{
  SrTestRng rng;
  sr_test_rng_seed (&rng, 3);
  for (int si = 0; si < N_SIZES; si++) {
    for (int scale_i = 0; scale_i < 2; scale_i++) {
      int w = sizes[si][0], h = sizes[si][1];
      size_t n = (size_t) w * h;
      double scale = scale_i ? 1.0 : 0.125;
      float *f = malloc (sizeof (float) * n), *gx = malloc (sizeof (float) * n),
          *gy = malloc (sizeof (float) * n), *cx = malloc (sizeof (float) * n),
          *cy = malloc (sizeof (float) * n), *scratch =
          malloc (sizeof (float) * 2 * w);
      double *d = malloc (sizeof (double) * n), *rx =
          malloc (sizeof (double) * n), *ry = malloc (sizeof (double) * n);
      fill_random (&rng, f, d, n);
      ref_sobel (d, rx, ry, w, h, scale);
      ck_assert_int_eq (sr_sobel_f32 (f, w, h, scale, gx, gy, scratch), 0);
      ck_assert_msg (ref_max_diff_fd (gx, rx, n) <= 1e-5 &&
          ref_max_diff_fd (gy, ry, n) <= 1e-5, "%dx%d: gx %g gy %g", w, h,
          ref_max_diff_fd (gx, rx, n), ref_max_diff_fd (gy, ry, n));
      /* OpenCV's Sobel (the benchmark baseline) agrees at these sizes. */
      ck_assert_int_eq (sr_cv_sobel_f32 (f, 4 * w, cx, cy, 4 * w, w, h,
              scale), 0);
      ck_assert_msg (ref_max_diff_fd (cx, rx, n) <= 1e-5 &&
          ref_max_diff_fd (cy, ry, n) <= 1e-5, "cv %dx%d: gx %g gy %g", w, h,
          ref_max_diff_fd (cx, rx, n), ref_max_diff_fd (cy, ry, n));
      free (f);
      free (gx);
      free (gy);
      free (cx);
      free (cy);
      free (scratch);
      free (d);
      free (rx);
      free (ry);
    }
  }
}
END_TEST

START_TEST (test_sobel_missing)
{
  float f[12] = { 0.1f, 0.2f, 0.95f, 0.3f, 1.0f, 0.4f, NAN, 0.5f, 0.9f,
    0.6f, 0.7f, 0.8f
  };
  float gx[12], gy[12];
  ck_assert_int_eq (sr_sobel_f32 (f, 4, 3, 0.125, gx, gy, NULL), 0);
  /* saturation 0 = off: only the NaN pixel. */
  ck_assert_uint_eq (sr_sobel_mark_missing (f, 12, 0.0, gx, gy), 1);
  ck_assert (isnan (gx[6]) && isnan (gy[6]));
  /* (0,1) reads column 1 only, which holds no NaN. */
  ck_assert (isfinite (gx[4]) && isfinite (gx[0]));
  /* Saturation 0.9 on a finite frame: the pixels >= 0.9 (0.9f counts)
   * and no others. */
  f[6] = 0.5f;
  ck_assert_int_eq (sr_sobel_f32 (f, 4, 3, 0.125, gx, gy, NULL), 0);
  ck_assert_uint_eq (sr_sobel_mark_missing (f, 12, 0.9, gx, gy), 3);
  for (int i = 0; i < 12; i++) {
    int want = i == 2 || i == 4 || i == 8;
    ck_assert_int_eq ((isnan (gx[i]) && isnan (gy[i])), want);
    ck_assert_int_eq ((isnan (gx[i]) || isnan (gy[i])), want);
  }
  ck_assert_int_lt (sr_sobel_f32 (f, 0, 3, 0.125, gx, gy, NULL), 0);
  ck_assert_int_lt (sr_sobel_f32 (NULL, 4, 3, 0.125, gx, gy, NULL), 0);
}
END_TEST

static Suite *
pre_suite (void)
{
  Suite *s = suite_create ("pre_core");
  sr_check_tcase (s, "stretch", 0, test_stretch_layouts,
      test_stretch_constant_and_tiny_contrast, test_stretch_f32_and_errors,
      NULL);
  sr_check_tcase (s, "bilateral", 120, test_bilateral_random,
      test_bilateral_photo, test_bilateral_small_sigma_range,
      test_bilateral_nonfinite, test_bilateral_identity_constant_errors, NULL);
  sr_check_tcase (s, "sobel", 0, test_sobel_ramp_quadratic,
      test_sobel_stencil_all_sizes, test_sobel_missing, NULL);
  return s;
}

int
main (void)
{
  return sr_check_run (pre_suite ());
}
