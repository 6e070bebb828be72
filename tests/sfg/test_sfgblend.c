/* test_sfgblend.c: the sfgblend element.
 *
 * The reference is written here and shares nothing with core/sfg/dgp.c: the
 * normal equations L z = b of eq. (16) solved by matrix-free conjugate
 * gradients from z = 0 (the iterates stay orthogonal to the null space of
 * the singular L, the per-part constants) to a relative residual of
 * 1e-12, then the mean of each part (8-connected valid facets, found by
 * flood fill) removed and NaN written at vertices of no valid facet. */
#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "testutil.h"
#include "sfgtest.h"
#include "gstcheckutil.h"

static int
valid (float gx, float gy)
{
  return isfinite (gx) && isfinite (gy);
}

/* y = L x over the valid facets: sum_f S_f^T (x_f - mean x_f); returns
 * x^T L x = sum_f ||x_f - mean x_f||^2. */
static double
apply_l (int w, int h, const uint8_t * ok, const double *x, double *y)
{
  int nx = w + 1;
  double xlx = 0.0;
  memset (y, 0, sizeof (double) * (size_t) nx * (h + 1));
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      size_t a = (size_t) j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      double m, ea, eb, ec, ed;
      if (!ok[(size_t) j * w + i])
        continue;
      m = 0.25 * (x[a] + x[b] + x[c] + x[d]);
      ea = x[a] - m;
      eb = x[b] - m;
      ec = x[c] - m;
      ed = x[d] - m;
      y[a] += ea;
      y[b] += eb;
      y[c] += ec;
      y[d] += ed;
      xlx += ea * ea + eb * eb + ec * ec + ed * ed;
    }
  return xlx;
}

static double
dot (const double *a, const double *b, size_t n)
{
  double s = 0.0;
  for (size_t i = 0; i < n; i++)
    s += a[i] * b[i];
  return s;
}

static void
cg_reference (int w, int h, const float *gx, const float *gy, double *z)
{
  int nx = w + 1, nf = w * h, nc;
  size_t n = (size_t) nx * (h + 1);
  uint8_t *ok = g_malloc (nf);
  double *b = g_new0 (double, n), *r = g_new (double, n), *p = g_new (double, n);
  double *ap = g_new (double, n), rs, bn, *sum;
  int *vc = g_new (int, n);
  int *cnt, it;

  /* b = sum_f S_f^T d_f, d the corner heights of the facet's plane */
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      size_t f = (size_t) j * w + i, a = (size_t) j * nx + i;
      double x, y;
      ok[f] = valid (gx[f], gy[f]);
      if (!ok[f])
        continue;
      x = gx[f];
      y = gy[f];
      b[a] += -0.5 * x - 0.5 * y;
      b[a + 1] += 0.5 * x - 0.5 * y;
      b[a + nx] += -0.5 * x + 0.5 * y;
      b[a + nx + 1] += 0.5 * x + 0.5 * y;
    }
  memset (z, 0, sizeof (double) * n);
  memcpy (r, b, sizeof (double) * n);
  memcpy (p, b, sizeof (double) * n);
  rs = dot (r, r, n);
  bn = sqrt (rs);
  for (it = 0; it < 50000 && bn > 0 && sqrt (rs) > 1e-12 * bn; it++) {
    double alpha, rs2;
    alpha = rs / apply_l (w, h, ok, p, ap);
    rs2 = 0.0;
    for (size_t v = 0; v < n; v++) {
      z[v] += alpha * p[v];
      r[v] -= alpha * ap[v];
      rs2 += r[v] * r[v];
    }
    for (size_t v = 0; v < n; v++)
      p[v] = r[v] + rs2 / rs * p[v];
    rs = rs2;
  }
  fail_unless (bn == 0 || sqrt (rs) <= 1e-12 * bn, "CG stopped at %g",
      sqrt (rs) / bn);
  /* the true residual, not the recursive one */
  apply_l (w, h, ok, z, ap);
  for (size_t v = 0; v < n; v++)
    r[v] = b[v] - ap[v];
  fail_unless (bn == 0 || sqrt (dot (r, r, n)) <= 1e-10 * bn);

  /* parts: 8-connected (a shared vertex) */
  nc = sfgtest_vertex_parts (w, h, gx, gy, vc);
  sum = g_new0 (double, nc + 1);
  cnt = g_new0 (int, nc + 1);
  for (size_t v = 0; v < n; v++)
    if (vc[v] >= 0) {
      sum[vc[v]] += z[v];
      cnt[vc[v]]++;
    }
  for (size_t v = 0; v < n; v++)
    z[v] = vc[v] < 0 ? NAN : z[v] - sum[vc[v]] / cnt[vc[v]];
  GST_INFO ("CG %dx%d: %d iterations, %d parts", w, h, it, nc);
  g_free (ok);
  g_free (b);
  g_free (r);
  g_free (p);
  g_free (ap);
  g_free (vc);
  g_free (sum);
  g_free (cnt);
}

