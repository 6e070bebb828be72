/* test_skinstretch.c: the skinstretch element through GstHarness, against
 * the luma and eq. (1) evaluated here (preref.h): every template format at
 * every size, strides from a GstVideoMeta, renegotiation, bad input. */
#include <gst/check/gstcheck.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "elemtest.h"
#include "preref.h"
#include "gstcheckutil.h"

GST_START_TEST (test_stretch_formats_sizes)
{
  SrTestRng rng;
  sr_test_rng_seed (&rng, 2);
  for (int fi = 0; fi < elem_n_formats; fi++) {
    const FormatDesc *F = &elem_formats[fi];
    for (int si = 0; si < elem_n_sizes; si++) {
      for (int constant = 0; constant < 2; constant++) {
        int w = elem_sizes[si][0], h = elem_sizes[si][1];
        GstHarness *hs = gst_harness_new ("skinstretch");
        GstCaps *caps = video_caps (F->name, w, h);
        GstVideoInfo vi;
        double *expect = g_new (double, (gsize) w * h);
        GstBuffer *in, *out;
        SrSourceFrameMeta *sm;
        double d;

        fail_unless (gst_video_info_from_caps (&vi, caps));
        gst_harness_set_src_caps (hs, caps);
        in = make_video_frame (F, &vi, &rng, constant, expect);
        ref_stretch (expect, (size_t) w * h);
        GST_BUFFER_PTS (in) = 5 * GST_SECOND + si;
        GST_BUFFER_DTS (in) = 5 * GST_SECOND;
        GST_BUFFER_DURATION (in) = GST_SECOND / 30;
        GST_BUFFER_OFFSET (in) = 42;
        GST_BUFFER_OFFSET_END (in) = 43;
        fail_unless_equals_int (gst_harness_push (hs, gst_buffer_ref (in)),
            GST_FLOW_OK);
        out = gst_harness_pull (hs);
        fail_unless (out != NULL);
        d = max_diff_buffer (out, expect, (size_t) w * h);
        fail_unless (d <= 1e-6, "%s %dx%d%s: max diff %g", F->name, w, h,
            constant ? " constant" : "", d);
        fail_unless_equals_uint64 (GST_BUFFER_PTS (out), 5 * GST_SECOND + si);
        fail_unless_equals_uint64 (GST_BUFFER_DTS (out), 5 * GST_SECOND);
        fail_unless_equals_uint64 (GST_BUFFER_DURATION (out), GST_SECOND / 30);
        fail_unless_equals_uint64 (GST_BUFFER_OFFSET (out), 42);
        fail_unless_equals_uint64 (GST_BUFFER_OFFSET_END (out), 43);
        sm = source_meta (out);
        fail_unless (sm != NULL, "%s: no source frame meta", F->name);
        fail_unless (sm->frame == in);
        fail_unless_equals_int (GST_VIDEO_INFO_FORMAT (&sm->info),
            GST_VIDEO_INFO_FORMAT (&vi));
        fail_unless_equals_int (GST_VIDEO_INFO_WIDTH (&sm->info), w);
        fail_unless_equals_int (GST_VIDEO_INFO_PLANE_STRIDE (&sm->info, 0),
            GST_VIDEO_INFO_PLANE_STRIDE (&vi, 0));
        fail_unless (gst_buffer_get_video_meta (out) == NULL);
        {
          /* Output caps: the intensity field of the same size and rate. */
          GstCaps *oc = gst_pad_get_current_caps (hs->sinkpad);
          GstCaps *want = field_caps ("intensity", w, h);
          fail_unless (gst_caps_is_equal (oc, want), "%" GST_PTR_FORMAT, oc);
          gst_caps_unref (oc);
          gst_caps_unref (want);
        }
        gst_buffer_unref (out);
        gst_buffer_unref (in);
        g_free (expect);
        gst_harness_teardown (hs);
      }
    }
  }
}
GST_END_TEST;

/* A buffer whose GstVideoMeta says rows are 64 bytes wider than the caps'
 * default: the element must read with the meta's strides. */
