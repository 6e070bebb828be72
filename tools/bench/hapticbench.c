/* hapticbench.c: skinhapticbench, the timing of the haptic servo runtime
 * (core/haptics/servo.h) while a video pipeline runs, and its
 * glass-to-force latency (docs/haptics.md, "Measured figures").
 *
 *   skinhapticbench [--seconds S] [--size WxH] [--priority P] [--rate HZ]
 *                   [--spin US] [--cpu N] [--live [--fps F]] [--encoder]
 *                   [--no-sync]
 *                   [--verbose] [--pipeline "DESC with hapticsink name=hs"]
 *       a pipeline into hapticsink device=sim with its default properties
 *       (priority, spin, cpu: only when given). Default: videotestsrc
 *       pattern=ball ! WxH ! skinstretch ! bilateral ! sobelgrad ! sfgblend
 *       ! roughness ! hapticsink. --live: skintestsrc is-live=true at F fps
 *       (30)
 *       with queues between the stages, as tools/main-job.sh runs it;
 *       --encoder adds its tee to x264enc (--encoder-props, default
 *       "speed-preset=veryfast tune=zerolatency") ! fakesink, which syncs
 *       to the clock with --encoder-sync (then the encoder's latency is
 *       the pipeline's).
 *   skinhapticbench --baseline [--seconds S] [--priority P] [--rate HZ]
 *                   [--spin US] [--cpu N]
 *       the servo runtime itself on the sim device, no GStreamer and no
 *       surface: what the machine allows.
 *
 * Prints one JSON line: frames per second (and frames) at hapticsink,
 * the latency the pipeline configured, the process CPU a frame, achieved
 * servo rate, ticks,
 * missed deadlines (late by more than one period) and their fraction,
 * skipped deadlines, the worst window, and the glass-to-force latency
 * (capture time to the first servo tick using the frame: median and p95
 * over the whole run, from the sink's last 'haptic-stats' message). */
#include <gst/gst.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "benchutil.h"
#include "haptics/servo.h"

static guint64 frames;
static gboolean verbose;