/* A random surface on the vertex grid (random Gaussian bumps and ridges
 * plus white vertex noise as texture), its facet gradients by central differences
 * of the corners, gradient noise, and optionally holes (random blobs and
 * about 1% random facets). */
static void
random_field (SrTestRng * rng, int w, int h, int holes, float *gx, float *gy)
{
  int nx = w + 1;
  size_t n = (size_t) nx * (h + 1);
  double *z = g_new0 (double, n);
  for (int k = 0; k < 12; k++) {
    double cx = sr_test_rng_uniform (rng) * w, cy = sr_test_rng_uniform (rng) * h;
    double s = (0.03 + 0.2 * sr_test_rng_uniform (rng)) * w;
    double a = 20.0 * (sr_test_rng_uniform (rng) - 0.5);
    for (size_t v = 0; v < n; v++) {
      double dx = (double) (v % nx) - cx, dy = (double) (v / nx) - cy;
      z[v] += a * exp (-(dx * dx + dy * dy) / (2 * s * s));
    }
  }
  for (size_t v = 0; v < n; v++)
    z[v] += 0.02 * sr_test_rng_gauss (rng);
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      size_t a = (size_t) j * nx + i, f = (size_t) j * w + i;
      gx[f] = (float) (0.5 * (z[a + 1] - z[a] + z[a + nx + 1] - z[a + nx]) +
          0.05 * sr_test_rng_gauss (rng));
      gy[f] = (float) (0.5 * (z[a + nx] - z[a] + z[a + nx + 1] - z[a + 1]) +
          0.05 * sr_test_rng_gauss (rng));
    }
  if (holes) {
    for (int k = 0; k < 6; k++) {
      double cx = sr_test_rng_uniform (rng) * w, cy = sr_test_rng_uniform (rng) * h;
      double rad = (0.01 + 0.04 * sr_test_rng_uniform (rng)) * w;
      for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
          double dx = i + 0.5 - cx, dy = j + 0.5 - cy;
          if (dx * dx + dy * dy < rad * rad)
            gx[(size_t) j * w + i] = NAN;
        }
    }
    for (int f = 0; f < w * h; f++)
      if (sr_test_rng_uniform (rng) < 0.01)
        gy[f] = NAN;
    /* an isolated vertex and a cut-off facet in the corner */
    gx[0] = gx[1] = gx[w] = gx[w + 1] = NAN;
    gx[(size_t) (h - 2) * w + w - 2] = gx[(size_t) (h - 2) * w + w - 1] = NAN;
    gx[(size_t) (h - 1) * w + w - 2] = NAN;
  }
  g_free (z);
}

static GstCaps *
grad_caps (int w, int h)
{
  return gst_caps_new_simple ("application/x-skinfield", "kind",
      G_TYPE_STRING, "gradient", "width", G_TYPE_INT, w, "height", G_TYPE_INT,
      h, "framerate", GST_TYPE_FRACTION, 30, 1, NULL);
}

static GstBuffer *
grad_buffer (int w, int h, const float *gx, const float *gy)
{
  size_t n = (size_t) w * h;
  GstBuffer *b = gst_buffer_new_allocate (NULL, 2 * n * sizeof (float), NULL);
  gst_buffer_fill (b, 0, gx, n * sizeof (float));
  gst_buffer_fill (b, n * sizeof (float), gy, n * sizeof (float));
  return b;
}

