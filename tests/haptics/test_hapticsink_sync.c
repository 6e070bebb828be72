/* test_hapticsink_sync.c: hapticsink with its default properties (sync on)
 * behind a live source and a tee, as the live pipelines run it, watched
 * through a bus watch in a main loop, as an application does:
 *   - the live skintestsrc is paced by the clock and answers the latency
 *     query with one frame period;
 *   - every frame of the source reaches the sink, and the stream takes at
 *     least its own duration (frames are not rendered ahead of the clock);
 *   - the pipeline latency is the source's frame plus the sink's servo
 *     period, at least;
 *   - the statistics of the stream reach the bus before the EOS message,
 *     even when the application goes straight to NULL on EOS, and the final
 *     one of stop reaches it when the application goes to READY first;
 *   - the servo ran at 1000 Hz for as long as the sink was started (ticks
 *     plus skipped deadlines), and the glass-to-force latency is at least
 *     one frame period (a frame leaves the source at the end of its period).
 *
 * Timing bounds are generous on purpose: the machine that runs the suite is
 * shared and often loaded, so upper bounds allow for seconds of
 * scheduling delay, while the lower bounds (pacing, one frame of latency)
 * follow from the clock and hold at any load. */
#include <gst/check/gstcheck.h>
#include <glib/gstdio.h>
#include <math.h>
#include <string.h>

#define FPS 30
#define FRAMES 45
#define PERIOD_MS (1000.0 / FPS)

/* the live chain at a small size (the figures do not depend on it) into a
 * tee: an H.264 branch when x264enc is there, and hapticsink with its
 * defaults behind a leaky queue that holds up to a second */
static GstElement *
live_pipeline (void)
{
  gboolean x264 = gst_registry_check_feature_version (gst_registry_get (),
      "x264enc", 1, 0, 0);
  gchar *d = g_strdup_printf ("skintestsrc name=src is-live=true "
      "num-buffers=%d motion=handheld seed=7 ! video/x-raw,format=RGB,"
      "width=64,height=48,framerate=%d/1 ! skinstretch ! queue ! bilateral "
      "! queue ! sobelgrad ! queue ! sfgblend ! queue ! roughness "
      "scale-mode=fixed ! tee name=t t. ! queue ! %s ! fakesink "
      "t. ! queue leaky=downstream max-size-buffers=0 max-size-bytes=0 "
      "max-size-time=1000000000 ! hapticsink name=hs device=sim", FRAMES,
      FPS, x264 ? "videoconvert ! x264enc speed-preset=ultrafast "
      "tune=zerolatency" : "identity");
  GError *e = NULL;
  GstElement *p = gst_parse_launch (d, &e);
  fail_unless (p != NULL && e == NULL, "%s: %s", d, e ? e->message : "");
  g_free (d);
  return p;
}

static GstPadProbeReturn
count_buffer (GstPad * pad, GstPadProbeInfo * info, gpointer user)
{
  g_atomic_int_inc ((gint *) user);
  return GST_PAD_PROBE_OK;
}

typedef struct {
  GMainLoop *loop;
  gboolean eos, error;
  gdouble t_eos;                /* s, monotonic */
  gdouble t_first;              /* the first one-second window arrived */
  gdouble t_before_stop;        /* just before the state change down */
  gint n_stats, n_final, n_eos_stats;
  gboolean eos_stats_before_eos;
  GstStructure *eos_stats, *final_stats;
  gboolean latency_done;
  gboolean live;
  GstClockTime min_lat, max_lat;
  GstElement *pipe;
} Watch;

static gdouble
now_s (void)
{
  return g_get_monotonic_time () * 1e-6;
}

static gboolean
on_bus (GstBus * bus, GstMessage * m, gpointer data)
{
  Watch *w = data;
  switch (GST_MESSAGE_TYPE (m)) {
    case GST_MESSAGE_ELEMENT:{
      const GstStructure *s = gst_message_get_structure (m);
      gboolean final = FALSE, eos = FALSE;
      if (!s || !gst_structure_has_name (s, "haptic-stats"))
        break;
      w->n_stats++;
      fail_unless (gst_structure_get_boolean (s, "final", &final));
      fail_unless (gst_structure_get_boolean (s, "eos", &eos));
      if (!final && !eos && w->t_first == 0.0)
        w->t_first = now_s ();
      if (final) {
        w->n_final++;
        gst_clear_structure (&w->final_stats);
        w->final_stats = gst_structure_copy (s);
      } else if (eos && !w->eos_stats) {
        w->n_eos_stats++;
        w->eos_stats_before_eos = !w->eos;
        w->eos_stats = gst_structure_copy (s);
      }
      break;
    }
    case GST_MESSAGE_EOS:
      w->eos = TRUE;
      w->t_eos = now_s ();
      g_main_loop_quit (w->loop);
      break;
    case GST_MESSAGE_ERROR:{
      GError *e = NULL;
      gst_message_parse_error (m, &e, NULL);
      GST_ERROR ("error: %s", e->message);
      g_clear_error (&e);
      w->error = TRUE;
      g_main_loop_quit (w->loop);
      break;
    }
    default:
      break;
  }
  return G_SOURCE_CONTINUE;
}