/* CPU time of the process (all threads), s */
static double
cpu_s (void)
{
  struct rusage ru;
  getrusage (RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
      (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

static GstPadProbeReturn
count_frame (GstPad * pad, GstPadProbeInfo * info, gpointer user)
{
  g_atomic_pointer_add (&frames, 1);
  return GST_PAD_PROBE_OK;
}

typedef struct {
  guint64 ticks, missed, skipped, windows, lat_frames;
  gdouble max_late_us, worst_window, peak, min_rate, sum_rate;
  gdouble lat_median, lat_p95;
  gboolean realtime;
  gint priority;
} Totals;

static void
take_window (Totals * t, gboolean final, gdouble rate, gdouble late_us,
    gdouble frac, gdouble peak)
{
  t->max_late_us = MAX (t->max_late_us, late_us);
  t->worst_window = MAX (t->worst_window, frac);
  t->peak = MAX (t->peak, peak);
  /* full one-second windows only (the last one at stop is partial) */
  if (!final && rate > 0.0) {
    t->min_rate = t->windows == 0 ? rate : MIN (t->min_rate, rate);
    t->sum_rate += rate;
    t->windows++;
  }
}

static void
take_stats (GstMessage * m, Totals * t)
{
  const GstStructure *s = gst_message_get_structure (m);
  gdouble late_us = 0, frac = 0, peak = 0, rate = 0;
  gboolean final = FALSE;
  if (!s || !gst_structure_has_name (s, "haptic-stats"))
    return;
  if (verbose) {
    gchar *str = gst_structure_to_string (s);
    fprintf (stderr, "%s\n", str);
    g_free (str);
  }
  gst_structure_get_boolean (s, "final", &final);
  gst_structure_get_uint64 (s, "ticks", &t->ticks);
  gst_structure_get_uint64 (s, "missed-deadlines", &t->missed);
  gst_structure_get_uint64 (s, "skipped-deadlines", &t->skipped);
  gst_structure_get_uint64 (s, "total-latency-frames", &t->lat_frames);
  gst_structure_get_double (s, "total-latency-median", &t->lat_median);
  gst_structure_get_double (s, "total-latency-p95", &t->lat_p95);
  gst_structure_get_boolean (s, "realtime", &t->realtime);
  gst_structure_get_int (s, "priority", &t->priority);
  gst_structure_get_double (s, "max-lateness", &late_us);
  gst_structure_get_double (s, "late-fraction", &frac);
  gst_structure_get_double (s, "peak-force", &peak);
  gst_structure_get_double (s, "rate", &rate);
  take_window (t, final, rate, late_us, frac, peak);
}

/* ---- baseline: the runtime on the sim device, no pipeline --------------- */

typedef struct {
  GMutex lock;
  Totals t;
} Baseline;

static void
on_event (void *user, const SrServoEvent * ev)
{
  Baseline *b = user;
  if (ev->type == SR_SERVO_EV_RT_REFUSED)
    fprintf (stderr, "skinhapticbench: %s\n", ev->message);
  if (ev->type != SR_SERVO_EV_STATS)
    return;
  g_mutex_lock (&b->lock);
  b->t.ticks = ev->stats->ticks;
  b->t.missed = ev->stats->missed;
  b->t.skipped = ev->stats->skipped;
  b->t.realtime = ev->stats->realtime;
  b->t.priority = ev->stats->priority;
  take_window (&b->t, ev->stats->final, ev->stats->rate,
      ev->stats->max_lateness_us, ev->stats->late_fraction,
      ev->stats->peak_force);
  g_mutex_unlock (&b->lock);
}

static int
baseline (const SrServoConfig * cfg, gdouble seconds)
{
  SrHapticDevice *dev = sr_haptic_device_new_sim (NULL);
  SrHapticParams p;
  SrServo *s;
  SrError err;
  Baseline b;
  double t0;

  memset (&b, 0, sizeof b);
  g_mutex_init (&b.lock);
  sr_haptic_params_init (&p);
  if (!dev || sr_haptic_device_open (dev) != SR_OK) {
    fprintf (stderr, "skinhapticbench: no sim device\n");
    return 1;
  }
  s = sr_servo_start (dev, NULL, NULL, cfg, &p, on_event, &b, &err);
  if (!s) {
    fprintf (stderr, "skinhapticbench: %s\n", err.msg);
    sr_haptic_device_free (dev);
    return 1;
  }
  sr_servo_set_playing (s, true);
  t0 = sr_bench_now_ms ();
  usleep ((useconds_t) (seconds * 1e6));
  sr_servo_stop (s);
  seconds = (sr_bench_now_ms () - t0) * 1e-3;
  sr_haptic_device_free (dev);
  printf ("{\"baseline\": true, \"spin\": %u, \"seconds\": %.2f, "
      "\"priority\": %d, \"realtime\": %s, \"servo_rate\": %.1f, \"ticks\": %"
      G_GUINT64_FORMAT ", \"missed\": %" G_GUINT64_FORMAT ", "
      "\"late_fraction\": %.5f, \"skipped\": %" G_GUINT64_FORMAT ", "
      "\"worst_window_late_fraction\": %.5f, \"max_lateness_us\": %.0f}\n",
      cfg->spin_us, seconds, b.t.priority, b.t.realtime ? "true" : "false",
      b.t.windows ? b.t.sum_rate / b.t.windows : 0.0, b.t.ticks, b.t.missed,
      b.t.ticks ? (gdouble) b.t.missed / b.t.ticks : 0.0, b.t.skipped,
      b.t.worst_window, b.t.max_late_us);
  g_mutex_clear (&b.lock);
  return 0;
}

/* ---- a pipeline into hapticsink ----------------------------------------- */

static const char *enc_props = "speed-preset=veryfast tune=zerolatency";
static gboolean enc_sync;

static gchar *
build_desc (gint w, gint h, gint fps, gboolean live, gboolean encoder,
    const char *hs)
{
  gchar *enc, *d;
  if (!live)
    return g_strdup_printf ("videotestsrc pattern=ball ! "
        "video/x-raw,width=%d,height=%d ! skinstretch ! bilateral ! "
        "sobelgrad ! sfgblend ! roughness ! %s", w, h, hs);
  enc = g_strdup_printf ("t. ! queue ! videoconvert ! x264enc %s ! "
      "fakesink sync=%s", enc_props, enc_sync ? "true" : "false");
  d = g_strdup_printf ("skintestsrc scene=mixed motion=handheld seed=7 "
      "is-live=true ! video/x-raw,format=RGB,width=%d,height=%d,"
      "framerate=%d/1 ! skinstretch ! queue ! bilateral ! queue ! sobelgrad "
      "! queue ! sfgblend ! queue ! roughness scale-mode=fixed ! tee name=t "
      "%s t. ! queue leaky=downstream max-size-buffers=0 max-size-bytes=0 "
      "max-size-time=1000000000 ! %s", w, h, fps,
      encoder ? enc : "", hs);
  g_free (enc);
  return d;
}

int
main (int argc, char **argv)
{
  gboolean base = FALSE, live = FALSE, encoder = FALSE, nosync = FALSE;
  gdouble seconds = 10.0;
  gint w = 640, h = 480, fps = 30;
  SrServoConfig cfg;
  gboolean prio_set = FALSE, spin_set = FALSE, cpu_set = FALSE;
  const gchar *desc_opt = NULL;
  gchar *desc, *hs_desc;
  GError *err = NULL;
  GstElement *pipe, *hs;
  GstBus *bus;
  GstPad *pad;
  Totals t = { 0 };
  double t0, t1, cpu0;
  gboolean ok = TRUE, lat_live = FALSE, lat_done = FALSE;
  GstClockTime lat_min = 0;

  sr_servo_config_init (&cfg);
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
      cfg.priority = atoi (argv[++i]), prio_set = TRUE;
    else if (!strcmp (a, "--fps") && i + 1 < argc)
      fps = atoi (argv[++i]), fps = fps < 1 ? 1 : fps;
    else if (!strcmp (a, "--rate") && i + 1 < argc)
      cfg.rate = (unsigned) atoi (argv[++i]);
    else if (!strcmp (a, "--spin") && i + 1 < argc)
      cfg.spin_us = (unsigned) atoi (argv[++i]), spin_set = TRUE;
    else if (!strcmp (a, "--cpu") && i + 1 < argc)
      cfg.cpu = atoi (argv[++i]), cpu_set = TRUE;
    else if (!strcmp (a, "--pipeline") && i + 1 < argc)
      desc_opt = argv[++i];
    else if (!strcmp (a, "--baseline"))
      base = TRUE;
    else if (!strcmp (a, "--live"))
      live = TRUE;
    else if (!strcmp (a, "--encoder"))
      encoder = TRUE;
    else if (!strcmp (a, "--encoder-props") && i + 1 < argc)
      enc_props = argv[++i];
    else if (!strcmp (a, "--encoder-sync"))
      enc_sync = TRUE;
    else if (!strcmp (a, "--no-sync"))
      nosync = TRUE;
    else if (!strcmp (a, "--verbose"))
      verbose = TRUE;
    else {
      fprintf (stderr, "usage: skinhapticbench [--seconds S] [--size WxH] "
          "[--priority P] [--rate HZ] [--spin US] [--cpu N] [--live] [--fps F] "
          "[--encoder [--encoder-props P] [--encoder-sync]] [--no-sync] "
          "[--pipeline DESC] [--baseline] "
          "[--verbose]\n");
      return 2;
    }
  }
  if (base)
    return baseline (&cfg, seconds);
#ifdef SR_BUILD_PLUGIN_DIR
  g_setenv ("GST_PLUGIN_PATH_1_0", SR_BUILD_PLUGIN_DIR, FALSE);
#endif
  gst_init (NULL, NULL);

  {
    /* default properties, except what was asked for */
    GString *g = g_string_new ("hapticsink name=hs device=sim");
    g_string_append_printf (g, " rate=%u", cfg.rate);
    if (nosync)
      g_string_append (g, " sync=false");
    if (prio_set)
      g_string_append_printf (g, " priority=%d", cfg.priority);
    if (spin_set)
      g_string_append_printf (g, " spin=%u", cfg.spin_us);
    if (cpu_set)
      g_string_append_printf (g, " cpu=%d", cfg.cpu);
    hs_desc = g_string_free (g, FALSE);
  }
  desc = desc_opt ? g_strdup (desc_opt) : build_desc (w, h, fps, live,
      encoder, hs_desc);
  if (verbose)
    fprintf (stderr, "%s\n", desc);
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
  cpu0 = cpu_s ();
  gst_element_set_state (pipe, GST_STATE_PLAYING);
  t0 = sr_bench_now_ms ();
  while (sr_bench_now_ms () - t0 < seconds * 1e3) {
    if (!lat_done && sr_bench_now_ms () - t0 > seconds * 1e3 - 500.0) {
      /* the latency the pipeline configured (every sink answers) */
      GstQuery *q = gst_query_new_latency ();
      if (gst_element_query (pipe, q))
        gst_query_parse_latency (q, &lat_live, &lat_min, NULL);
      gst_query_unref (q);
      lat_done = TRUE;
    }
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
    if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_WARNING && verbose) {
      GError *e = NULL;
      gst_message_parse_warning (m, &e, NULL);
      fprintf (stderr, "skinhapticbench: warning: %s\n", e->message);
      g_clear_error (&e);
    }
    if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_EOS) {
      gst_message_unref (m);
      break;
    }
    if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_ELEMENT)
      take_stats (m, &t);
    gst_message_unref (m);
  }
  t1 = sr_bench_now_ms ();
  cpu0 = cpu_s () - cpu0;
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
    gdouble el = (t1 - t0) * 1e-3;
    printf ("{\"live\": %s, \"fps_source\": %d, \"encoder\": %s, \"sync\": %s, \"spin\": %u, "
        "\"seconds\": %.2f, \"size\": \"%dx%d\", \"priority\": %d, "
        "\"realtime\": %s, \"fps\": %.2f, \"servo_rate\": %.1f, \"ticks\": %"
        G_GUINT64_FORMAT ", \"missed\": %" G_GUINT64_FORMAT ", "
        "\"late_fraction\": %.5f, \"skipped\": %" G_GUINT64_FORMAT ", "
        "\"worst_window_late_fraction\": %.5f, \"min_window_rate\": %.1f, "
        "\"max_lateness_us\": %.0f, \"peak_force\": %.3f, "
        "\"latency_frames\": %" G_GUINT64_FORMAT ", \"latency_median_ms\": "
        "%.2f, \"latency_p95_ms\": %.2f, \"frames\": %" G_GUINT64_FORMAT
        ", \"pipeline_latency_ms\": %.2f, \"cpu_ms_per_frame\": %.1f}\n",
        live ? "true" : "false", fps,
        encoder ? "true" : "false", nosync ? "false" : "true", cfg.spin_us,
        el, w, h, t.priority, t.realtime ? "true" : "false", frames / el,
        t.windows ? t.sum_rate / t.windows : 0.0, t.ticks, t.missed,
        t.ticks ? (gdouble) t.missed / t.ticks : 0.0, t.skipped,
        t.worst_window, t.min_rate, t.max_late_us, t.peak, t.lat_frames,
        t.lat_median, t.lat_p95, frames,
        lat_done && lat_live ? lat_min * 1e-6 : 0.0,
        frames ? cpu0 * 1e3 / frames : 0.0);
  }
  gst_object_unref (bus);
  gst_object_unref (hs);
  gst_object_unref (pipe);
  g_free (desc);
  g_free (hs_desc);
  return ok ? 0 : 1;
}
