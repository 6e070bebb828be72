/* test_sobelgrad.c: the sobelgrad element through GstHarness: a ramp and a
 * quadratic (analytic derivatives), the stencil evaluated here (preref.h)
 * at every size, scale and saturation changed while PLAYING. */
#include <gst/check/gstcheck.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "elemtest.h"
#include "preref.h"
#include "gstcheckutil.h"

GST_START_TEST (test_sobel_ramp_quadratic_stencil)
{
  const int w = 33, h = 21;
  const double a = 0.02, bb = -0.011, qc = 1e-4, qd = 2e-4, qe = -1.5e-4;
  GstHarness *hs = gst_harness_new ("sobelgrad");
  double f[33 * 21];
  GstBuffer *out;
  GstMapInfo m;
  gdouble scale, sat;

  g_object_get (hs->element, "scale", &scale, "saturation", &sat, NULL);
  fail_unless_equals_float (scale, 0.125);
  fail_unless_equals_float (sat, 0.0);
  gst_harness_set_src_caps (hs, field_caps ("intensity", w, h));
  {
    GstCaps *oc;
    GstBuffer *b;
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++)
        f[y * w + x] = 0.2 + a * x + bb * y;
    b = field_from (f, w * h);
    GST_BUFFER_PTS (b) = 99;
    out = gst_harness_push_and_pull (hs, b);
    oc = gst_pad_get_current_caps (hs->sinkpad);
    fail_unless (gst_caps_is_equal (oc, field_caps ("gradient", w, h)));
    gst_caps_unref (oc);
  }
  fail_unless_equals_uint64 (GST_BUFFER_PTS (out), 99);
  gst_buffer_map (out, &m, GST_MAP_READ);
  fail_unless_equals_uint64 (m.size, 2 * sizeof (float) * w * h);
  for (int y = 1; y < h - 1; y++)
    for (int x = 1; x < w - 1; x++) {
      const float *g = (const float *) m.data;
      fail_unless (fabs (g[y * w + x] - a) < 2e-6);
      fail_unless (fabs (g[w * h + y * w + x] - bb) < 2e-6);
    }
  gst_buffer_unmap (out, &m);
  gst_buffer_unref (out);

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      f[y * w + x] = 0.5 + qc * x * x + qd * y * y + qe * x * y;
  out = gst_harness_push_and_pull (hs, field_from (f, w * h));
  gst_buffer_map (out, &m, GST_MAP_READ);
  for (int y = 1; y < h - 1; y++)
    for (int x = 1; x < w - 1; x++) {
      const float *g = (const float *) m.data;
      fail_unless (fabs (g[y * w + x] - (2 * qc * x + qe * y)) < 2e-6);
      fail_unless (fabs (g[w * h + y * w + x] - (2 * qd * y + qe * x)) < 2e-6);
    }
  gst_buffer_unmap (out, &m);
  gst_buffer_unref (out);

  /* Scale changed while PLAYING. */
  g_object_set (hs->element, "scale", 1.0, NULL);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      f[y * w + x] = a * x;
  out = gst_harness_push_and_pull (hs, field_from (f, w * h));
  gst_buffer_map (out, &m, GST_MAP_READ);
  fail_unless (fabs (((const float *) m.data)[5 * w + 5] - 8 * a) < 1e-5);
  gst_buffer_unmap (out, &m);
  gst_buffer_unref (out);
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* One size of test_sobel_sizes_and_saturation. */
static void
sobel_at_size (SrTestRng * rng, int w, int h)
{
  gsize n = (gsize) w * h;
  GstHarness *hs = gst_harness_new ("sobelgrad");
  double *in = g_new (double, n), *ref = g_new (double, 2 * n);
  GstBuffer *out;
  GstMapInfo m;
  gsize marked = 0;

  gst_harness_set_src_caps (hs, field_caps ("intensity", w, h));
  out = gst_harness_push_and_pull (hs, random_field (rng, w, h, in));
  ref_sobel (in, ref, ref + n, w, h, 0.125);
  fail_unless (max_diff_buffer (out, ref, 2 * n) <= 1e-5, "%dx%d", w, h);
  gst_buffer_unref (out);

  /* Saturation on (while PLAYING): pixels >= 0.8 give NaN in both. */
  g_object_set (hs->element, "saturation", 0.8, NULL);
  out = gst_harness_push_and_pull (hs, random_field (rng, w, h, in));
  ref_sobel (in, ref, ref + n, w, h, 0.125);
  for (gsize i = 0; i < n; i++)
    if ((float) in[i] >= 0.8f) {
      ref[i] = ref[n + i] = NAN;
      marked++;
    }
  fail_unless (max_diff_buffer (out, ref, 2 * n) <= 1e-5);
  gst_buffer_map (out, &m, GST_MAP_READ);
  {
    gsize nan_count = 0;
    for (gsize i = 0; i < 2 * n; i++)
      nan_count += isnan (((const float *) m.data)[i]);
    fail_unless_equals_uint64 (nan_count, 2 * marked);
  }
  gst_buffer_unmap (out, &m);
  gst_buffer_unref (out);
  g_free (in);
  g_free (ref);
  gst_harness_teardown (hs);
}

GST_START_TEST (test_sobel_sizes_and_saturation)
{
  elem_each_size (12, sobel_at_size);
}
GST_END_TEST;

GST_START_TEST (test_sobelgrad_inspect_blurbs)
{
  check_inspect_blurbs ("sobelgrad");
}
GST_END_TEST;

static Suite *
sobelgrad_suite (void)
{
  TCase *tc;
  Suite *s = elem_suite ("sobelgrad", 0, &tc);
  SR_GST_ADD_TESTS (tc, test_sobel_ramp_quadratic_stencil,
      test_sobel_sizes_and_saturation, test_sobelgrad_inspect_blurbs);
  return s;
}

GST_CHECK_MAIN (sobelgrad);
