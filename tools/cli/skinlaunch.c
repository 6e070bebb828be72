/* skinlaunch: runs a gst-launch-1.0 style pipeline and records the
 * statistics the skinrough elements post on the bus:
 *   - every 'roughness' message as one CSV row (--stats FILE),
 *   - every 'haptic-stats' message as one CSV row (--haptic-stats FILE).
 * Ctrl-C sends EOS first, so an MP4 being recorded is finalised; a second
 * Ctrl-C stops at once. Exit status 0 on EOS, 1 on a pipeline error, 2 on
 * bad usage.
 */
#include <gst/gst.h>
#include <glib-unix.h>
#include <stdio.h>
#include <errno.h>
#include <stdlib.h>
#include <unistd.h>

#include "toolio.h"
#include <string.h>

static const char usage[] =
    "NAME\n"
    "    skinlaunch - run a skinrough pipeline and record its statistics\n"
    "\n"
    "SYNOPSIS\n"
    "    skinlaunch [--stats FILE.csv] [--haptic-stats FILE.csv] [--quiet]\n"
    "               PIPELINE-DESCRIPTION\n"
    "\n"
    "DESCRIPTION\n"
    "    Runs PIPELINE-DESCRIPTION exactly as gst-launch-1.0 would (same\n"
    "    syntax, e.g. 'skintestsrc num-buffers=90 ! skinstretch ! ...') until\n"
    "    end of stream, and writes the per-frame statistics that the\n"
    "    roughness element posts as CSV. Run from the build folder, it\n"
    "    loads the plugin built beside it.\n"
    "\n"
    "OPTIONS\n"
    "    --stats FILE\n"
    "        One row per frame and roughness element: element, frame,\n"
    "        timestamp (ns), running_time (ns), duration (ns), mean,\n"
    "        variance, sa, sq, ssk, sku, sz, roi_x, roi_y, roi_width,\n"
    "        roi_height, roi_mean, roi_variance (ROI fields empty when no\n"
    "        region is set). Written to FILE.tmp and renamed at the end, so\n"
    "        FILE is complete whenever it exists.\n"
    "    --haptic-stats FILE\n"
    "        One row per 'haptic-stats' message of hapticsink (about once a\n"
    "        second): element, rate, ticks, missed_deadlines,\n"
    "        late_fraction, peak_force.\n"
    "    --quiet\n"
    "        Print only errors.\n"
    "\n"
    "    Ctrl-C ends the stream cleanly (EOS); a second Ctrl-C aborts.\n"
    "\n"
    "EXIT STATUS\n"
    "    0 at end of stream, 1 on a pipeline error, 2 on bad usage.\n";

typedef struct {
  GMainLoop *loop;
  GstElement *pipeline;
  FILE *stats, *haptic;
  guint64 frames;
  int status;
  gboolean quiet;
  int interrupts;
} App;

static double
get_d (const GstStructure * s, const char *f)
{
  double v = 0;
  gst_structure_get_double (s, f, &v);
  return v;
}

static guint64
get_u64 (const GstStructure * s, const char *f)
{
  guint64 v = 0;
  gst_structure_get_uint64 (s, f, &v);
  return v;
}

static void
write_roughness_row (App * app, const char *name, const GstStructure * s)
{
  gint rx, ry, rw, rh;
  if (!app->stats)
    return;
  fprintf (app->stats, "%s,%" G_GUINT64_FORMAT ",%" G_GUINT64_FORMAT ",%"
      G_GUINT64_FORMAT ",%" G_GUINT64_FORMAT ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g",
      name, app->frames, get_u64 (s, "timestamp"), get_u64 (s, "running-time"),
      get_u64 (s, "duration"), get_d (s, "mean"), get_d (s, "variance"),
      get_d (s, "sa"), get_d (s, "sq"), get_d (s, "ssk"), get_d (s, "sku"),
      get_d (s, "sz"));
  if (gst_structure_get_int (s, "roi-x", &rx) &&
      gst_structure_get_int (s, "roi-y", &ry) &&
      gst_structure_get_int (s, "roi-width", &rw) &&
      gst_structure_get_int (s, "roi-height", &rh))
    fprintf (app->stats, ",%d,%d,%d,%d,%.9g,%.9g\n", rx, ry, rw, rh,
        get_d (s, "roi-mean"), get_d (s, "roi-variance"));
  else
    fputs (",,,,,,\n", app->stats);
}

