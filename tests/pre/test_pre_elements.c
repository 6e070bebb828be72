/* test_pre_elements.c: skinstretch, bilateral and sobelgrad through
 * GstHarness, against the direct evaluations of preref.h. */
#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "skinmeta.h"
#include "testutil.h"
#include "preref.h"

static const int sizes[][2] = {
  {385, 289}, {1, 1}, {2, 3}, {1, 7}, {3, 1}, {7, 5}
};
#define N_SIZES ((int) G_N_ELEMENTS (sizes))

/* The plugin registered the meta API; the copy of skinmeta.c linked into
 * this program must not register it a second time, so look it up. */
static SrSourceFrameMeta *
source_meta (GstBuffer * b)
{
  GType api = g_type_from_name ("SrSourceFrameMetaAPI");
  return api ? (SrSourceFrameMeta *) gst_buffer_get_meta (b, api) : NULL;
}

/* Where the test finds the grey value of each format: the byte offsets of
 * R, G, B in a pixel of plane 0 (grey formats: r = the value's byte). */
typedef struct {
  const char *name;
  int rgb;                      /* 1: R/G/B offsets, 0: one grey/Y byte */
  int r, g, b;
  int pstride;                  /* bytes between pixels in plane 0 */
  int gray16;
} FormatDesc;

static const FormatDesc formats[] = {
  {"GRAY8", 0, 0, 0, 0, 1, 0},
  {"GRAY16_LE", 0, 0, 0, 0, 2, 1},
  {"RGB", 1, 0, 1, 2, 3, 0},
  {"BGR", 1, 2, 1, 0, 3, 0},
  {"RGBx", 1, 0, 1, 2, 4, 0},
  {"BGRx", 1, 2, 1, 0, 4, 0},
  {"RGBA", 1, 0, 1, 2, 4, 0},
  {"BGRA", 1, 2, 1, 0, 4, 0},
  {"I420", 0, 0, 0, 0, 1, 0},
  {"NV12", 0, 0, 0, 0, 1, 0},
  {"YUY2", 0, 0, 0, 0, 2, 0},
};

static GstCaps *
video_caps (const char *fmt, int w, int h)
{
  return gst_caps_new_simple ("video/x-raw", "format", G_TYPE_STRING, fmt,
      "width", G_TYPE_INT, w, "height", G_TYPE_INT, h,
      "framerate", GST_TYPE_FRACTION, 30, 1, NULL);
}

static GstCaps *
field_caps (const char *kind, int w, int h)
{
  return gst_caps_new_simple ("application/x-skinfield", "kind",
      G_TYPE_STRING, kind, "width", G_TYPE_INT, w, "height", G_TYPE_INT, h,
      "framerate", GST_TYPE_FRACTION, 30, 1, NULL);
}

/* Random video frame laid out by GstVideoInfo (strides padded for odd
 * widths); `expect` gets the luma the test reads from the bytes. */
static GstBuffer *
make_video_frame (const FormatDesc * F, const GstVideoInfo * vi,
    SrTestRng * rng, int constant, double *expect)
{
  GstBuffer *buf = gst_buffer_new_allocate (NULL, GST_VIDEO_INFO_SIZE (vi),
      NULL);
  GstMapInfo m;
  int w = GST_VIDEO_INFO_WIDTH (vi), h = GST_VIDEO_INFO_HEIGHT (vi);
  gsize off = GST_VIDEO_INFO_PLANE_OFFSET (vi, 0);
  gint stride = GST_VIDEO_INFO_PLANE_STRIDE (vi, 0);
  gst_buffer_map (buf, &m, GST_MAP_WRITE);
  for (gsize i = 0; i < m.size; i++)
    m.data[i] = constant ? 77 : (guint8) (sr_test_rng_u64 (rng) & 0xff);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      const guint8 *p = m.data + off + (gsize) y * stride + x * F->pstride;
      if (F->gray16)
        expect[y * w + x] = (p[0] | (p[1] << 8)) / 65535.0;
      else if (F->rgb)
        expect[y * w + x] = ref_luma (p[F->r] / 255.0, p[F->g] / 255.0,
            p[F->b] / 255.0);
      else
        expect[y * w + x] = p[0] / 255.0;
    }
  gst_buffer_unmap (buf, &m);
  return buf;
}