GST_START_TEST (test_stretch_video_meta_strides_and_roi)
{
  const int w = 13, h = 9, stride = 13 * 3 + 64;
  GstHarness *hs = gst_harness_new ("skinstretch");
  GstBuffer *in = gst_buffer_new_allocate (NULL, 16 + (gsize) stride * h, NULL);
  gsize offsets[4] = { 16, 0, 0, 0 };
  gint strides[4] = { stride, 0, 0, 0 };
  double expect[13 * 9];
  GstMapInfo m;
  GstBuffer *out;
  GstVideoRegionOfInterestMeta *roi;
  SrTestRng rng;

  sr_test_rng_seed (&rng, 8);
  gst_harness_set_src_caps (hs, video_caps ("RGB", w, h));
  gst_buffer_map (in, &m, GST_MAP_WRITE);
  for (gsize i = 0; i < m.size; i++)
    m.data[i] = (guint8) (sr_test_rng_u64 (&rng) & 0xff);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      const guint8 *p = m.data + 16 + y * stride + 3 * x;
      expect[y * w + x] = ref_luma (p[0] / 255.0, p[1] / 255.0, p[2] / 255.0);
    }
  gst_buffer_unmap (in, &m);
  ref_stretch (expect, (size_t) w * h);
  gst_buffer_add_video_meta_full (in, GST_VIDEO_FRAME_FLAG_NONE,
      GST_VIDEO_FORMAT_RGB, w, h, 1, offsets, strides);
  gst_buffer_add_video_region_of_interest_meta (in, "skin", 2, 3, 4, 5);
  out = gst_harness_push_and_pull (hs, in);
  fail_unless (out != NULL);
  fail_unless (max_diff_buffer (out, expect, (size_t) w * h) <= 1e-6);
  roi = gst_buffer_get_video_region_of_interest_meta (out);
  fail_unless (roi != NULL);
  fail_unless_equals_int (roi->x, 2);
  fail_unless_equals_int (roi->y, 3);
  fail_unless_equals_int (roi->w, 4);
  fail_unless_equals_int (roi->h, 5);
  fail_unless_equals_int (GST_VIDEO_INFO_PLANE_STRIDE (
          &source_meta (out)->info, 0), stride);
  fail_unless (gst_buffer_get_video_meta (out) == NULL);
  gst_buffer_unref (out);
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* A caps change mid-stream (size and format): the converter and scratch
 * chosen at negotiation follow, and so do the sobelgrad buffers. */
GST_START_TEST (test_renegotiation)
{
  GstHarness *hs = gst_harness_new_parse ("skinstretch ! sobelgrad");
  SrTestRng rng;
  sr_test_rng_seed (&rng, 31);
  for (int k = 0; k < 3; k++) {
    const FormatDesc *F = &elem_formats[k == 1 ? 0 : 2];      /* RGB, GRAY8, RGB */
    int w = k == 1 ? 5 : 8 + 9 * k, h = k == 1 ? 3 : 8;
    gsize n = (gsize) w * h;
    GstCaps *caps = video_caps (F->name, w, h);
    GstVideoInfo vi;
    double *g = g_new (double, n), *grad = g_new (double, 2 * n);
    GstBuffer *out;
    fail_unless (gst_video_info_from_caps (&vi, caps));
    gst_harness_set_src_caps (hs, caps);
    out = gst_harness_push_and_pull (hs, make_video_frame (F, &vi, &rng, 0, g));
    ref_stretch (g, n);
    ref_sobel (g, grad, grad + n, w, h, 0.125);
    fail_unless (max_diff_buffer (out, grad, 2 * n) <= 1e-5, "step %d", k);
    gst_buffer_unref (out);
    g_free (g);
    g_free (grad);
  }
  gst_harness_teardown (hs);
}
GST_END_TEST;

GST_START_TEST (test_stretch_bad_input)
{
  GstHarness *hs = gst_harness_new ("skinstretch");
  GstBus *bus = harness_bus (hs);
  gst_harness_set_src_caps (hs, video_caps ("RGB", 8, 8));
  expect_size_error (hs, bus, 100, "Input buffer holds 100 bytes");
  gst_harness_teardown (hs);
  gst_object_unref (bus);

  /* A format outside the template is refused at negotiation. */
  expect_not_negotiated ("skinstretch", video_caps ("RGB16", 8, 8), 128);
}
GST_END_TEST;

static Suite *
skinstretch_suite (void)
{
  TCase *tc;
  Suite *s = elem_suite ("skinstretch", 120, &tc);
  SR_GST_ADD_TESTS (tc, test_stretch_formats_sizes,
      test_stretch_video_meta_strides_and_roi, test_stretch_bad_input,
      test_renegotiation);
  return s;
}

GST_CHECK_MAIN (skinstretch);