static void
compare (const float *z, const double *ref, size_t n, const char *what)
{
  double lo = INFINITY, hi = -INFINITY, worst = 0.0;
  for (size_t v = 0; v < n; v++) {
    if (isnan (ref[v])) {
      fail_unless (isnan (z[v]), "%s: vertex %zu should be NaN, is %g", what,
          v, z[v]);
      continue;
    }
    fail_unless (isfinite (z[v]), "%s: vertex %zu is %g", what, v, z[v]);
    lo = fmin (lo, ref[v]);
    hi = fmax (hi, ref[v]);
    worst = fmax (worst, fabs (z[v] - ref[v]));
  }
  GST_INFO ("%s: max diff %.3g of range %.3g", what, worst, hi - lo);
  g_print ("%s: max |z - z_ref| = %.3g, %.2g of the height range %.3g\n",
      what, worst, worst / (hi - lo), hi - lo);
  fail_unless (worst <= 1e-4 * (hi - lo), "%s: off by %g (range %g)", what,
      worst, hi - lo);
}

/* filesrc ! capsfilter ! sfgblend ! filesink, `frames` frames a file. */
static void
run_file_pipeline (int w, int h, int holes, int frames, guint64 seed)
{
  size_t nf = (size_t) w * h, nv = (size_t) (w + 1) * (h + 1);
  float *gx = g_new (float, frames * nf), *gy = g_new (float, frames * nf);
  gchar *dir = g_dir_make_tmp ("sfgblend-XXXXXX", NULL);
  gchar *in = g_build_filename (dir, "grad.f32", NULL);
  gchar *out = g_build_filename (dir, "height.f32", NULL);
  gchar *desc, *contents = NULL;
  gsize len = 0;
  GstElement *pipe;
  GstBus *bus;
  GstMessage *msg;
  FILE *fp;
  SrTestRng rng;

  sr_test_rng_seed (&rng, seed);
  fp = fopen (in, "wb");
  fail_unless (fp != NULL);
  for (int fr = 0; fr < frames; fr++) {
    random_field (&rng, w, h, holes, gx + fr * nf, gy + fr * nf);
    fwrite (gx + fr * nf, sizeof (float), nf, fp);
    fwrite (gy + fr * nf, sizeof (float), nf, fp);
  }
  fclose (fp);

  desc = g_strdup_printf ("filesrc location=%s blocksize=%zu ! "
      "application/x-skinfield,kind=gradient,width=%d,height=%d,"
      "framerate=0/1 ! sfgblend ! filesink location=%s", in,
      2 * nf * sizeof (float), w, h, out);
  pipe = gst_parse_launch (desc, NULL);
  fail_unless (pipe != NULL);
  gst_element_set_state (pipe, GST_STATE_PLAYING);
  bus = gst_element_get_bus (pipe);
  msg = gst_bus_timed_pop_filtered (bus, 120 * GST_SECOND,
      GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
  fail_unless (msg != NULL && GST_MESSAGE_TYPE (msg) == GST_MESSAGE_EOS,
      "pipeline did not reach EOS");
  gst_message_unref (msg);
  gst_object_unref (bus);
  gst_element_set_state (pipe, GST_STATE_NULL);
  gst_object_unref (pipe);

  fail_unless (g_file_get_contents (out, &contents, &len, NULL));
  fail_unless_equals_uint64 (len, frames * nv * sizeof (float));
  for (int fr = 0; fr < frames; fr++) {
    double *ref = g_new (double, nv);
    gchar *what = g_strdup_printf ("%dx%d %s frame %d", w, h,
        holes ? "with holes" : "full grid", fr);
    cg_reference (w, h, gx + fr * nf, gy + fr * nf, ref);
    compare ((const float *) contents + fr * nv, ref, nv, what);
    g_free (ref);
    g_free (what);
  }
  g_unlink (in);
  g_unlink (out);
  g_rmdir (dir);
  g_free (contents);
  g_free (desc);
  g_free (in);
  g_free (out);
  g_free (dir);
  g_free (gx);
  g_free (gy);
}

GST_START_TEST (test_exact_128x96)
{
  run_file_pipeline (128, 96, 0, 2, 501);
  run_file_pipeline (128, 96, 1, 2, 502);
}
GST_END_TEST;

GST_START_TEST (test_exact_640x480)
{
  /* one frame each: the reference takes about 2500 CG iterations here */
  run_file_pipeline (640, 480, 0, 1, 601);
  run_file_pipeline (640, 480, 1, 1, 602);
}
GST_END_TEST;

/* planar gradients a, b: the output is the plane a x + b y, zero mean,
 * times scale */
static void
check_plane (GstBuffer * out, int w, int h, double a, double b, double scale)
{
  int nx = w + 1;
  size_t n = (size_t) nx * (h + 1);
  GstMapInfo m;
  double mean = 0.0, worst = 0.0;
  const float *z;
  fail_unless (gst_buffer_map (out, &m, GST_MAP_READ));
  fail_unless_equals_uint64 (m.size, n * sizeof (float));
  z = (const float *) m.data;
  for (size_t v = 0; v < n; v++)
    mean += a * (v % nx) + b * (v / nx);
  mean /= n;
  for (size_t v = 0; v < n; v++)
    worst = fmax (worst, fabs (z[v] - scale * (a * (v % nx) + b * (v / nx) -
                mean)));
  gst_buffer_unmap (out, &m);
  fail_unless (worst < 1e-5 * fabs (scale) * (fabs (a) * w + fabs (b) * h + 1),
      "%dx%d plane off by %g", w, h, worst);
}

static GstBuffer *
plane_buffer (int w, int h, float a, float b)
{
  size_t n = (size_t) w * h;
  float *gx = g_new (float, n), *gy = g_new (float, n);
  GstBuffer *buf;
  for (size_t f = 0; f < n; f++) {
    gx[f] = a;
    gy[f] = b;
  }
  buf = grad_buffer (w, h, gx, gy);
  g_free (gx);
  g_free (gy);
  return buf;
}

GST_START_TEST (test_renegotiation)
{
  static const int sizes[][2] = { {320, 240}, {640, 480}, {320, 240} };
  GstHarness *hs = gst_harness_new ("sfgblend");
  int frame = 0;
  for (int s = 0; s < 3; s++) {
    int w = sizes[s][0], h = sizes[s][1];
    gst_harness_set_src_caps (hs, grad_caps (w, h));
    for (int k = 0; k < 3; k++, frame++) {
      float a = 0.1f * (frame + 1), b = -0.05f * frame;
      GstBuffer *in = plane_buffer (w, h, a, b), *out;
      GST_BUFFER_PTS (in) = frame * GST_SECOND / 30;
      GST_BUFFER_DURATION (in) = GST_SECOND / 30;
      fail_unless_equals_int (gst_harness_push (hs, in), GST_FLOW_OK);
      out = gst_harness_pull (hs);
      fail_unless (out != NULL);
      fail_unless_equals_uint64 (GST_BUFFER_PTS (out), frame * GST_SECOND / 30);
      check_plane (out, w, h, a, b, 1.0);
      gst_buffer_unref (out);
    }
    {
      GstCaps *oc = gst_pad_get_current_caps (hs->sinkpad);
      GstStructure *st = gst_caps_get_structure (oc, 0);
      int ow = 0, oh = 0;
      gst_structure_get_int (st, "width", &ow);
      gst_structure_get_int (st, "height", &oh);
      fail_unless_equals_int (ow, w + 1);
      fail_unless_equals_int (oh, h + 1);
      fail_unless_equals_string (gst_structure_get_string (st, "kind"),
          "height");
      gst_caps_unref (oc);
    }
  }
  fail_unless_equals_int (frame, 9);
  fail_unless_equals_int (gst_harness_buffers_in_queue (hs), 0);
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* renegotiation across sizes with holes (blobs, 1% facets, an isolated
 * vertex) that change every frame: each frame against the test's own CG */
GST_START_TEST (test_renegotiation_holes)
{
  static const int sizes[][2] = { {96, 64}, {130, 77}, {96, 64}, {41, 29} };
  GstHarness *hs = gst_harness_new ("sfgblend");
  SrTestRng rng;
  sr_test_rng_seed (&rng, 99);
  for (int s = 0; s < 4; s++) {
    int w = sizes[s][0], h = sizes[s][1];
    size_t nf = (size_t) w * h, nv = (size_t) (w + 1) * (h + 1);
    float *gx = g_new (float, nf), *gy = g_new (float, nf);
    double *ref = g_new (double, nv);
    gst_harness_set_src_caps (hs, grad_caps (w, h));
    for (int k = 0; k < 3; k++) {
      GstBuffer *out;
      GstMapInfo m;
      gchar what[64];
      random_field (&rng, w, h, 1, gx, gy);
      cg_reference (w, h, gx, gy, ref);
      out = gst_harness_push_and_pull (hs, grad_buffer (w, h, gx, gy));
      fail_unless (out != NULL);
      fail_unless (gst_buffer_map (out, &m, GST_MAP_READ));
      fail_unless_equals_uint64 (m.size, nv * sizeof (float));
      g_snprintf (what, sizeof what, "renegotiated %dx%d frame %d", w, h, k);
      compare ((const float *) m.data, ref, nv, what);
      gst_buffer_unmap (out, &m);
      gst_buffer_unref (out);
    }
    g_free (gx);
    g_free (gy);
    g_free (ref);
  }
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* A method chosen while PLAYING is prepared beside the stream: frames keep
 * coming from the old solver (the exact dgp plane), then the new method's
 * output appears (fc bends a plane at the borders, so it differs). */
GST_START_TEST (test_method_switch_takes_effect)
{
  int w = 64, h = 48, frames = 0, switched = -1;
  GstHarness *hs = gst_harness_new ("sfgblend");
  gst_harness_set_src_caps (hs, grad_caps (w, h));
  gst_buffer_unref (gst_harness_push_and_pull (hs, plane_buffer (w, h, 0.3f,
              0.2f)));
  gst_util_set_object_arg (G_OBJECT (hs->element), "method", "fc");
  for (frames = 0; frames < 200 && switched < 0; frames++) {
    GstBuffer *out = gst_harness_push_and_pull (hs, plane_buffer (w, h, 0.3f,
            0.2f));
    GstMapInfo m;
    double mean = 0.0, worst = 0.0;
    size_t nx = w + 1, n = nx * (h + 1);
    gst_buffer_map (out, &m, GST_MAP_READ);
    for (size_t v = 0; v < n; v++)
      mean += 0.3 * (v % nx) + 0.2 * (v / nx);
    mean /= n;
    for (size_t v = 0; v < n; v++)
      worst = fmax (worst, fabs (((float *) m.data)[v] - (0.3 * (v % nx) +
                  0.2 * (v / nx) - mean)));
    gst_buffer_unmap (out, &m);
    gst_buffer_unref (out);
    if (worst > 0.1)
      switched = frames;        /* not the plane: fc is running */
    else
      fail_unless (worst < 1e-3, "frame %d is neither method (%g)", frames,
          worst);
    if (switched < 0)
      g_usleep (10000);         /* give the solver worker a moment */
  }
  g_print ("method switch: fc output from frame %d after the change\n",
      switched);
  fail_unless (switched >= 0, "fc never took over");
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* odd and degenerate sizes, every method that is exact on planes */
GST_START_TEST (test_sizes_planes)
{
  static const int sizes[][2] = { {1, 1}, {1, 5}, {5, 1}, {2, 3}, {37, 23} };
  static const char *const methods[] = { "dgp", "poisson" };
  for (guint s = 0; s < G_N_ELEMENTS (sizes); s++)
    for (guint m = 0; m < G_N_ELEMENTS (methods); m++) {
      int w = sizes[s][0], h = sizes[s][1];
      GstHarness *hs = gst_harness_new ("sfgblend");
      GstBuffer *out;
      gst_util_set_object_arg (G_OBJECT (hs->element), "method", methods[m]);
      gst_harness_set_src_caps (hs, grad_caps (w, h));
      out = gst_harness_push_and_pull (hs, plane_buffer (w, h, 0.7f, -0.3f));
      fail_unless (out != NULL);
      check_plane (out, w, h, 0.7, -0.3, 1.0);
      gst_buffer_unref (out);
      gst_harness_teardown (hs);
    }
}
GST_END_TEST;

/* method and height-scale changed while PLAYING */
GST_START_TEST (test_properties_while_playing)
{
  int w = 48, h = 32;
  GstHarness *hs = gst_harness_new ("sfgblend");
  GstBuffer *out;
  gint method;
  gdouble scale;

  g_object_get (hs->element, "method", &method, "height-scale", &scale, NULL);
  fail_unless_equals_int (method, 0);
  fail_unless (scale == 1.0);
  gst_harness_set_src_caps (hs, grad_caps (w, h));
  out = gst_harness_push_and_pull (hs, plane_buffer (w, h, 0.3f, 0.2f));
  check_plane (out, w, h, 0.3, 0.2, 1.0);
  gst_buffer_unref (out);

  gst_util_set_object_arg (G_OBJECT (hs->element), "method", "poisson");
  g_object_set (hs->element, "height-scale", -2.5, NULL);
  out = gst_harness_push_and_pull (hs, plane_buffer (w, h, 0.3f, 0.2f));
  check_plane (out, w, h, 0.3, 0.2, -2.5);
  gst_buffer_unref (out);

  /* fc runs (not exact on a plane: periodic), output finite, zero mean */
  gst_util_set_object_arg (G_OBJECT (hs->element), "method", "fc");
  out = gst_harness_push_and_pull (hs, plane_buffer (w, h, 0.0f, 0.0f));
  {
    GstMapInfo m;
    gst_buffer_map (out, &m, GST_MAP_READ);
    for (size_t v = 0; v < m.size / 4; v++)
      fail_unless (((float *) m.data)[v] == 0.0f);
    gst_buffer_unmap (out, &m);
  }
  gst_buffer_unref (out);

  gst_util_set_object_arg (G_OBJECT (hs->element), "method", "dgp");
  g_object_set (hs->element, "height-scale", 1.0, NULL);
  out = gst_harness_push_and_pull (hs, plane_buffer (w, h, -0.1f, 0.4f));
  check_plane (out, w, h, -0.1, 0.4, 1.0);
  gst_buffer_unref (out);
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* all facets missing: all NaN, and the stream goes on */
GST_START_TEST (test_all_missing)
{
  int w = 16, h = 8;
  GstHarness *hs = gst_harness_new ("sfgblend");
  GstBuffer *out;
  GstMapInfo m;
  gst_harness_set_src_caps (hs, grad_caps (w, h));
  out = gst_harness_push_and_pull (hs, plane_buffer (w, h, NAN, 0.0f));
  gst_buffer_map (out, &m, GST_MAP_READ);
  fail_unless_equals_uint64 (m.size, (gsize) (w + 1) * (h + 1) * 4);
  for (size_t v = 0; v < m.size / 4; v++)
    fail_unless (isnan (((float *) m.data)[v]));
  gst_buffer_unmap (out, &m);
  gst_buffer_unref (out);
  out = gst_harness_push_and_pull (hs, plane_buffer (w, h, 1.0f, 0.0f));
  check_plane (out, w, h, 1.0, 0.0, 1.0);
  gst_buffer_unref (out);
  gst_harness_teardown (hs);
}
GST_END_TEST;

/* a size the solver cannot hold: an error message naming it, no crash */
GST_START_TEST (test_plan_failure_is_an_error)
{
  GstHarness *hs = gst_harness_new ("sfgblend");
  GstBus *bus = gst_bus_new ();
  GstMessage *msg;
  GError *err = NULL;
  gst_element_set_bus (hs->element, bus);
  gst_harness_set_src_caps (hs, grad_caps (32766, 32766));
  fail_if (gst_harness_push (hs, plane_buffer (4, 4, 0, 0)) == GST_FLOW_OK);
  msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ERROR);
  fail_unless (msg != NULL);
  gst_message_parse_error (msg, &err, NULL);
  fail_unless (strstr (err->message, "32766x32766") != NULL, "%s",
      err->message);
  g_error_free (err);
  gst_message_unref (msg);
  gst_element_set_bus (hs->element, NULL);
  gst_object_unref (bus);
  gst_harness_teardown (hs);
}
GST_END_TEST;

static Suite *
sfgblend_suite (void)
{
  Suite *s = suite_create ("sfgblend");
  TCase *tc = tcase_create ("element");
  tcase_set_timeout (tc, 600);
  SR_GST_ADD_TESTS (tc, test_renegotiation, test_sizes_planes,
      test_properties_while_playing, test_all_missing,
      test_plan_failure_is_an_error, test_renegotiation_holes,
      test_method_switch_takes_effect);
  suite_add_tcase (s, tc);
  tc = tcase_create ("exact");
  tcase_set_timeout (tc, 600);
  SR_GST_ADD_TESTS (tc, test_exact_128x96, test_exact_640x480);
  suite_add_tcase (s, tc);
  return s;
}

GST_CHECK_MAIN (sfgblend);