static gboolean
query_latency (gpointer data)
{
  Watch *w = data;
  GstQuery *q = gst_query_new_latency ();
  if (gst_element_query (w->pipe, q)) {
    gst_query_parse_latency (q, &w->live, &w->min_lat, &w->max_lat);
    w->latency_done = TRUE;
  }
  gst_query_unref (q);
  return G_SOURCE_REMOVE;
}

static gboolean
timeout_quit (gpointer data)
{
  Watch *w = data;
  w->error = TRUE;
  g_main_loop_quit (w->loop);
  return G_SOURCE_REMOVE;
}

/* Runs the live stream to EOS under a bus watch; then either NULL at once
 * (via_ready FALSE: the naive application) or READY, the bus, NULL. */
static void
run_stream (Watch * w, gint * frames, gdouble * t_playing, gdouble * t0,
    gdouble * t_stopped, gboolean via_ready)
{
  GstElement *hs;
  GstPad *pad;
  GstBus *bus;
  guint watch, to;

  memset (w, 0, sizeof *w);
  w->pipe = live_pipeline ();
  w->loop = g_main_loop_new (NULL, FALSE);
  hs = gst_bin_get_by_name (GST_BIN (w->pipe), "hs");
  pad = gst_element_get_static_pad (hs, "sink");
  gst_pad_add_probe (pad, GST_PAD_PROBE_TYPE_BUFFER, count_buffer, frames,
      NULL);
  gst_object_unref (pad);
  gst_object_unref (hs);
  bus = gst_element_get_bus (w->pipe);
  watch = gst_bus_add_watch (bus, on_bus, w);

  *t0 = now_s ();
  fail_if (gst_element_set_state (w->pipe, GST_STATE_PLAYING) ==
      GST_STATE_CHANGE_FAILURE);
  *t_playing = now_s ();
  /* the latency is configured once the sinks are PLAYING */
  g_timeout_add (500, query_latency, w);
  to = g_timeout_add_seconds (120, timeout_quit, w);
  g_main_loop_run (w->loop);
  g_source_remove (to);
  fail_if (w->error, "the stream did not reach EOS");

  w->t_before_stop = now_s ();
  if (via_ready) {
    gst_element_set_state (w->pipe, GST_STATE_READY);
    *t_stopped = now_s ();
    while (g_main_context_iteration (NULL, FALSE));
  }
  gst_element_set_state (w->pipe, GST_STATE_NULL);
  if (!via_ready)
    *t_stopped = now_s ();
  while (g_main_context_iteration (NULL, FALSE));

  g_source_remove (watch);
  gst_object_unref (bus);
  gst_object_unref (w->pipe);
  g_main_loop_unref (w->loop);
}

static guint64
u64 (const GstStructure * s, const char *f)
{
  guint64 v = 0;
  fail_unless (gst_structure_get_uint64 (s, f, &v), "no %s", f);
  return v;
}

static gdouble
dbl (const GstStructure * s, const char *f)
{
  gdouble v = -1.0;
  fail_unless (gst_structure_get_double (s, f, &v), "no %s", f);
  return v;
}

/* Every frame reaches the syncing sink, paced by the clock; the latency
 * the pipeline configures covers the source's frame and the servo period;
 * the stream's statistics come before the EOS message although the
 * application goes straight to NULL. */
