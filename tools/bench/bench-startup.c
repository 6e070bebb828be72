/* bench-startup: how long a new process takes to bring the annotated chain
 * to its first frame, against one cv::bilateralFilter frame of the same
 * size timed in between (the yardstick docs/performance.md uses).
 *
 *   bench-startup [--size WxH] [--starts N] [--pipeline DESC]
 *
 * Each start is a new process (this program again, with --child), so
 * nothing stays warm in memory between starts but what the system keeps
 * (the page cache, the FFTW wisdom file). The first start runs with an
 * empty cache folder ($XDG_CACHE_HOME pointed at a new temporary folder):
 * no wisdom yet. The later starts ("second starts") reuse that folder, as a
 * user's second launch would. For each start it reports the time from the
 * fork to the first buffer on the sink's pad (what the user waits for),
 * and the part of it from gst_init to that buffer. Between starts, the
 * parent times cv::bilateralFilter (one thread, radius 5, sigma-space 2,
 * sigma-range 0.15) on a frame of the size; the ratio is the second
 * starts' median over the filter's median.
 *
 * The default chain is the one the issue names:
 *   videotestsrc num-buffers=1 ! video/x-raw,width=W,height=H ! skinstretch
 *     ! bilateral ! sobelgrad ! sfgblend ! roughness ! video/x-raw ! fakesink
 */
#include <gst/gst.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "common/cvglue.h"
#include "benchutil.h"

#define MAX_STARTS 64

typedef struct {
  GMutex lock;
  GCond cond;
  double first_ms;              /* monotonic time of the first buffer, 0 */
  int done;                     /* first buffer, error or EOS seen */
  char error[256];
} Child;

static GstPadProbeReturn
on_buffer (GstPad * pad, GstPadProbeInfo * info, gpointer data)
{
  Child *c = data;
  g_mutex_lock (&c->lock);
  if (!c->done) {
    c->first_ms = sr_bench_now_ms ();
    c->done = 1;
    g_cond_signal (&c->cond);
  }
  g_mutex_unlock (&c->lock);
  return GST_PAD_PROBE_REMOVE;
}

static gboolean
on_message (GstBus * bus, GstMessage * msg, gpointer data)
{
  Child *c = data;
  if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR
      || GST_MESSAGE_TYPE (msg) == GST_MESSAGE_EOS) {
    g_mutex_lock (&c->lock);
    if (!c->done) {
      if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR) {
        GError *e = NULL;
        gst_message_parse_error (msg, &e, NULL);
        snprintf (c->error, sizeof c->error, "%s", e ? e->message : "error");
        g_clear_error (&e);
      } else {
        snprintf (c->error, sizeof c->error, "EOS before the first frame");
      }
      c->done = 1;
      g_cond_signal (&c->cond);
    }
    g_mutex_unlock (&c->lock);
  }
  return TRUE;
}

/* The child: gst_init, the pipeline to its first frame; prints
 * "<gst_init ms> <first frame ms>" (monotonic) and exits without tearing
 * the pipeline down. */
