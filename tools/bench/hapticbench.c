/* hapticbench.c: skinhapticbench, the servo timing of hapticsink while a
 * video pipeline runs at full speed (docs/haptics.md, "Measured figures").
 *
 *   skinhapticbench [--seconds S] [--size WxH] [--priority P] [--rate HZ]
 *                   [--spin US] [--verbose]
 *                   [--pipeline "DESC ending in hapticsink name=hs ..."]
 *   skinhapticbench --baseline [--seconds S] [--priority P] [--rate HZ]
 *       the same absolute-deadline loop with no work and no GStreamer: what
 *       the machine itself allows
 *
 * Default pipeline: videotestsrc pattern=ball ! WxH ! skinstretch !
 * bilateral ! sobelgrad ! sfgblend ! roughness ! hapticsink device=sim.
 * Prints frames per second, the achieved servo rate, missed deadlines
 * (ticks late by more than one period) and their fraction, from the
 * sink's 'haptic-stats' messages. */
#include <gst/gst.h>
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <time.h>
#include <stdlib.h>
#include <string.h>

static guint64 frames;

static GstPadProbeReturn
count_frame (GstPad * pad, GstPadProbeInfo * info, gpointer user)
{
  g_atomic_pointer_add (&frames, 1);
  return GST_PAD_PROBE_OK;
}

typedef struct {
  guint64 ticks, missed, skipped, windows;
  gdouble max_late_us, worst_window, peak, min_rate, sum_rate;
} Totals;

static gboolean verbose;

static void
take_stats (GstMessage * m, Totals * t)
{
  const GstStructure *s = gst_message_get_structure (m);
  gdouble late_us, frac, peak, rate;
  gboolean final = FALSE;
  if (!s || !gst_structure_has_name (s, "haptic-stats"))
    return;
  gst_structure_get_boolean (s, "final", &final);
  if (verbose) {
    gchar *str = gst_structure_to_string (s);
    fprintf (stderr, "%s\n", str);
    g_free (str);
  }
  gst_structure_get_uint64 (s, "ticks", &t->ticks);
  gst_structure_get_uint64 (s, "missed-deadlines", &t->missed);
  gst_structure_get_uint64 (s, "skipped-deadlines", &t->skipped);
  if (gst_structure_get_double (s, "max-lateness", &late_us))
    t->max_late_us = MAX (t->max_late_us, late_us);
  if (gst_structure_get_double (s, "late-fraction", &frac))
    t->worst_window = MAX (t->worst_window, frac);
  if (gst_structure_get_double (s, "peak-force", &peak))
    t->peak = MAX (t->peak, peak);
  /* full one-second windows only (the last one at stop is partial) */
  if (!final && gst_structure_get_double (s, "rate", &rate) && rate > 0.0) {
    t->min_rate = t->windows == 0 ? rate : MIN (t->min_rate, rate);
    t->sum_rate += rate;
    t->windows++;
  }
}

/* An empty servo: clock_nanosleep on absolute deadlines, counting ticks
 * late by more than one period, skipping as hapticsink does. */
static int
baseline (gdouble seconds, gint priority, gint rate, gint spin)
{
  const gint64 period = 1000000000 / rate;
  struct timespec ts;
  gint64 start, deadline, now, max_late = 0;
  guint64 n = 0, ticks = 0, missed = 0, skipped = 0;
  if (priority > 0) {
    struct sched_param sp = { 0 };
    sp.sched_priority = priority;
    if (pthread_setschedparam (pthread_self (), SCHED_FIFO, &sp) != 0)
      fprintf (stderr, "skinhapticbench: no SCHED_FIFO %d\n", priority);
  }
  clock_gettime (CLOCK_MONOTONIC, &ts);
  start = deadline = (gint64) ts.tv_sec * 1000000000 + ts.tv_nsec;
  do {
    gint64 wake = deadline - (gint64) spin * 1000;
    struct timespec d = { wake / 1000000000, wake % 1000000000 };
    while (clock_nanosleep (CLOCK_MONOTONIC, TIMER_ABSTIME, &d, NULL) ==
        EINTR);
    do {
      clock_gettime (CLOCK_MONOTONIC, &ts);
      now = (gint64) ts.tv_sec * 1000000000 + ts.tv_nsec;
    } while (now < deadline);
    if (now - deadline > period)
      missed++;
    max_late = MAX (max_late, now - deadline);
    ticks++;
    n++;
    deadline = start + (gint64) n * period;
    if (now - deadline >= period) {
      guint64 k = (guint64) ((now - start) / period) + 1;
      skipped += k - n;
      n = k;
      deadline = start + (gint64) n * period;
    }
  } while (now - start < (gint64) (seconds * 1e9));
  printf ("{\"baseline\": true, \"spin\": %d, \"seconds\": %.2f, "
      "\"priority\": %d, \"servo_rate\": %.1f, \"ticks\": %" G_GUINT64_FORMAT ", \"missed\": %"
      G_GUINT64_FORMAT ", \"late_fraction\": %.5f, \"skipped\": %"
      G_GUINT64_FORMAT ", \"max_lateness_us\": %.0f}\n", spin, seconds,
      priority, ticks / seconds, ticks, missed, ticks ? (gdouble) missed / ticks : 0.0,
      skipped, max_late * 1e-3);
  return 0;
}

