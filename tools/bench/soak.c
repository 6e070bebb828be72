/* soak.c: skinsoak, a long run of the whole chain with the sim haptic
 * device, watching resident memory and counting frames in and out.
 *
 *   skinsoak [--frames N] [--width W] [--height H] [--every K]
 *            [--max-slope KIB] [--quiet]
 *
 * skintestsrc (N frames of W x H, default 10000 of 64x48) -> skinstretch ->
 * bilateral -> sobelgrad -> sfgblend -> roughness -> tee -> { fakesink,
 * hapticsink device=sim }, with queues between the stages. Every K frames
 * (default 100) out of roughness the resident set size is read from
 * /proc/self/statm. At EOS it prints the counts, the RSS samples' range,
 * and the RSS slope in KiB per 1000 frames: the least-squares line over the
 * second half of the samples (the first half holds the warm-up: pools,
 * per-size work, the registry). Exit status 0 when every frame that went in
 * came out, the source gave N frames, no error reached the bus, and the
 * slope is at most --max-slope (when given); 1 otherwise. See
 * docs/reliability.md. */
#include <gst/gst.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
  gint in, out;
  guint every;
  GArray *frame, *rss;          /* samples: frame index, KiB */
} Soak;

static double
rss_kib (void)
{
  long pages_total = 0, pages_res = 0;
  FILE *f = fopen ("/proc/self/statm", "r");
  if (!f)
    return -1.0;
  if (fscanf (f, "%ld %ld", &pages_total, &pages_res) != 2)
    pages_res = -1;
  fclose (f);
  return pages_res * (sysconf (_SC_PAGESIZE) / 1024.0);
}

static GstPadProbeReturn
in_probe (GstPad * pad, GstPadProbeInfo * info, gpointer user)
{
  Soak *s = user;
  g_atomic_int_inc (&s->in);
  return GST_PAD_PROBE_OK;
}

static GstPadProbeReturn
out_probe (GstPad * pad, GstPadProbeInfo * info, gpointer user)
{
  Soak *s = user;
  gint n = g_atomic_int_add (&s->out, 1) + 1;
  if (n % s->every == 0) {
    double r = rss_kib ();
    double fn = n;
    g_array_append_val (s->frame, fn);
    g_array_append_val (s->rss, r);
  }
  return GST_PAD_PROBE_OK;
}

static void
probe (GstElement * pipe, const gchar * name, GstPadProbeCallback cb,
    Soak * s)
{
  GstElement *e = gst_bin_get_by_name (GST_BIN (pipe), name);
  GstPad *p = gst_element_get_static_pad (e, "src");
  gst_pad_add_probe (p, GST_PAD_PROBE_TYPE_BUFFER, cb, s, NULL);
  gst_object_unref (p);
  gst_object_unref (e);
}

/* least-squares slope of y on x over samples [from, n) */
static double
slope (const double *x, const double *y, guint from, guint n)
{
  double mx = 0, my = 0, sxx = 0, sxy = 0;
  guint k, m = n - from;
  if (m < 2)
    return 0.0;
  for (k = from; k < n; k++) {
    mx += x[k];
    my += y[k];
  }
  mx /= m;
  my /= m;
  for (k = from; k < n; k++) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  return sxx > 0 ? sxy / sxx : 0.0;
}