static int
child_main (const char *desc)
{
  double t_init = sr_bench_now_ms ();
  GError *e = NULL;
  GstElement *pipe, *sink;
  GstPad *pad;
  GstBus *bus;
  Child c;
  gint64 until;

  gst_init (NULL, NULL);
#ifdef SR_PLUGIN_DIR
  gst_registry_scan_path (gst_registry_get (), SR_PLUGIN_DIR);
#endif
  memset (&c, 0, sizeof c);
  g_mutex_init (&c.lock);
  g_cond_init (&c.cond);
  pipe = gst_parse_launch (desc, &e);
  if (!pipe || e) {
    fprintf (stderr, "bench-startup: the pipeline does not parse: %s\n",
        e ? e->message : "?");
    return 2;
  }
  sink = gst_bin_get_by_name (GST_BIN (pipe), "out");
  if (!sink) {
    fprintf (stderr, "bench-startup: the pipeline has no element named "
        "'out' (the sink whose first buffer is timed)\n");
    return 2;
  }
  pad = gst_element_get_static_pad (sink, "sink");
  gst_pad_add_probe (pad, GST_PAD_PROBE_TYPE_BUFFER, on_buffer, &c, NULL);
  gst_object_unref (pad);
  bus = gst_element_get_bus (pipe);
  gst_bus_enable_sync_message_emission (bus);
  g_signal_connect (bus, "sync-message", G_CALLBACK (on_message), &c);
  gst_object_unref (bus);
  if (gst_element_set_state (pipe, GST_STATE_PLAYING) ==
      GST_STATE_CHANGE_FAILURE) {
    fprintf (stderr, "bench-startup: the pipeline does not start\n");
    return 2;
  }
  until = g_get_monotonic_time () + 120 * G_TIME_SPAN_SECOND;
  g_mutex_lock (&c.lock);
  while (!c.done)
    if (!g_cond_wait_until (&c.cond, &c.lock, until))
      break;
  g_mutex_unlock (&c.lock);
  if (!c.done || c.error[0]) {
    fprintf (stderr, "bench-startup: no first frame: %s\n",
        c.error[0] ? c.error : "timed out after 120 s");
    return 3;
  }
  printf ("%.3f %.3f\n", t_init, c.first_ms);
  fflush (stdout);
  _exit (0);                    /* the first frame is what is timed */
}

/* Runs one start as a child process; returns 0 and the two times. */
static int
one_start (const char *self, const char *desc, const char *cache,
    double *total_ms, double *gst_ms)
{
  int fd[2];
  pid_t pid;
  char buf[128];
  ssize_t n;
  size_t got = 0;
  int status;
  double t0, t_init, t_first;

  if (pipe (fd) != 0)
    return -1;
  t0 = sr_bench_now_ms ();
  pid = fork ();
  if (pid < 0)
    return -1;
  if (pid == 0) {
    dup2 (fd[1], 1);
    close (fd[0]);
    close (fd[1]);
    setenv ("XDG_CACHE_HOME", cache, 1);
    execl (self, self, "--child", desc, (char *) NULL);
    _exit (127);
  }
  close (fd[1]);
  while (got < sizeof buf - 1 && (n = read (fd[0], buf + got,
              sizeof buf - 1 - got)) != 0) {
    if (n < 0) {
      if (errno == EINTR)
        continue;
      break;
    }
    got += (size_t) n;
  }
  buf[got] = 0;
  close (fd[0]);
  waitpid (pid, &status, 0);
  if (!WIFEXITED (status) || WEXITSTATUS (status) != 0
      || sscanf (buf, "%lf %lf", &t_init, &t_first) != 2)
    return -1;
  *total_ms = t_first - t0;
  *gst_ms = t_first - t_init;
  return 0;
}

/* One cv::bilateralFilter frame on a textured plane, in ms. */
static double
bilateral_ms (const float *src, float *dst, int w, int h)
{
  double t = sr_bench_now_ms ();
  sr_cv_bilateral_f32 (src, (size_t) w * sizeof (float), dst,
      (size_t) w * sizeof (float), w, h, 5, 0.15, 2.0);
  return sr_bench_now_ms () - t;
}

static void
usage (const char *me)
{
  fprintf (stderr, "usage: %s [--size WxH] [--starts N] [--pipeline DESC]\n"
      "  DESC must name its sink 'out' (default: the annotated chain)\n", me);
}

