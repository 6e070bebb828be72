/* test_cvglue.c: the OpenCV glue against values known without OpenCV:
 * viridis end points (matplotlib's #440154 and #fde725), NaN and Inf
 * painted in the NaN colour, and clamping outside [lo, hi]. */
#include <check.h>
#include "checkutil.h"
#include <math.h>
#include <stdlib.h>
#include "common/cvglue.h"

static int
near (const uint8_t *p, int r, int g, int b)
{
  return abs (p[0] - r) <= 1 && abs (p[1] - g) <= 1 && abs (p[2] - b) <= 1;
}

START_TEST (test_colormap_endpoints_and_nan)
{
  /* 4x1: lo, hi, NaN, +Inf, then below lo and above hi */
  float v[6] = { 0.0f, 1.0f, NAN, INFINITY, -5.0f, 7.0f };
  uint8_t rgb[6 * 3];
  const uint8_t grey[3] = { 128, 128, 128 };
  ck_assert_int_eq (sr_cv_colormap_f32 (v, sizeof v, 6, 1, 0.0f, 1.0f,
          SR_CMAP_VIRIDIS, grey, rgb, sizeof rgb, 6, 1), 0);
  ck_assert (near (rgb + 0, 68, 1, 84));
  ck_assert (near (rgb + 3, 253, 231, 37));
  ck_assert (near (rgb + 6, 128, 128, 128));
  ck_assert (near (rgb + 9, 128, 128, 128));
  ck_assert (near (rgb + 12, 68, 1, 84));
  ck_assert (near (rgb + 15, 253, 231, 37));
}
END_TEST

START_TEST (test_colormap_nan_survives_resize)
{
  /* A 2x2 plane with one NaN, enlarged to 4x4: the NaN quadrant stays
   * NaN-coloured instead of spreading NaN through the interpolation. */
  float v[4] = { 0.0f, NAN, 0.0f, 0.0f };
  uint8_t rgb[4 * 4 * 3];
  const uint8_t red[3] = { 255, 0, 0 };
  ck_assert_int_eq (sr_cv_colormap_f32 (v, 2 * sizeof (float), 2, 2, 0.0f,
          1.0f, SR_CMAP_VIRIDIS, red, rgb, 4 * 3, 4, 4), 0);
  ck_assert (near (rgb + (0 * 4 + 3) * 3, 255, 0, 0));
  ck_assert (near (rgb + (3 * 4 + 0) * 3, 68, 1, 84));
}
END_TEST

START_TEST (test_bad_arguments)
{
  float v[1] = { 0 };
  uint8_t rgb[3];
  ck_assert_int_lt (sr_cv_colormap_f32 (v, 4, 0, 1, 0, 1, SR_CMAP_VIRIDIS,
          NULL, rgb, 3, 1, 1), 0);
  ck_assert_int_lt (sr_cv_colormap_f32 (v, 4, 1, 1, 0, 1, (SrColormap) 99,
          NULL, rgb, 3, 1, 1), 0);
  ck_assert_int_lt (sr_cv_bilateral_f32 (v, 4, v, 4, 1, 1, 5, 0.15, 2), 0);
}
END_TEST

SR_CHECK_MAIN ("cvglue", "cvglue", 0, test_colormap_endpoints_and_nan,
    test_colormap_nan_survives_resize, test_bad_arguments)