static double
max_diff_buffer (GstBuffer * out, const double *ref, size_t n)
{
  GstMapInfo m;
  double d;
  fail_unless (gst_buffer_map (out, &m, GST_MAP_READ));
  fail_unless_equals_uint64 (m.size, n * sizeof (float));
  d = ref_max_diff_fd ((const float *) m.data, ref, n);
  gst_buffer_unmap (out, &m);
  return d;
}

GST_START_TEST (test_stretch_formats_sizes)
{
  SrTestRng rng;
  sr_test_rng_seed (&rng, 2);
  for (guint fi = 0; fi < G_N_ELEMENTS (formats); fi++) {
    const FormatDesc *F = &formats[fi];
    for (int si = 0; si < N_SIZES; si++) {
      for (int constant = 0; constant < 2; constant++) {
        int w = sizes[si][0], h = sizes[si][1];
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
    const FormatDesc *F = &formats[k == 1 ? 0 : 2];      /* RGB, GRAY8, RGB */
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

static GstBus *
harness_bus (GstHarness * hs)
{
  GstBus *bus = gst_bus_new ();
  gst_element_set_bus (hs->element, bus);
  return bus;
}

/* The error message on the bus, which must mention `needle`. */
static void
expect_error (GstBus * bus, const char *needle)
{
  GstMessage *msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ERROR);
  GError *err = NULL;
  fail_unless (msg != NULL, "no error message (wanted '%s')", needle);
  gst_message_parse_error (msg, &err, NULL);
  fail_unless (strstr (err->message, needle) != NULL, "error '%s' lacks '%s'",
      err->message, needle);
  g_error_free (err);
  gst_message_unref (msg);
}

GST_START_TEST (test_stretch_bad_input)
{
  GstHarness *hs = gst_harness_new ("skinstretch");
  GstBus *bus = harness_bus (hs);
  gst_harness_set_src_caps (hs, video_caps ("RGB", 8, 8));
  fail_unless_equals_int (gst_harness_push (hs, gst_buffer_new_allocate (NULL,
              100, NULL)), GST_FLOW_ERROR);
  expect_error (bus, "Input buffer holds 100 bytes");
  gst_harness_teardown (hs);
  gst_object_unref (bus);

  /* A format outside the template is refused at negotiation. */
  hs = gst_harness_new ("skinstretch");
  gst_harness_set_src_caps (hs, video_caps ("RGB16", 8, 8));
  fail_unless (gst_harness_push (hs, gst_buffer_new_allocate (NULL, 128,
              NULL)) == GST_FLOW_NOT_NEGOTIATED);
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* ---------------------------------------------------------------- bilateral */

static GstBuffer *
random_field (SrTestRng * rng, int w, int h, double *copy)
{
  GstBuffer *b = gst_buffer_new_allocate (NULL, sizeof (float) * w * h, NULL);
  GstMapInfo m;
  gst_buffer_map (b, &m, GST_MAP_WRITE);
  for (int i = 0; i < w * h; i++) {
    ((float *) m.data)[i] = (float) sr_test_rng_uniform (rng);
    copy[i] = ((float *) m.data)[i];
  }
  gst_buffer_unmap (b, &m);
  return b;
}

GST_START_TEST (test_bilateral_sizes_and_live_properties)
{
  SrTestRng rng;
  sr_test_rng_seed (&rng, 4);
  for (int si = 0; si < N_SIZES; si++) {
    int w = sizes[si][0], h = sizes[si][1];
    gsize n = (gsize) w * h;
    GstHarness *hs = gst_harness_new ("bilateral");
    double *in = g_new (double, n), *ref = g_new (double, n);
    GstBuffer *b, *out;
    gint radius;
    gdouble ss, sr;

    g_object_get (hs->element, "radius", &radius, "sigma-space", &ss,
        "sigma-range", &sr, NULL);
    fail_unless_equals_int (radius, 5);
    fail_unless_equals_float (ss, 2.0);
    fail_unless_equals_float (sr, 0.15);
    gst_harness_set_src_caps (hs, field_caps ("intensity", w, h));
    fail_unless_equals_int (GST_STATE (hs->element), GST_STATE_PLAYING);

    /* Defaults. */
    b = random_field (&rng, w, h, in);
    GST_BUFFER_PTS (b) = 7;
    out = gst_harness_push_and_pull (hs, b);
    ref_bilateral (in, ref, w, h, 5, 2.0, 0.15);
    fail_unless (max_diff_buffer (out, ref, n) <= 1e-4);
    fail_unless_equals_uint64 (GST_BUFFER_PTS (out), 7);
    gst_buffer_unref (out);

    /* Changed while PLAYING: the next frame uses the new values. */
    g_object_set (hs->element, "radius", 2, "sigma-space", 0.8,
        "sigma-range", 0.4, NULL);
    b = random_field (&rng, w, h, in);
    out = gst_harness_push_and_pull (hs, b);
    ref_bilateral (in, ref, w, h, 2, 0.8, 0.4);
    fail_unless (max_diff_buffer (out, ref, n) <= 1e-4, "%dx%d r=2", w, h);
    /* ... and not the old ones (unless the frame is too small to tell). */
    if (n > 4) {
      double *old = g_new (double, n);
      ref_bilateral (in, old, w, h, 5, 2.0, 0.15);
      fail_unless (max_diff_buffer (out, old, n) > 1e-3);
      g_free (old);
    }
    gst_buffer_unref (out);

    /* Radius 0: passthrough, the very same buffer comes out. */
    g_object_set (hs->element, "radius", 0, NULL);
    b = random_field (&rng, w, h, in);
    out = gst_harness_push_and_pull (hs, gst_buffer_ref (b));
    fail_unless (gst_base_transform_is_passthrough (GST_BASE_TRANSFORM
            (hs->element)));
    fail_unless (out == b);
    fail_unless (max_diff_buffer (out, in, n) == 0.0);
    gst_buffer_unref (out);
    gst_buffer_unref (b);

    /* And back on. */
    g_object_set (hs->element, "radius", 3, NULL);
    b = random_field (&rng, w, h, in);
    out = gst_harness_push_and_pull (hs, b);
    fail_unless (!gst_base_transform_is_passthrough (GST_BASE_TRANSFORM
            (hs->element)));
    ref_bilateral (in, ref, w, h, 3, 0.8, 0.4);
    fail_unless (max_diff_buffer (out, ref, n) <= 1e-4);
    gst_buffer_unref (out);

    g_free (in);
    g_free (ref);
    gst_harness_teardown (hs);
  }
}
GST_END_TEST;

/* Properties set from another thread while frames flow: every frame is
 * filtered with one consistent set (radius 0 identity, or 4/1.5/0.2). */
static gpointer
toggle_thread (gpointer data)
{
  GstElement *el = data;
  for (int i = 0; i < 400; i++) {
    if (i % 2)
      g_object_set (el, "radius", 0, "sigma-space", 9.0, "sigma-range", 0.9,
          NULL);
    else
      g_object_set (el, "sigma-space", 1.5, "sigma-range", 0.2, "radius", 4,
          NULL);
    g_usleep (50);
  }
  g_object_set (el, "sigma-space", 1.5, "sigma-range", 0.2, "radius", 4, NULL);
  return NULL;
}

GST_START_TEST (test_bilateral_properties_from_other_thread)
{
  const int w = 16, h = 12, n = 16 * 12;
  GstHarness *hs = gst_harness_new ("bilateral");
  double in[16 * 12], ref[16 * 12];
  SrTestRng rng;
  GThread *th;
  int filtered = 0, identity = 0;

  sr_test_rng_seed (&rng, 77);
  g_object_set (hs->element, "radius", 4, "sigma-space", 1.5, "sigma-range",
      0.2, NULL);
  gst_harness_set_src_caps (hs, field_caps ("intensity", w, h));
  th = g_thread_new ("toggle", toggle_thread, hs->element);
  for (int f = 0; f < 200; f++) {
    GstBuffer *out = gst_harness_push_and_pull (hs, random_field (&rng, w, h,
            in));
    double d_id = max_diff_buffer (out, in, n);
    ref_bilateral (in, ref, w, h, 4, 1.5, 0.2);
    if (d_id == 0.0)
      identity++;
    else {
      fail_unless (max_diff_buffer (out, ref, n) <= 1e-4, "frame %d: "
          "neither the input nor filtered with one property set", f);
      filtered++;
    }
    gst_buffer_unref (out);
  }
  g_thread_join (th);
  fail_unless (filtered > 0);
  gst_harness_teardown (hs);
}
GST_END_TEST;

GST_START_TEST (test_bilateral_nan_and_errors)
{
  const int w = 9, h = 6;
  double in[54], ref[54];
  SrTestRng rng;
  GstHarness *hs = gst_harness_new ("bilateral");
  GstBus *bus = harness_bus (hs);
  GstBuffer *b, *out;
  GstMapInfo m;

  sr_test_rng_seed (&rng, 6);
  gst_harness_set_src_caps (hs, field_caps ("intensity", w, h));
  b = random_field (&rng, w, h, in);
  gst_buffer_map (b, &m, GST_MAP_WRITE);
  ((float *) m.data)[10] = NAN;
  ((float *) m.data)[30] = INFINITY;
  gst_buffer_unmap (b, &m);
  in[10] = NAN;
  in[30] = INFINITY;
  out = gst_harness_push_and_pull (hs, b);
  ref_bilateral (in, ref, w, h, 5, 2.0, 0.15);
  fail_unless (max_diff_buffer (out, ref, 54) <= 1e-5);
  gst_buffer_unref (out);

  fail_unless_equals_int (gst_harness_push (hs, gst_buffer_new_allocate (NULL,
              12, NULL)), GST_FLOW_ERROR);
  expect_error (bus, "holds 12 bytes");
  gst_harness_teardown (hs);
  gst_object_unref (bus);

  /* Gradient caps into bilateral: refused. */
  hs = gst_harness_new ("bilateral");
  gst_harness_set_src_caps (hs, field_caps ("gradient", w, h));
  fail_unless (gst_harness_push (hs, gst_buffer_new_allocate (NULL,
              2 * 4 * 54, NULL)) == GST_FLOW_NOT_NEGOTIATED);
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* ---------------------------------------------------------------- sobelgrad */

static GstBuffer *
field_from (const double *v, int n)
{
  GstBuffer *b = gst_buffer_new_allocate (NULL, sizeof (float) * n, NULL);
  GstMapInfo m;
  gst_buffer_map (b, &m, GST_MAP_WRITE);
  for (int i = 0; i < n; i++)
    ((float *) m.data)[i] = (float) v[i];
  gst_buffer_unmap (b, &m);
  return b;
}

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

GST_START_TEST (test_sobel_sizes_and_saturation)
{
  SrTestRng rng;
  sr_test_rng_seed (&rng, 12);
  for (int si = 0; si < N_SIZES; si++) {
    int w = sizes[si][0], h = sizes[si][1];
    gsize n = (gsize) w * h;
    GstHarness *hs = gst_harness_new ("sobelgrad");
    double *in = g_new (double, n), *ref = g_new (double, 2 * n);
    GstBuffer *out;
    GstMapInfo m;
    gsize marked = 0;

    gst_harness_set_src_caps (hs, field_caps ("intensity", w, h));
    out = gst_harness_push_and_pull (hs, random_field (&rng, w, h, in));
    ref_sobel (in, ref, ref + n, w, h, 0.125);
    fail_unless (max_diff_buffer (out, ref, 2 * n) <= 1e-5, "%dx%d", w, h);
    gst_buffer_unref (out);

    /* Saturation on (while PLAYING): pixels >= 0.8 give NaN in both. */
    g_object_set (hs->element, "saturation", 0.8, NULL);
    out = gst_harness_push_and_pull (hs, random_field (&rng, w, h, in));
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
}
GST_END_TEST;

/* --------------------------------------------------------------- the chain */

GST_START_TEST (test_chain_rgb)
{
  const int w = 45, h = 31;
  const gsize n = (gsize) w * h;
  GstHarness *hs = gst_harness_new_parse ("skinstretch ! bilateral ! sobelgrad");
  GstVideoInfo vi;
  GstCaps *caps = video_caps ("RGB", w, h);
  double *g = g_new (double, n), *sm = g_new (double, n), *grad =
      g_new (double, 2 * n);
  GstBuffer *in, *out;
  SrTestRng rng;
  SrSourceFrameMeta *meta;

  sr_test_rng_seed (&rng, 21);
  fail_unless (gst_video_info_from_caps (&vi, caps));
  gst_harness_set_src_caps (hs, caps);
  in = make_video_frame (&formats[2], &vi, &rng, 0, g);
  gst_buffer_add_video_region_of_interest_meta (in, "skin", 1, 2, 3, 4);
  GST_BUFFER_PTS (in) = GST_SECOND;
  ref_stretch (g, n);
  for (gsize i = 0; i < n; i++)
    g[i] = (float) g[i];
  ref_bilateral (g, sm, w, h, 5, 2.0, 0.15);
  for (gsize i = 0; i < n; i++)
    sm[i] = (float) sm[i];
  ref_sobel (sm, grad, grad + n, w, h, 0.125);
  out = gst_harness_push_and_pull (hs, gst_buffer_ref (in));
  fail_unless (max_diff_buffer (out, grad, 2 * n) <= 1e-4);
  fail_unless_equals_uint64 (GST_BUFFER_PTS (out), GST_SECOND);
  meta = source_meta (out);
  fail_unless (meta != NULL && meta->frame == in);
  fail_unless (gst_buffer_get_video_region_of_interest_meta (out) != NULL);
  /* Output memory comes from a pool, not a fresh allocation a frame. */
  fail_unless (out->pool != NULL);
  gst_buffer_unref (out);
  gst_buffer_unref (in);
  g_free (g);
  g_free (sm);
  g_free (grad);
  gst_harness_teardown (hs);
}
GST_END_TEST;

GST_START_TEST (test_inspect_blurbs)
{
  /* Every property states its default (and the unit where it has one). */
  static const char *elems[] = { "bilateral", "sobelgrad" };
  for (guint e = 0; e < G_N_ELEMENTS (elems); e++) {
    GstElement *el = gst_element_factory_make (elems[e], NULL);
    guint np;
    GParamSpec **ps;
    fail_unless (el != NULL);
    ps = g_object_class_list_properties (G_OBJECT_GET_CLASS (el), &np);
    for (guint i = 0; i < np; i++) {
      if (ps[i]->owner_type != G_OBJECT_TYPE (el))
        continue;
      fail_unless (strstr (g_param_spec_get_blurb (ps[i]), "Default") != NULL,
          "%s::%s", elems[e], ps[i]->name);
      fail_unless (ps[i]->flags & GST_PARAM_MUTABLE_PLAYING);
    }
    g_free (ps);
    gst_object_unref (el);
  }
}
GST_END_TEST;

static Suite *
pre_elements_suite (void)
{
  Suite *s = suite_create ("pre_elements");
  TCase *tc = tcase_create ("skinstretch");
  tcase_set_timeout (tc, 120);
  tcase_add_test (tc, test_stretch_formats_sizes);
  tcase_add_test (tc, test_stretch_video_meta_strides_and_roi);
  tcase_add_test (tc, test_stretch_bad_input);
  tcase_add_test (tc, test_renegotiation);
  suite_add_tcase (s, tc);
  tc = tcase_create ("bilateral");
  tcase_set_timeout (tc, 120);
  tcase_add_test (tc, test_bilateral_sizes_and_live_properties);
  tcase_add_test (tc, test_bilateral_nan_and_errors);
  tcase_add_test (tc, test_bilateral_properties_from_other_thread);
  suite_add_tcase (s, tc);
  tc = tcase_create ("sobelgrad");
  tcase_add_test (tc, test_sobel_ramp_quadratic_stencil);
  tcase_add_test (tc, test_sobel_sizes_and_saturation);
  suite_add_tcase (s, tc);
  tc = tcase_create ("chain");
  tcase_add_test (tc, test_chain_rgb);
  tcase_add_test (tc, test_inspect_blurbs);
  suite_add_tcase (s, tc);
  return s;
}

GST_CHECK_MAIN (pre_elements);