static gboolean
on_bus (GstBus * bus, GstMessage * msg, gpointer data)
{
  App *app = data;
  switch (GST_MESSAGE_TYPE (msg)) {
    case GST_MESSAGE_ELEMENT:{
      const GstStructure *s = gst_message_get_structure (msg);
      const char *name = GST_OBJECT_NAME (GST_MESSAGE_SRC (msg));
      if (gst_structure_has_name (s, "roughness")) {
        write_roughness_row (app, name, s);
        app->frames++;
      } else if (gst_structure_has_name (s, "haptic-stats")) {
        if (app->haptic)
          fprintf (app->haptic, "%s,%.3f,%" G_GUINT64_FORMAT ",%"
              G_GUINT64_FORMAT ",%.6g,%.6g\n", name, get_d (s, "rate"),
              get_u64 (s, "ticks"), get_u64 (s, "missed-deadlines"),
              get_d (s, "late-fraction"), get_d (s, "peak-force"));
        if (!app->quiet)
          fprintf (stderr, "%s: %.1f Hz, late fraction %.4f%%, peak force "
              "%.3f N\n", name, get_d (s, "rate"),
              100.0 * get_d (s, "late-fraction"), get_d (s, "peak-force"));
      }
      break;
    }
    case GST_MESSAGE_ERROR:{
      GError *err = NULL;
      gchar *dbg = NULL;
      gst_message_parse_error (msg, &err, &dbg);
      fprintf (stderr, "skinlaunch: error from %s: %s\n",
          GST_OBJECT_NAME (GST_MESSAGE_SRC (msg)), err->message);
      if (dbg && !app->quiet)
        fprintf (stderr, "  (%s)\n", dbg);
      g_clear_error (&err);
      g_free (dbg);
      app->status = 1;
      g_main_loop_quit (app->loop);
      break;
    }
    case GST_MESSAGE_WARNING:{
      GError *err = NULL;
      gst_message_parse_warning (msg, &err, NULL);
      fprintf (stderr, "skinlaunch: warning from %s: %s\n",
          GST_OBJECT_NAME (GST_MESSAGE_SRC (msg)), err->message);
      g_clear_error (&err);
      break;
    }
    case GST_MESSAGE_EOS:
      g_main_loop_quit (app->loop);
      break;
    default:
      break;
  }
  return TRUE;
}

static gboolean
on_sigint (gpointer data)
{
  App *app = data;
  if (app->interrupts++ == 0) {
    if (!app->quiet)
      fprintf (stderr, "skinlaunch: interrupt, finishing the stream\n");
    gst_element_send_event (app->pipeline, gst_event_new_eos ());
  } else {
    app->status = 1;
    g_main_loop_quit (app->loop);
  }
  return G_SOURCE_CONTINUE;
}

static FILE *
open_tmp (const char *path, char **tmp, const char *header)
{
  FILE *f;
  *tmp = g_strconcat (path, ".tmp", NULL);
  f = fopen (*tmp, "w");
  if (!f) {
    fprintf (stderr, "skinlaunch: cannot write '%s': %s\n", *tmp,
        g_strerror (errno));
    return NULL;
  }
  fputs (header, f);
  return f;
}

static int
close_rename (FILE * f, const char *tmp, const char *path, gboolean keep)
{
  int bad = ferror (f) | fclose (f);
  if (bad || !keep) {
    if (bad)
      fprintf (stderr, "skinlaunch: write error on '%s'\n", tmp);
    unlink (tmp);
    return bad ? -1 : 0;
  }
  if (rename (tmp, path) != 0) {
    fprintf (stderr, "skinlaunch: cannot rename '%s' to '%s': %s\n", tmp,
        path, g_strerror (errno));
    return -1;
  }
  return 0;
}

