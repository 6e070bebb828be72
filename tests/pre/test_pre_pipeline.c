/* test_pre_pipeline.c: a real photograph through
 *   filesrc ! decodebin ! videoconvert ! [videoscale|videocrop] !
 *   video/x-raw,format=RGB|GRAY8 ! skinstretch ! bilateral ! sobelgrad !
 *   filesink
 * The file must hold 2*W*H float32 values (gx plane, gy plane) that agree
 * within 1e-4 with luma -> eq. (1) -> the direct bilateral sums -> the
 * Sobel stencil evaluated here on the same decoded pixels (taken from the
 * same decoding chain ending in an appsink). The same chain in one
 * GstHarness on a random RGB frame, with its metas. */
#include <gst/check/gstcheck.h>
#include <gst/video/video.h>
#include <glib/gstdio.h>
#include <math.h>
#include <string.h>

#include "elemtest.h"
#include "gstcheckutil.h"
#include "preref.h"

typedef struct {
  const char *format;
  const char *shape;            /* elements between videoconvert and caps */
  const char *size_caps;        /* extra caps fields */
} Case;

static const Case cases[] = {
  {"RGB", "", ""},
  {"GRAY8", "", ""},
  {"RGB", "videoscale ! ", ",width=385,height=289"},
  {"GRAY8", "videocrop left=50 right=77 top=100 bottom=123 ! ", ""},
};

/* The decoded frame as the chain sees it, by an appsink on the same
 * decoding chain; returns its intensity g (luma, not stretched). */
static double *
decoded_luma (const Case * c, int *w, int *h)
{
  gchar *desc = g_strdup_printf ("filesrc location=\"%s\" ! decodebin ! "
      "videoconvert ! %svideo/x-raw,format=%s%s ! appsink name=sink sync=false",
      ref_photo_path (), c->shape, c->format, c->size_caps);
  GError *err = NULL;
  GstElement *pipe = gst_parse_launch (desc, &err), *sink;
  GstSample *sample = NULL;
  GstVideoInfo vi;
  GstVideoFrame frame;
  double *g;

  fail_unless (pipe != NULL, "%s: %s", desc, err ? err->message : "");
  sink = gst_bin_get_by_name (GST_BIN (pipe), "sink");
  fail_unless (gst_element_set_state (pipe, GST_STATE_PLAYING) !=
      GST_STATE_CHANGE_FAILURE);
  g_signal_emit_by_name (sink, "pull-sample", &sample);
  fail_unless (sample != NULL, "no decoded frame from %s (is opencv-doc "
      "installed, or SR_PRE_PHOTO set?)", ref_photo_path ());
  fail_unless (gst_video_info_from_caps (&vi, gst_sample_get_caps (sample)));
  fail_unless (gst_video_frame_map (&frame, &vi, gst_sample_get_buffer (sample),
          GST_MAP_READ));
  *w = vi.width;
  *h = vi.height;
  g = g_new (double, (gsize) vi.width * vi.height);
  for (int y = 0; y < vi.height; y++) {
    const guint8 *row = (const guint8 *) GST_VIDEO_FRAME_PLANE_DATA (&frame, 0)
        + (gsize) y * GST_VIDEO_FRAME_PLANE_STRIDE (&frame, 0);
    for (int x = 0; x < vi.width; x++)
      g[y * vi.width + x] = strcmp (c->format, "RGB") == 0 ?
          ref_luma (row[3 * x] / 255.0, row[3 * x + 1] / 255.0,
          row[3 * x + 2] / 255.0) : row[x] / 255.0;
  }
  gst_video_frame_unmap (&frame);
  gst_sample_unref (sample);
  gst_element_set_state (pipe, GST_STATE_NULL);
  gst_object_unref (sink);
  gst_object_unref (pipe);
  g_free (desc);
  return g;
}

GST_START_TEST (test_photo_chain)
{
  const Case *c = &cases[__i__];
  gchar *dir = g_dir_make_tmp ("srpre-XXXXXX", NULL);
  gchar *out_path = g_build_filename (dir, "g.raw", NULL);
  gchar *desc, *contents = NULL;
  gsize len = 0;
  GError *err = NULL;
  GstElement *pipe;
  int w, h;
  double *g = decoded_luma (c, &w, &h), *sm, *grad;
  gsize n = (gsize) w * h;
  double d;

  if (c->shape[0] || c->size_caps[0]) {
    fail_unless_equals_int (w, 385);
    fail_unless_equals_int (h, 289);
  }
  desc = g_strdup_printf ("filesrc location=\"%s\" ! decodebin ! videoconvert "
      "! %svideo/x-raw,format=%s%s ! skinstretch ! bilateral ! sobelgrad ! "
      "filesink location=\"%s\"", ref_photo_path (), c->shape, c->format,
      c->size_caps, out_path);
  pipe = gst_parse_launch (desc, &err);
  fail_unless (pipe != NULL, "%s: %s", desc, err ? err->message : "");
  sr_gst_run_to_eos (pipe, 60 * GST_SECOND);
  gst_object_unref (pipe);

  fail_unless (g_file_get_contents (out_path, &contents, &len, NULL));
  fail_unless_equals_uint64 (len, 2 * n * sizeof (float));

  /* The independent evaluation: eq. (1), eqs. (2)-(6), eqs. (7)-(11). Each
   * stage's float32 rounding is mirrored, as the field carries float32. */
  ref_stretch (g, n);
  for (gsize i = 0; i < n; i++)
    g[i] = (float) g[i];
  sm = g_new (double, n);
  grad = g_new (double, 2 * n);
  ref_bilateral (g, sm, w, h, 5, 2.0, 0.15);
  for (gsize i = 0; i < n; i++)
    sm[i] = (float) sm[i];
  ref_sobel (sm, grad, grad + n, w, h, 0.125);
  d = ref_max_diff_fd ((const float *) contents, grad, 2 * n);
  GST_INFO ("%s %s%dx%d: max |chain - reference| = %g", c->format, c->shape,
      w, h, d);
  fprintf (stderr, "photo %s %s%dx%d: max |chain - reference| = %g\n",
      c->format, c->shape, w, h, d);
  fail_unless (d <= 1e-4, "%s %dx%d: max diff %g", c->format, w, h, d);
  /* Not trivially zero: the photograph has texture. */
  {
    double mx = 0;
    for (gsize i = 0; i < 2 * n; i++)
      mx = fmax (mx, fabs (grad[i]));
    fail_unless (mx > 0.05);
  }

  g_unlink (out_path);
  g_rmdir (dir);
  g_free (contents);
  g_free (g);
  g_free (sm);
  g_free (grad);
  g_free (desc);
  g_free (out_path);
  g_free (dir);
}
GST_END_TEST;

/* The chain skinstretch ! bilateral ! sobelgrad in one harness, against
 * the chained references, with the metas carried and pooled output. */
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
  in = make_video_frame (&elem_formats[2], &vi, &rng, 0, g);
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

static Suite *
pre_pipeline_suite (void)
{
  TCase *tc, *chain = tcase_create ("chain");
  Suite *s = elem_suite ("pre_pipeline", 120, &tc);
  tcase_add_loop_test (tc, test_photo_chain, 0, G_N_ELEMENTS (cases));
  tcase_add_test (chain, test_chain_rgb);
  suite_add_tcase (s, chain);
  return s;
}

GST_CHECK_MAIN (pre_pipeline);