START_TEST (test_live_all_frames_eos_stats)
{
  Watch w;
  gint frames = 0;
  gdouble t_playing, t0, t_stopped, med, p95;
  guint64 lat_frames;

  run_stream (&w, &frames, &t_playing, &t0, &t_stopped, FALSE);

  /* all frames of the source, none dropped by the queue or the sink */
  fail_unless_equals_int (g_atomic_int_get (&frames), FRAMES);
  /* paced: the last frame leaves the source FRAMES periods after the base
   * time, which the pipeline takes after t0, so the stream cannot end
   * sooner (10 ms for the clock's granularity) */
  fail_unless (w.t_eos - t0 >= FRAMES / (gdouble) FPS - 0.01,
      "EOS %.3f s after the state change", w.t_eos - t0);

  fail_unless (w.latency_done, "no answer to the latency query");
  fail_unless (w.live);
  /* one frame period (source) plus one servo period at 1 kHz (sink) */
  fail_unless (w.min_lat >= GST_SECOND / FPS + GST_MSECOND - 1,
      "min latency %" GST_TIME_FORMAT, GST_TIME_ARGS (w.min_lat));
  fail_unless (w.min_lat < GST_SECOND, "min latency %" GST_TIME_FORMAT,
      GST_TIME_ARGS (w.min_lat));

  /* the EOS statistics, and before the EOS message */
  fail_unless_equals_int (w.n_eos_stats, 1);
  fail_unless (w.eos_stats_before_eos);
  lat_frames = u64 (w.eos_stats, "total-latency-frames");
  /* a frame the servo never saw (two within one tick) gives no sample */
  fail_unless (lat_frames >= 1 && lat_frames <= FRAMES, "%" G_GUINT64_FORMAT
      " latency samples", lat_frames);
  med = dbl (w.eos_stats, "total-latency-median");
  p95 = dbl (w.eos_stats, "total-latency-p95");
  /* a frame leaves the source one period after its capture time; the
   * upper bound allows 2 s of scheduling delay on a loaded machine */
  fail_unless (med >= PERIOD_MS - 0.5 && med <= p95 && p95 < 2000.0,
      "latency median %.2f ms, p95 %.2f ms", med, p95);
  gst_clear_structure (&w.eos_stats);
  gst_clear_structure (&w.final_stats);
}
END_TEST

/* Going to READY first, the final statistics of stop reach the bus watch:
 * one final message, at 1000 Hz for as long as the sink ran. */
START_TEST (test_live_final_stats)
{
  Watch w;
  gint frames = 0;
  gdouble t_playing, t0, t_stopped, rate;
  guint64 ticks, skipped, missed;

  run_stream (&w, &frames, &t_playing, &t0, &t_stopped, TRUE);
  fail_unless_equals_int (g_atomic_int_get (&frames), FRAMES);
  fail_unless_equals_int (w.n_final, 1);
  ticks = u64 (w.final_stats, "ticks");
  skipped = u64 (w.final_stats, "skipped-deadlines");
  missed = u64 (w.final_stats, "missed-deadlines");
  fail_unless (missed <= ticks);
  /* every deadline of the servo's life is a tick or a skipped one. Its
   * first window closed a second after it started, so it started at least
   * 1 s before that message arrived, and it ran until the state change
   * down; it lived at most from the first state change to the end of READY
   * (5 ticks for the edges) */
  fail_unless (w.t_first > 0.0, "no one-second window");
  fail_unless (ticks + skipped >= 0.98 * 1000.0 * (1.0 + w.t_before_stop -
          w.t_first) - 5, "%" G_GUINT64_FORMAT " + %" G_GUINT64_FORMAT
      " deadlines in at least %.3f s", ticks, skipped,
      1.0 + w.t_before_stop - w.t_first);
  fail_unless (ticks + skipped <= 1000.0 * (t_stopped - t0) + 5,
      "%" G_GUINT64_FORMAT " + %" G_GUINT64_FORMAT " deadlines in %.3f s",
      ticks, skipped, t_stopped - t0);
  /* the eos message came first, the final one last */
  fail_unless_equals_int (w.n_eos_stats, 1);
  rate = (gdouble) ticks / (t_stopped - t0);
  GST_INFO ("%" G_GUINT64_FORMAT " ticks, %.1f a second", ticks, rate);
  gst_clear_structure (&w.eos_stats);
  gst_clear_structure (&w.final_stats);
}
END_TEST

static Suite *
hapticsink_sync_suite (void)
{
  Suite *s = suite_create ("hapticsink_sync");
  TCase *tc = tcase_create ("live");
  tcase_set_timeout (tc, 300);
  tcase_add_test (tc, test_live_all_frames_eos_stats);
  tcase_add_test (tc, test_live_final_stats);
  suite_add_tcase (s, tc);
  return s;
}

GST_CHECK_MAIN (hapticsink_sync);
