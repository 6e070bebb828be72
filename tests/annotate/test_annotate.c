/* test_rough_annotate.c: the annotated frame (core): the colour bar runs
 * from the map's colour of the top of the range (top) to that of the bottom
 * (bottom), the automatic range is 0 .. mean + 3 sd of R (direct sums here),
 * the fixed range is the one given, text appears where the figures go, and
 * tiny frames draw without failing. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "annotate/annotate.h"
#include "testutil.h"

/* Viridis end points (matplotlib's table, which OpenCV's map follows). */
static const int viridis_lo[3] = { 68, 1, 84 };
static const int viridis_hi[3] = { 253, 231, 37 };

static int
near (const uint8_t * p, const int *c, int tol)
{
  return abs (p[0] - c[0]) <= tol && abs (p[1] - c[1]) <= tol &&
      abs (p[2] - c[2]) <= tol;
}

START_TEST (test_bar_and_auto_range)
{
  const int W = 640, H = 480, fw = W + 1, fh = H + 1;
  float *R = malloc (sizeof (float) * fw * fh);
  uint8_t *rgb = malloc ((size_t) W * H * 3);
  SrAnnotator *a = sr_annotator_new (W, H, fw, fh);
  SrAnnotateParams p;
  SrTestRng rng;
  double lo, hi, s = 0, ss = 0, m;
  int top_y = -1, bot_y = -1;
  sr_test_rng_seed (&rng, 2);
  for (int i = 0; i < fw * fh; i++) {
    R[i] = (float) (0.01 * sr_test_rng_uniform (&rng));
    s += R[i];
  }
  m = s / (fw * fh);
  for (int i = 0; i < fw * fh; i++)
    ss += (R[i] - m) * (R[i] - m);
  sr_annotate_params_init (&p);
  p.alpha = 0.0;                /* the map is invisible, the bar is not */
  p.draw_text = 0;
  sr_annotate_background (rgb, (size_t) W * 3, W, H);
  ck_assert_int_eq (sr_annotate (a, rgb, (size_t) W * 3, R, NULL, &p, &lo, &hi), 0);
  ck_assert (lo == 0.0);
  ck_assert_msg (fabs (hi - (m + 3 * sqrt (ss / (fw * fh)))) < 1e-6 * hi,
      "auto range %g", hi);
  /* find the bar: the right third of the frame, its extreme colours */
  for (int y = 0; y < H; y++)
    for (int x = 2 * W / 3; x < W; x++) {
      const uint8_t *px = rgb + ((size_t) y * W + x) * 3;
      if (top_y < 0 && near (px, viridis_hi, 4))
        top_y = y;
      if (near (px, viridis_lo, 4))
        bot_y = y;
    }
  ck_assert_msg (top_y >= 0 && bot_y > top_y + H / 3, "bar %d .. %d", top_y, bot_y);
  /* away from the bar and its labels the frame is the background */
  ck_assert (rgb[((size_t) 300 * W + 200) * 3] == 128);

  /* fixed range comes back as given */
  p.auto_scale = 0;
  p.scale_min = 0.001;
  p.scale_max = 0.2;
  sr_annotate (a, rgb, (size_t) W * 3, R, NULL, &p, &lo, &hi);
  ck_assert (lo == 0.001 && hi == 0.2);
  sr_annotator_free (a);
  free (R);
  free (rgb);
}
END_TEST

START_TEST (test_text_and_map)
{
  const int W = 320, H = 240, fw = W + 1, fh = H + 1;
  float *R = calloc ((size_t) fw * fh, sizeof (float));
  uint8_t *rgb = malloc ((size_t) W * H * 3);
  SrAnnotator *a = sr_annotator_new (W, H, fw, fh);
  SrAnnotateParams p;
  SrSurfStats st;
  int changed = 0;
  memset (&st, 0, sizeof st);
  st.mean = 0.0123;
  st.variance = 4e-5;
  sr_annotate_params_init (&p);
  p.alpha = 0.0;
  p.draw_bar = 0;
  sr_annotate_background (rgb, (size_t) W * 3, W, H);
  sr_annotate (a, rgb, (size_t) W * 3, R, &st, &p, NULL, NULL);
  for (int y = 0; y < 40; y++)
    for (int x = 0; x < 150; x++)
      changed += rgb[((size_t) y * W + x) * 3] != 128;
  ck_assert_int_gt (changed, 100);
  /* alpha 1: the map of R = 0 at the bottom of a fixed range is viridis' low
   * end, everywhere below the text */
  p.alpha = 1.0;
  p.auto_scale = 0;
  p.scale_min = 0.0;
  p.scale_max = 1.0;
  p.draw_text = 0;
  sr_annotate (a, rgb, (size_t) W * 3, R, &st, &p, NULL, NULL);
  ck_assert (near (rgb + ((size_t) 200 * W + 100) * 3, viridis_lo, 4));
  /* NaN in R is drawn grey */
  for (int i = 0; i < fw * fh; i++)
    R[i] = NAN;
  sr_annotate (a, rgb, (size_t) W * 3, R, &st, &p, NULL, NULL);
  ck_assert_msg (rgb[((size_t) 200 * W + 100) * 3] == 128, "NaN drawn as %d %d %d",
      rgb[((size_t) 200 * W + 100) * 3], rgb[((size_t) 200 * W + 100) * 3 + 1],
      rgb[((size_t) 200 * W + 100) * 3 + 2]);
  sr_annotator_free (a);
  free (R);
  free (rgb);
}
END_TEST

START_TEST (test_tiny_and_bad)
{
  float R[4] = { 0, 1, 2, 3 };
  uint8_t rgb[3 * 4];
  SrAnnotateParams p;
  SrSurfStats st;
  SrAnnotator *a = sr_annotator_new (1, 1, 2, 2);
  memset (&st, 0, sizeof st);
  st.has_roi = 1;
  st.roi.width = st.roi.height = 1;
  sr_annotate_params_init (&p);
  ck_assert (a != NULL);
  ck_assert_int_eq (sr_annotate (a, rgb, 3, R, &st, &p, NULL, NULL), 0);
  ck_assert_int_lt (sr_annotate (a, rgb, 2, R, &st, &p, NULL, NULL), 0);
  ck_assert_int_lt (sr_annotate (a, NULL, 3, R, &st, &p, NULL, NULL), 0);
  sr_annotator_free (a);
  ck_assert (sr_annotator_new (0, 5, 1, 6) == NULL);
}
END_TEST

static Suite *
annotate_suite (void)
{
  Suite *s = suite_create ("rough_annotate");
  TCase *tc = tcase_create ("core");
  tcase_add_test (tc, test_bar_and_auto_range);
  tcase_add_test (tc, test_text_and_map);
  tcase_add_test (tc, test_tiny_and_bad);
  suite_add_tcase (s, tc);
  return s;
}

int
main (void)
{
  int failed;
  SRunner *sr = srunner_create (annotate_suite ());
  srunner_run_all (sr, CK_NORMAL);
  failed = srunner_ntests_failed (sr);
  srunner_free (sr);
  return failed ? 1 : 0;
}