int
main (int argc, char **argv)
{
  gint frames = 10000, width = 64, height = 48;
  guint every = 100;
  gdouble max_slope = -1.0;
  gboolean quiet = FALSE;
  GOptionEntry entries[] = {
    {"frames", 0, 0, G_OPTION_ARG_INT, &frames, "Frames to run (10000)", "N"},
    {"width", 0, 0, G_OPTION_ARG_INT, &width, "Frame width (64)", "W"},
    {"height", 0, 0, G_OPTION_ARG_INT, &height, "Frame height (48)", "H"},
    {"every", 0, 0, G_OPTION_ARG_INT, &every, "Frames between RSS samples "
          "(100)", "K"},
    {"max-slope", 0, 0, G_OPTION_ARG_DOUBLE, &max_slope, "Fail when the RSS "
          "slope exceeds this many KiB per 1000 frames", "KIB"},
    {"quiet", 'q', 0, G_OPTION_ARG_NONE, &quiet, "Only the summary", NULL},
    {NULL}
  };
  GOptionContext *ctx = g_option_context_new ("- soak the skinrough chain");
  GError *err = NULL;
  GstElement *pipe;
  GstMessage *m;
  gchar *desc;
  Soak s = { 0 };
  gboolean ok = TRUE;
  double sl, t0, t1;
  guint n;

  g_option_context_add_main_entries (ctx, entries, NULL);
  g_option_context_add_group (ctx, gst_init_get_option_group ());
  if (!g_option_context_parse (ctx, &argc, &argv, &err)) {
    fprintf (stderr, "skinsoak: %s\n", err->message);
    return 2;
  }
  g_option_context_free (ctx);
  if (frames < 1 || width < 2 || height < 2 || every < 1) {
    fprintf (stderr, "skinsoak: --frames must be >= 1, --width and --height "
        ">= 2, --every >= 1\n");
    return 2;
  }
#ifdef SR_BUILD_PLUGIN_DIR
  if (!gst_registry_check_feature_version (gst_registry_get (), "skinstretch",
          1, 0, 0))
    gst_registry_scan_path (gst_registry_get (), SR_BUILD_PLUGIN_DIR);
#endif
  s.every = every;
  s.frame = g_array_new (FALSE, FALSE, sizeof (double));
  s.rss = g_array_new (FALSE, FALSE, sizeof (double));

  desc = g_strdup_printf ("skintestsrc num-buffers=%d motion=1 ! "
      "video/x-raw, width=%d, height=%d, framerate=30/1 ! identity name=in ! "
      "skinstretch ! queue ! bilateral ! queue ! sobelgrad ! queue ! "
      "sfgblend ! queue ! roughness ! application/x-skinfield, kind=surface ! "
      "tee name=t ! queue ! identity name=out ! fakesink sync=false "
      "t. ! queue ! hapticsink device=sim sync=false", frames, width, height);
  pipe = gst_parse_launch (desc, &err);
  if (!pipe || err) {
    fprintf (stderr, "skinsoak: cannot build the pipeline: %s\n",
        err ? err->message : "unknown error");
    return 2;
  }
  probe (pipe, "in", in_probe, &s);
  probe (pipe, "out", out_probe, &s);

  t0 = g_get_monotonic_time () * 1e-6;
  gst_element_set_state (pipe, GST_STATE_PLAYING);
  m = gst_bus_timed_pop_filtered (GST_ELEMENT_BUS (pipe), GST_CLOCK_TIME_NONE,
      GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
  t1 = g_get_monotonic_time () * 1e-6;
  if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_ERROR) {
    gchar *dbg = NULL;
    gst_message_parse_error (m, &err, &dbg);
    fprintf (stderr, "skinsoak: error from %s: %s (%s)\n",
        GST_OBJECT_NAME (m->src), err->message, dbg ? dbg : "");
    g_clear_error (&err);
    g_free (dbg);
    ok = FALSE;
  }
  gst_message_unref (m);
  gst_element_set_state (pipe, GST_STATE_NULL);
  gst_object_unref (pipe);
  g_free (desc);

  n = s.rss->len;
  if (!quiet)
    for (guint k = 0; k < n; k++)
      printf ("frame %6.0f rss %9.0f KiB\n", g_array_index (s.frame, double,
              k), g_array_index (s.rss, double, k));
  sl = slope ((double *) s.frame->data, (double *) s.rss->data, n / 2, n) *
      1000.0;
  printf ("frames: %d in, %d out (asked %d) in %.1f s\n", s.in, s.out, frames,
      t1 - t0);
  if (n)
    printf ("rss: first sample %.0f KiB, last %.0f KiB, %u samples\n",
        g_array_index (s.rss, double, 0), g_array_index (s.rss, double, n - 1),
        n);
  printf ("rss slope: %.2f KiB per 1000 frames (least squares over the "
      "second half)\n", sl);
  if (s.in != frames || s.out != s.in) {
    printf ("FAIL: frames lost\n");
    ok = FALSE;
  }
#if defined(__SANITIZE_ADDRESS__)
  /* AddressSanitizer's quarantine keeps freed memory resident (up to
   * 256 MB): the RSS slope measures the quarantine, not the program */
  if (max_slope >= 0.0)
    printf ("AddressSanitizer build: the slope limit is not applied\n");
  max_slope = -1.0;
#endif
  if (max_slope >= 0.0 && sl > max_slope) {
    printf ("FAIL: the slope exceeds %.1f KiB per 1000 frames\n", max_slope);
    ok = FALSE;
  }
  g_array_unref (s.frame);
  g_array_unref (s.rss);
  return ok ? 0 : 1;
}
