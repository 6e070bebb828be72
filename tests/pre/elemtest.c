/* elemtest.c: see elemtest.h. */
#include "elemtest.h"

#include <string.h>

#include "preref.h"

const int elem_sizes[][2] = {
  {385, 289}, {1, 1}, {2, 3}, {1, 7}, {3, 1}, {7, 5}
};
const int elem_n_sizes = (int) G_N_ELEMENTS (elem_sizes);

void
elem_each_size (uint64_t seed, void (*fn) (SrTestRng * rng, int w, int h))
{
  SrTestRng rng;
  sr_test_rng_seed (&rng, seed);
  for (int si = 0; si < elem_n_sizes; si++)
    fn (&rng, elem_sizes[si][0], elem_sizes[si][1]);
}

const FormatDesc elem_formats[] = {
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
const int elem_n_formats = (int) G_N_ELEMENTS (elem_formats);

SrSourceFrameMeta *
source_meta (GstBuffer * b)
{
  GType api = g_type_from_name ("SrSourceFrameMetaAPI");
  return api ? (SrSourceFrameMeta *) gst_buffer_get_meta (b, api) : NULL;
}

GstCaps *
video_caps (const char *fmt, int w, int h)
{
  return gst_caps_new_simple ("video/x-raw", "format", G_TYPE_STRING, fmt,
      "width", G_TYPE_INT, w, "height", G_TYPE_INT, h,
      "framerate", GST_TYPE_FRACTION, 30, 1, NULL);
}

GstCaps *
field_caps (const char *kind, int w, int h)
{
  return gst_caps_new_simple ("application/x-skinfield", "kind",
      G_TYPE_STRING, kind, "width", G_TYPE_INT, w, "height", G_TYPE_INT, h,
      "framerate", GST_TYPE_FRACTION, 30, 1, NULL);
}

GstBuffer *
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

GstBuffer *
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

GstBuffer *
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

double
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

GstBus *
harness_bus (GstHarness * hs)
{
  GstBus *bus = gst_bus_new ();
  gst_element_set_bus (hs->element, bus);
  return bus;
}

void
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

void
check_inspect_blurbs (const char *element)
{
  GstElement *el = gst_element_factory_make (element, NULL);
  guint np;
  GParamSpec **ps;
  fail_unless (el != NULL);
  ps = g_object_class_list_properties (G_OBJECT_GET_CLASS (el), &np);
  for (guint i = 0; i < np; i++) {
    if (ps[i]->owner_type != G_OBJECT_TYPE (el))
      continue;
    fail_unless (strstr (g_param_spec_get_blurb (ps[i]), "Default") != NULL,
        "%s::%s", element, ps[i]->name);
    fail_unless (ps[i]->flags & GST_PARAM_MUTABLE_PLAYING);
  }
  g_free (ps);
  gst_object_unref (el);
}

void
expect_size_error (GstHarness * hs, GstBus * bus, gsize bytes,
    const char *needle)
{
  fail_unless_equals_int (gst_harness_push (hs, gst_buffer_new_allocate (NULL,
              bytes, NULL)), GST_FLOW_ERROR);
  expect_error (bus, needle);
}

void
expect_not_negotiated (const char *element, GstCaps * caps, gsize bytes)
{
  GstHarness *hs = gst_harness_new (element);
  gst_harness_set_src_caps (hs, caps);
  fail_unless (gst_harness_push (hs, gst_buffer_new_allocate (NULL, bytes,
              NULL)) == GST_FLOW_NOT_NEGOTIATED);
  gst_harness_teardown (hs);
}

Suite *
elem_suite (const char *name, int timeout, TCase ** tc)
{
  Suite *s = suite_create (name);
  *tc = tcase_create (name);
  if (timeout > 0)
    tcase_set_timeout (*tc, timeout);
  suite_add_tcase (s, *tc);
  return s;
}