int
main (int argc, char **argv)
{
  gboolean base = FALSE;
  gdouble seconds = 10.0;
  gint w = 640, h = 480, priority = 50, rate = 1000, spin = 0;
  const gchar *desc_opt = NULL;
  gchar *desc;
  GError *err = NULL;
  GstElement *pipe, *hs;
  GstBus *bus;
  GstPad *pad;
  Totals t = { 0 };
  gint64 t0, t1;
  gboolean ok = TRUE;

  for (int i = 1; i < argc; i++) {
    const gchar *a = argv[i];
    if (!strcmp (a, "--seconds") && i + 1 < argc)
      seconds = g_ascii_strtod (argv[++i], NULL);
    else if (!strcmp (a, "--size") && i + 1 < argc) {
      if (sscanf (argv[++i], "%dx%d", &w, &h) != 2 || w < 1 || h < 1) {
        fprintf (stderr, "skinhapticbench: --size wants WxH\n");
        return 2;
      }
    } else if (!strcmp (a, "--priority") && i + 1 < argc)
      priority = atoi (argv[++i]);
    else if (!strcmp (a, "--rate") && i + 1 < argc)
      rate = atoi (argv[++i]);
    else if (!strcmp (a, "--spin") && i + 1 < argc)
      spin = atoi (argv[++i]);
    else if (!strcmp (a, "--pipeline") && i + 1 < argc)
      desc_opt = argv[++i];
    else if (!strcmp (a, "--baseline"))
      base = TRUE;
    else if (!strcmp (a, "--verbose"))
      verbose = TRUE;
    else {
      fprintf (stderr, "usage: skinhapticbench [--seconds S] [--size WxH] "
          "[--priority P] [--rate HZ] [--spin US] [--pipeline DESC] "
          "[--baseline] [--verbose]\n");
      return 2;
    }
  }
  if (base)
    return baseline (seconds, priority, rate, spin);
#ifdef SR_BUILD_PLUGIN_DIR
  g_setenv ("GST_PLUGIN_PATH_1_0", SR_BUILD_PLUGIN_DIR, FALSE);
#endif
  gst_init (NULL, NULL);

  if (desc_opt)
    desc = g_strdup (desc_opt);
  else
    desc = g_strdup_printf ("videotestsrc pattern=ball ! "
        "video/x-raw,width=%d,height=%d ! skinstretch ! bilateral ! "
        "sobelgrad ! sfgblend ! roughness ! hapticsink name=hs device=sim "
        "priority=%d rate=%d spin=%d", w, h, priority, rate, spin);
  pipe = gst_parse_launch (desc, &err);
  if (!pipe) {
    fprintf (stderr, "skinhapticbench: %s\n", err->message);
    return 1;
  }
  hs = gst_bin_get_by_name (GST_BIN (pipe), "hs");
  if (!hs) {
    fprintf (stderr, "skinhapticbench: the pipeline needs a hapticsink "
        "named hs\n");
    return 2;
  }
  pad = gst_element_get_static_pad (hs, "sink");
  gst_pad_add_probe (pad, GST_PAD_PROBE_TYPE_BUFFER, count_frame, NULL, NULL);
  gst_object_unref (pad);

  bus = gst_element_get_bus (pipe);
  gst_element_set_state (pipe, GST_STATE_PLAYING);
  t0 = g_get_monotonic_time ();
  while (g_get_monotonic_time () - t0 < (gint64) (seconds * 1e6)) {
    GstMessage *m = gst_bus_timed_pop (bus, 100 * GST_MSECOND);
    if (!m)
      continue;
    if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_ERROR) {
      GError *e = NULL;
      gst_message_parse_error (m, &e, NULL);
      fprintf (stderr, "skinhapticbench: %s\n", e->message);
      g_clear_error (&e);
      ok = FALSE;
      gst_message_unref (m);
      break;
    }
    if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_EOS) {
      gst_message_unref (m);
      break;
    }
    if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_ELEMENT)
      take_stats (m, &t);
    gst_message_unref (m);
  }
  t1 = g_get_monotonic_time ();
  /* READY stops the servo, which posts its totals; NULL would flush them */
  gst_element_set_state (pipe, GST_STATE_READY);
  {
    GstMessage *m;
    while ((m = gst_bus_pop (bus))) {
      if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_ELEMENT)
        take_stats (m, &t);
      gst_message_unref (m);
    }
  }
  gst_element_set_state (pipe, GST_STATE_NULL);
  {
    gdouble el = (t1 - t0) * 1e-6;
    printf ("{\"spin\": %d, \"seconds\": %.2f, \"size\": \"%dx%d\", "
        "\"priority\": %d, \"fps\": %.2f, \"servo_rate\": %.1f, \"ticks\": %" G_GUINT64_FORMAT
        ", \"missed\": %" G_GUINT64_FORMAT ", \"late_fraction\": %.5f, "
        "\"skipped\": %" G_GUINT64_FORMAT ", \"worst_window_late_fraction\": "
        "%.5f, \"min_window_rate\": %.1f, \"max_lateness_us\": %.0f, "
        "\"peak_force\": %.3f}\n", spin, el, w, h, priority, frames / el,
        t.windows ? t.sum_rate / t.windows : 0.0, t.ticks, t.missed,
        t.ticks ? (gdouble) t.missed / t.ticks : 0.0, t.skipped,
        t.worst_window, t.min_rate, t.max_late_us, t.peak);
  }
  gst_object_unref (bus);
  gst_object_unref (hs);
  gst_object_unref (pipe);
  g_free (desc);
  return ok ? 0 : 1;
}