int
main (int argc, char **argv)
{
  App app = { 0 };
  const char *stats_path = NULL, *haptic_path = NULL;
  char *stats_tmp = NULL, *haptic_tmp = NULL;
  GError *err = NULL;
  int i;

  for (i = 1; i < argc && argv[i][0] == '-' && argv[i][1] == '-'; i++) {
    if (!strcmp (argv[i], "--help")) {
      fputs (usage, stdout);
      return 0;
    } else if (!strcmp (argv[i], "--quiet")) {
      app.quiet = TRUE;
    } else if (!strcmp (argv[i], "--stats") && i + 1 < argc) {
      stats_path = argv[++i];
    } else if (!strcmp (argv[i], "--haptic-stats") && i + 1 < argc) {
      haptic_path = argv[++i];
    } else {
      fprintf (stderr, "skinlaunch: unknown or incomplete option '%s'\n%s",
          argv[i], usage);
      return 2;
    }
  }
  if (i >= argc) {
    fprintf (stderr, "skinlaunch: no pipeline description given\n%s", usage);
    return 2;
  }
  sr_use_build_plugin (SR_BUILD_TOOLS_DIR, SR_BUILD_PLUGIN_DIR);
  gst_init (NULL, NULL);

  app.pipeline = gst_parse_launchv ((const gchar **) &argv[i], &err);
  if (!app.pipeline || err) {
    fprintf (stderr, "skinlaunch: cannot build the pipeline: %s\n",
        err ? err->message : "unknown error");
    g_clear_error (&err);
    if (app.pipeline)
      gst_object_unref (app.pipeline);
    return 2;
  }
  if (stats_path && !(app.stats = open_tmp (stats_path, &stats_tmp,
              "element,frame,timestamp,running_time,duration,mean,variance,"
              "sa,sq,ssk,sku,sz,roi_x,roi_y,roi_width,roi_height,roi_mean,"
              "roi_variance\n")))
    return 1;
  if (haptic_path && !(app.haptic = open_tmp (haptic_path, &haptic_tmp,
              "element,rate,ticks,missed_deadlines,late_fraction,peak_force\n")))
    return 1;

  app.loop = g_main_loop_new (NULL, FALSE);
  {
    GstBus *bus = gst_element_get_bus (app.pipeline);
    gst_bus_add_watch (bus, on_bus, &app);
    gst_object_unref (bus);
  }
  g_unix_signal_add (SIGINT, on_sigint, &app);
  if (gst_element_set_state (app.pipeline, GST_STATE_PLAYING) ==
      GST_STATE_CHANGE_FAILURE) {
    /* the error message on the bus says why */
    app.status = 1;
    while (g_main_context_iteration (NULL, FALSE));
    if (app.status == 1 && !app.quiet)
      fprintf (stderr, "skinlaunch: the pipeline could not start\n");
  } else {
    g_main_loop_run (app.loop);
  }
  gst_element_set_state (app.pipeline, GST_STATE_NULL);
  /* Messages posted while stopping (the last haptic figures) still count. */
  while (g_main_context_iteration (NULL, FALSE));
  gst_object_unref (app.pipeline);
  g_main_loop_unref (app.loop);

  if (app.stats && close_rename (app.stats, stats_tmp, stats_path,
          app.status == 0) != 0)
    app.status = 1;
  if (app.haptic && close_rename (app.haptic, haptic_tmp, haptic_path,
          app.status == 0) != 0)
    app.status = 1;
  if (!app.quiet && app.status == 0)
    fprintf (stderr, "skinlaunch: %" G_GUINT64_FORMAT " frames%s%s\n",
        app.frames, stats_path ? ", statistics in " : "",
        stats_path ? stats_path : "");
  g_free (stats_tmp);
  g_free (haptic_tmp);
  return app.status;
}