int
main (int argc, char **argv)
{
  int w = 1280, h = 720, starts = 5;
  const char *desc_arg = NULL;
  char desc[2048], cache[] = "/tmp/bench-startup-XXXXXX";
  double tot[MAX_STARTS], gst[MAX_STARTS], cv[MAX_STARTS], later[MAX_STARTS],
      later_gst[MAX_STARTS];
  float *src, *dst;
  int nl = 0;

  if (argc == 3 && strcmp (argv[1], "--child") == 0)
    return child_main (argv[2]);
  for (int i = 1; i < argc; i++) {
    if (strcmp (argv[i], "--size") == 0 && i + 1 < argc) {
      if (sscanf (argv[++i], "%dx%d", &w, &h) != 2 || w < 8 || h < 8) {
        fprintf (stderr, "%s: --size takes WxH, at least 8x8 (got '%s')\n",
            argv[0], argv[i]);
        return 2;
      }
    } else if (strcmp (argv[i], "--starts") == 0 && i + 1 < argc) {
      starts = atoi (argv[++i]);
      if (starts < 2 || starts > MAX_STARTS) {
        fprintf (stderr, "%s: --starts takes 2 to %d\n", argv[0],
            MAX_STARTS);
        return 2;
      }
    } else if (strcmp (argv[i], "--pipeline") == 0 && i + 1 < argc) {
      desc_arg = argv[++i];
    } else {
      usage (argv[0]);
      return 2;
    }
  }
  if (desc_arg)
    snprintf (desc, sizeof desc, "%s", desc_arg);
  else
    snprintf (desc, sizeof desc, "videotestsrc num-buffers=1 ! "
        "video/x-raw,width=%d,height=%d ! skinstretch ! bilateral ! "
        "sobelgrad ! sfgblend ! roughness ! video/x-raw ! fakesink name=out",
        w, h);
  if (!mkdtemp (cache)) {
    fprintf (stderr, "%s: cannot make a cache folder in /tmp: %s\n", argv[0],
        strerror (errno));
    return 1;
  }
  src = malloc (sizeof (float) * w * h);
  dst = malloc (sizeof (float) * w * h);
  if (!src || !dst)
    return 1;
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++)
      src[j * w + i] = (float) (0.5 + 0.3 * sin (0.05 * i) * cos (0.04 * j) +
          0.1 * sin (0.9 * i + 0.7 * j));
  sr_cv_threads (1);
  bilateral_ms (src, dst, w, h);        /* OpenCV's own first-call set-up */

  printf ("bench-startup %dx%d, %d starts, each a new process; cache %s\n",
      w, h, starts, cache);
  printf ("  chain: %s\n", desc);
  for (int k = 0; k < starts; k++) {
    if (one_start ("/proc/self/exe", desc, cache, &tot[k], &gst[k]) != 0) {
      fprintf (stderr, "%s: start %d failed (run the chain with gst-launch-1.0 "
          "to see why)\n", argv[0], k + 1);
      return 1;
    }
    cv[k] = bilateral_ms (src, dst, w, h);
    printf ("  start %d (%s): first frame %.1f ms after the fork (%.1f ms "
        "after gst_init); cv::bilateralFilter %.1f ms\n", k + 1,
        k == 0 ? "no wisdom" : "second start", tot[k], gst[k], cv[k]);
    if (k > 0) {
      later[nl] = tot[k];
      later_gst[nl++] = gst[k];
    }
  }
  {
    /* rows in the "NAME median X ms p95 Y ms" form skinbench reads */
    double cvm = sr_bench_median (cv, (size_t) starts);
    double lm = sr_bench_median (later, (size_t) nl);
    double lg = sr_bench_median (later_gst, (size_t) nl);
    printf ("  first start to first frame      median %10.3f ms   p95 %10.3f ms"
        "   x%.1f of a bilateral frame\n", tot[0], tot[0], tot[0] / cvm);
    printf ("  second start to first frame     median %10.3f ms   p95 %10.3f ms"
        "   x%.1f of a bilateral frame\n", lm,
        sr_bench_quantile (later, (size_t) nl, 0.95), lm / cvm);
    printf ("  second start, from gst_init     median %10.3f ms   p95 %10.3f ms"
        "   x%.1f\n", lg, sr_bench_quantile (later_gst, (size_t) nl, 0.95),
        lg / cvm);
    printf ("  cv::bilateralFilter frame       median %10.3f ms   p95 %10.3f ms"
        "   one thread, radius 5, sigma 2 / 0.15\n", cvm,
        sr_bench_quantile (cv, (size_t) starts, 0.95));
  }
  {
    char cmd[sizeof cache + 16];
    snprintf (cmd, sizeof cmd, "rm -rf %s", cache);
    if (system (cmd) != 0)
      fprintf (stderr, "%s: could not remove %s\n", argv[0], cache);
  }
  free (src);
  free (dst);
  return 0;
}
