/* skinrough: one command from a photograph (or a video, or a folder of
 * images) to the dumps of every stage, a mesh, the roughness map and the
 * statistics. It runs the real element chain in a GStreamer pipeline:
 *
 *   filesrc ! decodebin ! videoconvert ! video/x-raw,format=RGB !
 *   skinstretch ! bilateral ! sobelgrad ! sfgblend ! roughness !
 *   videoconvert ! video/x-raw,format=RGB ! appsink
 *
 * with a buffer probe on each stage's source pad (the dumps), the
 * roughness element's bus message (the statistics) and the annotated
 * video with its SrSurfaceMeta from the appsink (z, K, R and the map).
 * See --help and docs/skinrough-cli.md. */
#include <errno.h>
#include <getopt.h>
#include <glib/gstdio.h>
#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/mesh.h"
#include "io/npy.h"
#include "io/ply.h"
#include "skinmeta.h"
#include "skinplots.h"
#include "toolio.h"

static const char help_text[] =
    "NAME\n"
    "    skinrough - skin surface and roughness from a dermoscopy image\n"
    "\n"
    "SYNOPSIS\n"
    "    skinrough INPUT -o DIR [--roi X,Y,W,H] [--method dgp|fc|poisson]\n"
    "              [--pixel-size P] [--form-degree D] [--progress]\n"
    "              [--no-progress] [--help]\n"
    "\n"
    "DESCRIPTION\n"
    "    Runs the skinrough element chain (skinstretch, bilateral,\n"
    "    sobelgrad, sfgblend, roughness) on INPUT in a GStreamer pipeline\n"
    "    and writes what every stage produced.\n"
    "\n"
    "    INPUT is an image file (anything GStreamer decodes: PNG, JPEG,\n"
    "    TIFF, ...), a video file, or a folder of images (files ending in\n"
    "    .png .jpg .jpeg .tif .tiff .bmp .pnm .ppm .pgm .webp, taken in\n"
    "    name order; only the first frame of each is used).\n"
    "\n"
    "OUTPUT\n"
    "    For one image (an input that yields a single frame) the files go\n"
    "    straight into DIR. For a video or a folder, frame N (counting\n"
    "    from 0) goes into DIR/frame-NNNNNN/, and DIR/stats.csv and\n"
    "    DIR/stats.jsonl hold one line of statistics per frame (stats.png\n"
    "    plots mean R, ROI mean R and Sa against time). Each frame\n"
    "    folder holds, for a W x H input:\n"
    "\n"
    "      intensity.npy   (H, W)      grey level after the contrast stretch\n"
    "      smoothed.npy    (H, W)      after the bilateral filter\n"
    "      gx.npy, gy.npy  (H, W)      Sobel gradients\n"
    "      height.npy      (H+1, W+1)  surface from gradients (vertices)\n"
    "      curvature.npy   (H+1, W+1)  Gaussian curvature K (angle deficit)\n"
    "      roughness.npy   (H+1, W+1)  roughness R\n"
    "      mesh.ply        binary little-endian PLY: vertex x y z and float\n"
    "                      quality = R, triangle faces; (W+1)(H+1) vertices\n"
    "                      and 2WH triangles when nothing is missing\n"
    "      roughness.png   the annotated roughness map from roughness\n"
    "      relief.png      shaded 3D view of the mesh coloured by R (W x H)\n"
    "      stats.json      width, height, method, mean, variance, sa, sq,\n"
    "                      ssk, sku, sz; roi, roi_mean, roi_variance when a\n"
    "                      region was given; also source, frame, timestamp,\n"
    "                      pixel_size, form_degree\n"
    "\n"
    "    The .npy files are little-endian float32 (numpy.load reads them).\n"
    "    Every file is written atomically: a temporary file in the same\n"
    "    folder, renamed into place when complete.\n"
    "\n"
    "OPTIONS\n"
    "    -o, --output DIR\n"
    "        Folder for the results (created if missing; files in it are\n"
    "        replaced).\n"
    "    --roi X,Y,W,H\n"
    "        Region of interest in pixels of the input: the statistics are\n"
    "        also given over the vertices (i, j) with X <= i <= X+W and\n"
    "        Y <= j <= Y+H.\n"
    "    --method dgp|fc|poisson\n"
    "        Surface-from-gradients method of sfgblend (default dgp).\n"
    "    --pixel-size P\n"
    "        Mesh spacing used for curvature, roughness and mesh.ply\n"
    "        (default 1, i.e. pixel units).\n"
    "    --form-degree D\n"
    "        Degree of the polynomial form removed before Sa..Sz (default 2).\n"
    "    --progress, --no-progress\n"
    "        Force the progress bar on standard error on or off. By default\n"
    "        it is shown when standard error is a terminal.\n"
    "    -h, --help\n"
    "        Print this text and exit.\n"
    "\n"
    "ENVIRONMENT\n"
    "    Run from the build folder, skinrough loads the plugin built next\n"
    "    to it (its gst-plugins/ folder is put first on GST_PLUGIN_PATH_1_0);\n"
    "    an installed skinrough uses the installed plugin.\n"
    "\n"
    "EXIT STATUS\n"
    "    0 on success; 1 if the input is missing, unreadable or cannot be\n"
    "    decoded, if the pipeline fails, or if a file cannot be written (for\n"
    "    a folder: if any image failed; the others are still processed);\n"
    "    2 for a wrong command line. Messages go to standard error.\n"
    "\n"
    "EXAMPLES\n"
    "    skinrough lesion.png -o out --roi 120,80,64,64\n"
    "    skinrough scan.mp4 -o scan-out --method poisson --progress\n";

/* ---- options ----------------------------------------------------------- */

typedef struct {
  const char *input, *out, *method;
  int roi[4], has_roi;
  double pixel_size;
  long form_degree;
  int progress;                 /* -1 auto, 0 off, 1 on */
} Options;

static void
usage_error (const char *msg, const char *arg)
{
  fprintf (stderr, "skinrough: %s%s%s%s\n", msg, arg ? " '" : "",
      arg ? arg : "", arg ? "'" : "");
  fprintf (stderr, "Try 'skinrough --help'.\n");
  exit (2);
}

static void
parse_args (int argc, char **argv, Options * o)
{
  enum { O_ROI = 256, O_METHOD, O_PIX, O_FDEG, O_PROG, O_NOPROG };
  static const struct option longopts[] = {
    {"output", required_argument, NULL, 'o'},
    {"roi", required_argument, NULL, O_ROI},
    {"method", required_argument, NULL, O_METHOD},
    {"pixel-size", required_argument, NULL, O_PIX},
    {"form-degree", required_argument, NULL, O_FDEG},
    {"progress", no_argument, NULL, O_PROG},
    {"no-progress", no_argument, NULL, O_NOPROG},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0}
  };
  int c;

  memset (o, 0, sizeof (*o));
  o->method = "dgp";
  o->pixel_size = 1;
  o->form_degree = 2;
  o->progress = -1;
  opterr = 0;
  while ((c = getopt_long (argc, argv, ":o:h", longopts, NULL)) != -1) {
    switch (c) {
      case 'o':
        o->out = optarg;
        break;
      case O_ROI:
        if (sr_parse_roi (optarg, o->roi))
          usage_error ("--roi wants X,Y,W,H (X, Y >= 0, W, H >= 1), not",
              optarg);
        o->has_roi = 1;
        break;
      case O_METHOD:
        if (strcmp (optarg, "dgp") && strcmp (optarg, "fc")
            && strcmp (optarg, "poisson"))
          usage_error ("--method is dgp, fc or poisson, not", optarg);
        o->method = optarg;
        break;
      case O_PIX:
        if (sr_parse_double (optarg, &o->pixel_size) || !(o->pixel_size > 0))
          usage_error ("--pixel-size wants a number > 0, not", optarg);
        break;
      case O_FDEG:
        if (sr_parse_int (optarg, 0, 4, &o->form_degree))
          usage_error ("--form-degree wants 0..4, not", optarg);
        break;
      case O_PROG:
        o->progress = 1;
        break;
      case O_NOPROG:
        o->progress = 0;
        break;
      case 'h':
        fputs (help_text, stdout);
        exit (0);
      case ':':
        usage_error ("missing value after", argv[optind - 1]);
        break;
      default:
        usage_error ("unknown option", argv[optind - 1]);
    }
  }
  if (optind < argc)
    o->input = argv[optind++];
  if (optind < argc)
    usage_error ("more than one input:", argv[optind]);
  if (!o->input)
    usage_error ("no input: give an image, a video or a folder", NULL);
  if (!o->out)
    usage_error ("no output folder: give -o DIR", NULL);
  if (o->progress < 0)
    o->progress = isatty (STDERR_FILENO);
}

/* ---- per-frame capture ------------------------------------------------- */

enum { ST_INTENSITY, ST_SMOOTHED, ST_GRADIENT, ST_HEIGHT, N_STAGES };
static const char *stage_elements[N_STAGES] = { "skinstretch", "bilateral",
  "sobelgrad", "sfgblend"
};

typedef struct {
  GstClockTime pts;
  int w[N_STAGES], h[N_STAGES];
  float *plane[N_STAGES];       /* gradient: gx then gy */
  int sw, sh;                   /* surface vertex grid */
  float *surface;               /* z, K, R */
  int vw, vh;                   /* annotated video */
  uint8_t *rgb;
  char *source;
} Frame;

typedef struct {
  GstClockTime ts;
  double mean, variance, sa, sq, ssk, sku, sz;
  int has_roi, roi[4];
  double roi_mean, roi_variance;
} Stats;

typedef struct {
  const Options *o;
  GMutex lock;
  Frame stage;                  /* what the probes captured so far */
  Frame *held;                  /* frame 0, until we know the frame count */
  int folder_mode;              /* frames always go to subfolders */
  int first_only;               /* keep only the first frame (folders) */
  int frame_base;               /* folder index of this input */
  int n_frames;                 /* frames completed by this run */
  int run_msgs;                 /* roughness messages in this run */
  GArray *stats;                /* Stats, in bus order */
  GPtrArray *frame_dirs;        /* folder of each completed frame */
  GPtrArray *frame_src;
  GArray *frame_pts;
  GArray *frame_w, *frame_h;    /* image size of each completed frame */
  char *error;                  /* first error of the streaming side */
  GType surface_api;
  const char *source;
} Run;

static void
frame_clear (Frame * f)
{
  int i;
  for (i = 0; i < N_STAGES; i++)
    g_clear_pointer (&f->plane[i], g_free);
  g_clear_pointer (&f->surface, g_free);
  g_clear_pointer (&f->rgb, g_free);
  g_clear_pointer (&f->source, g_free);
  memset (f, 0, sizeof (*f));
  f->pts = GST_CLOCK_TIME_NONE;
}

static void
run_fail (Run * r, const char *fmt, ...) G_GNUC_PRINTF (2, 3);

static void
run_fail (Run * r, const char *fmt, ...)
{
  va_list ap;
  g_mutex_lock (&r->lock);
  if (!r->error) {
    va_start (ap, fmt);
    r->error = g_strdup_vprintf (fmt, ap);
    va_end (ap);
  }
  g_mutex_unlock (&r->lock);
}

/* A stage buffer: copy its planes (the field caps give the shape). */
static GstPadProbeReturn
stage_probe (GstPad * pad, GstPadProbeInfo * info, gpointer user_data)
{
  Run *r = g_object_get_data (G_OBJECT (pad), "sr-run");
  int stage = GPOINTER_TO_INT (user_data);
  GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER (info);
  GstCaps *caps = gst_pad_get_current_caps (pad);
  GstStructure *s;
  gint w = 0, h = 0;
  size_t planes = stage == ST_GRADIENT ? 2 : 1, need;
  GstMapInfo map;

  if (!caps)
    return GST_PAD_PROBE_OK;
  s = gst_caps_get_structure (caps, 0);
  gst_structure_get_int (s, "width", &w);
  gst_structure_get_int (s, "height", &h);
  gst_caps_unref (caps);
  need = planes * (size_t) w * h * sizeof (float);
  if (w <= 0 || h <= 0 || gst_buffer_get_size (buf) < need) {
    run_fail (r, "%s sent a buffer of %" G_GSIZE_FORMAT " bytes for a %dx%d "
        "field", stage_elements[stage], gst_buffer_get_size (buf), w, h);
    return GST_PAD_PROBE_OK;
  }
  if (!gst_buffer_map (buf, &map, GST_MAP_READ))
    return GST_PAD_PROBE_OK;
  g_mutex_lock (&r->lock);
  g_free (r->stage.plane[stage]);
  r->stage.plane[stage] = g_memdup2 (map.data, need);
  r->stage.w[stage] = w;
  r->stage.h[stage] = h;
  if (stage == ST_INTENSITY)
    r->stage.pts = GST_BUFFER_PTS (buf);
  g_mutex_unlock (&r->lock);
  gst_buffer_unmap (buf, &map);
  return GST_PAD_PROBE_OK;
}

/* The roughness element's per-frame message, kept in bus order. */
static GstBusSyncReply
bus_sync (GstBus * bus, GstMessage * msg, gpointer user_data)
{
  Run *r = user_data;
  const GstStructure *s;
  Stats st;

  if (GST_MESSAGE_TYPE (msg) != GST_MESSAGE_ELEMENT)
    return GST_BUS_PASS;
  s = gst_message_get_structure (msg);
  if (!s || !gst_structure_has_name (s, "roughness"))
    return GST_BUS_PASS;
  memset (&st, 0, sizeof st);
  st.ts = GST_CLOCK_TIME_NONE;
  gst_structure_get_uint64 (s, "timestamp", &st.ts);
  st.mean = st.variance = st.sa = st.sq = st.ssk = st.sku = st.sz = NAN;
  gst_structure_get_double (s, "mean", &st.mean);
  gst_structure_get_double (s, "variance", &st.variance);
  gst_structure_get_double (s, "sa", &st.sa);
  gst_structure_get_double (s, "sq", &st.sq);
  gst_structure_get_double (s, "ssk", &st.ssk);
  gst_structure_get_double (s, "sku", &st.sku);
  gst_structure_get_double (s, "sz", &st.sz);
  st.has_roi = gst_structure_has_field (s, "roi-mean");
  if (st.has_roi) {
    gst_structure_get_int (s, "roi-x", &st.roi[0]);
    gst_structure_get_int (s, "roi-y", &st.roi[1]);
    gst_structure_get_int (s, "roi-width", &st.roi[2]);
    gst_structure_get_int (s, "roi-height", &st.roi[3]);
    st.roi_mean = st.roi_variance = NAN;
    gst_structure_get_double (s, "roi-mean", &st.roi_mean);
    gst_structure_get_double (s, "roi-variance", &st.roi_variance);
  }
  g_mutex_lock (&r->lock);
  if (!r->first_only || r->run_msgs == 0)
    g_array_append_val (r->stats, st);
  r->run_msgs++;
  g_mutex_unlock (&r->lock);
  return GST_BUS_DROP;
}

/* ---- writing ----------------------------------------------------------- */

static int
write_npy (const char *dir, const char *name, const float *data, int w,
    int h, char *err, size_t errlen)
{
  size_t shape[2] = { (size_t) h, (size_t) w };
  gchar *path = g_build_filename (dir, name, NULL);
  int rc = sr_npy_write (path, data, 2, shape, err, errlen);
  g_free (path);
  return rc;
}

/* Every per-frame file except stats.json (the statistics may arrive on the
 * bus after the buffer). */
static int
write_frame_files (const Frame * f, const char *dir, double pixel_size,
    char *err, size_t errlen)
{
  int W = f->w[ST_INTENSITY], H = f->h[ST_INTENSITY];
  size_t np = (size_t) f->sw * f->sh;
  SrMesh mesh;
  gchar *path;
  int rc;

  if (sr_make_dirs (dir, err, errlen))
    return -1;
  if ((rc = write_npy (dir, "intensity.npy", f->plane[ST_INTENSITY], W, H,
              err, errlen)))
    return rc;
  if ((rc = write_npy (dir, "smoothed.npy", f->plane[ST_SMOOTHED],
              f->w[ST_SMOOTHED], f->h[ST_SMOOTHED], err, errlen)))
    return rc;
  if ((rc = write_npy (dir, "gx.npy", f->plane[ST_GRADIENT],
              f->w[ST_GRADIENT], f->h[ST_GRADIENT], err, errlen)))
    return rc;
  if ((rc = write_npy (dir, "gy.npy", f->plane[ST_GRADIENT]
              + (size_t) f->w[ST_GRADIENT] * f->h[ST_GRADIENT],
              f->w[ST_GRADIENT], f->h[ST_GRADIENT], err, errlen)))
    return rc;
  if ((rc = write_npy (dir, "height.npy", f->plane[ST_HEIGHT],
              f->w[ST_HEIGHT], f->h[ST_HEIGHT], err, errlen)))
    return rc;
  if ((rc = write_npy (dir, "curvature.npy", f->surface + np, f->sw, f->sh,
              err, errlen)))
    return rc;
  if ((rc = write_npy (dir, "roughness.npy", f->surface + 2 * np, f->sw,
              f->sh, err, errlen)))
    return rc;

  sr_mesh_init (&mesh);
  rc = sr_mesh_from_grid (&mesh, f->surface, f->surface + 2 * np, f->sw,
      f->sh, pixel_size, err, errlen);
  if (!rc) {
    path = g_build_filename (dir, "mesh.ply", NULL);
    rc = sr_ply_write (path, &mesh, err, errlen);
    g_free (path);
  }
  sr_mesh_clear (&mesh);
  if (rc)
    return rc;

  path = g_build_filename (dir, "roughness.png", NULL);
  rc = sr_png_write_atomic (path, f->rgb, (size_t) f->vw * 3, f->vw, f->vh,
      3, err, errlen);
  g_free (path);
  return rc;
}

static gchar *
frame_dir (Run * r, int index)
{
  gchar name[32];
  g_snprintf (name, sizeof name, "frame-%06d", index);
  return g_build_filename (r->o->out, name, NULL);
}

static int
commit_frame (Run * r, Frame * f, const char *dir)
{
  char err[512];
  if (write_frame_files (f, dir, r->o->pixel_size, err, sizeof err)
      || sr_plot_relief_png (dir, f->surface, f->surface + 2 * (size_t) f->sw
          * f->sh, f->sw, f->sh, r->o->pixel_size, (int) r->o->form_degree,
          r->o->has_roi ? r->o->roi : NULL, err, sizeof err)) {
    run_fail (r, "%s", err);
    return -1;
  }
  g_mutex_lock (&r->lock);
  g_ptr_array_add (r->frame_dirs, g_strdup (dir));
  g_ptr_array_add (r->frame_src, g_strdup (f->source));
  g_array_append_val (r->frame_pts, f->pts);
  g_array_append_val (r->frame_w, f->w[ST_INTENSITY]);
  g_array_append_val (r->frame_h, f->h[ST_INTENSITY]);
  g_mutex_unlock (&r->lock);
  return 0;
}

/* The annotated video frame: with the stage captures it completes a frame. */
static GstFlowReturn
on_new_sample (GstAppSink * sink, gpointer user_data)
{
  Run *r = user_data;
  GstSample *sample = gst_app_sink_pull_sample (sink);
  GstBuffer *buf;
  GstCaps *caps;
  GstVideoInfo vinfo;
  GstVideoFrame vf;
  SrSurfaceMeta *sm;
  Frame *f;
  GstMapInfo map;
  int i, ok = 1;

  if (!sample)
    return GST_FLOW_EOS;
  if (r->first_only && r->n_frames > 0) {
    gst_sample_unref (sample);
    return GST_FLOW_EOS;        /* folder: first frame of each image */
  }
  buf = gst_sample_get_buffer (sample);
  caps = gst_sample_get_caps (sample);
  f = g_new0 (Frame, 1);

  g_mutex_lock (&r->lock);
  *f = r->stage;                /* take over the captured planes */
  memset (&r->stage, 0, sizeof r->stage);
  r->stage.pts = GST_CLOCK_TIME_NONE;
  g_mutex_unlock (&r->lock);
  f->source = g_strdup (r->source);

  for (i = 0; i < N_STAGES; i++)
    if (!f->plane[i]) {
      run_fail (r, "no output of %s reached the end of the pipeline",
          stage_elements[i]);
      ok = 0;
      break;
    }
  /* The plugin registers the meta API when it first attaches one; look it
   * up by name so this program does not register a second copy. */
  if (!r->surface_api)
    r->surface_api = g_type_from_name ("SrSurfaceMetaAPI");
  sm = ok && r->surface_api ?
      (SrSurfaceMeta *) gst_buffer_get_meta (buf, r->surface_api) : NULL;
  if (ok && (!sm || !sm->surface)) {
    run_fail (r, "the roughness element's video carries no surface meta");
    ok = 0;
  }
  if (ok) {
    size_t need = 3 * (size_t) sm->width * sm->height * sizeof (float);
    if (sm->width != f->w[ST_INTENSITY] + 1
        || sm->height != f->h[ST_INTENSITY] + 1
        || gst_buffer_get_size (sm->surface) < need) {
      run_fail (r, "the surface is %dx%d for a %dx%d image", sm->width,
          sm->height, f->w[ST_INTENSITY], f->h[ST_INTENSITY]);
      ok = 0;
    } else if (gst_buffer_map (sm->surface, &map, GST_MAP_READ)) {
      f->surface = g_memdup2 (map.data, need);
      f->sw = sm->width;
      f->sh = sm->height;
      gst_buffer_unmap (sm->surface, &map);
    } else
      ok = 0;
  }
  if (ok && (!caps || !gst_video_info_from_caps (&vinfo, caps)
          || !gst_video_frame_map (&vf, &vinfo, buf, GST_MAP_READ))) {
    run_fail (r, "cannot read the annotated video frame");
    ok = 0;
  }
  if (ok) {
    int y, rw = vinfo.width * 3;
    f->vw = vinfo.width;
    f->vh = vinfo.height;
    f->rgb = g_malloc ((size_t) rw * vinfo.height);
    for (y = 0; y < vinfo.height; y++)
      memcpy (f->rgb + (size_t) y * rw, (guint8 *)
          GST_VIDEO_FRAME_PLANE_DATA (&vf, 0) +
          (size_t) y * GST_VIDEO_FRAME_PLANE_STRIDE (&vf, 0), rw);
    gst_video_frame_unmap (&vf);
    if (!GST_CLOCK_TIME_IS_VALID (f->pts))
      f->pts = GST_BUFFER_PTS (buf);
  }
  gst_sample_unref (sample);
  if (!ok) {
    frame_clear (f);
    g_free (f);
    return GST_FLOW_ERROR;
  }

  /* Frame 0 waits until a second frame shows this is a video. */
  if (!r->folder_mode && r->n_frames == 0) {
    r->held = f;
    r->n_frames = 1;
    return GST_FLOW_OK;
  }
  if (r->held) {
    gchar *d = frame_dir (r, 0);
    int rc = commit_frame (r, r->held, d);
    g_free (d);
    frame_clear (r->held);
    g_clear_pointer (&r->held, g_free);
    if (rc) {
      frame_clear (f);
      g_free (f);
      return GST_FLOW_ERROR;
    }
  }
  {
    gchar *d = frame_dir (r, r->frame_base + (r->folder_mode ? 0 :
            r->n_frames));
    int rc = commit_frame (r, f, d);
    g_free (d);
    frame_clear (f);
    g_free (f);
    r->n_frames++;
    return rc ? GST_FLOW_ERROR : GST_FLOW_OK;
  }
}

/* ---- statistics files -------------------------------------------------- */

static void
stats_json (GString * j, const Options * o, const Stats * st, int W, int H,
    const char *source, int frame, GstClockTime pts)
{
  int f = 1;
  g_string_append (j, "{");
  sr_json_key (j, &f, "width");
  g_string_append_printf (j, "%d", W);
  sr_json_key (j, &f, "height");
  g_string_append_printf (j, "%d", H);
  sr_json_key (j, &f, "method");
  sr_json_string (j, o->method);
#define NUM(k, v) do { sr_json_key (j, &f, k); sr_json_double (j, v); } while (0)
  NUM ("mean", st->mean);
  NUM ("variance", st->variance);
  NUM ("sa", st->sa);
  NUM ("sq", st->sq);
  NUM ("ssk", st->ssk);
  NUM ("sku", st->sku);
  NUM ("sz", st->sz);
  if (st->has_roi) {
    sr_json_key (j, &f, "roi");
    g_string_append_printf (j, "[%d, %d, %d, %d]", st->roi[0], st->roi[1],
        st->roi[2], st->roi[3]);
    NUM ("roi_mean", st->roi_mean);
    NUM ("roi_variance", st->roi_variance);
  }
  sr_json_key (j, &f, "source");
  sr_json_string (j, source);
  sr_json_key (j, &f, "frame");
  g_string_append_printf (j, "%d", frame);
  NUM ("timestamp", GST_CLOCK_TIME_IS_VALID (pts) ?
      (double) pts / GST_SECOND : NAN);
  NUM ("pixel_size", o->pixel_size);
  sr_json_key (j, &f, "form_degree");
  g_string_append_printf (j, "%ld", o->form_degree);
#undef NUM
  g_string_append (j, "}");
}

static void
csv_double (GString * c, double v)
{
  if (isfinite (v))
    g_string_append_printf (c, ",%.10g", v);
  else
    g_string_append (c, ",");
}

/* ---- the pipeline ------------------------------------------------------ */

typedef struct {
  GstElement *convert;
  gboolean linked;
} PadCtx;

/* All streams are known: without a video one nothing would ever reach the
 * chain, so say so instead of waiting. */
static void
on_no_more_pads (GstElement * dec, gpointer user_data)
{
  PadCtx *pc = user_data;
  if (!pc->linked)
    gst_element_post_message (dec, gst_message_new_application (GST_OBJECT
            (dec), gst_structure_new_empty ("skinrough-no-video")));
}

/* The first video stream feeds the chain; any other stream (audio,
 * subtitles, a second video) goes to a fakesink so that it cannot stop
 * the pipeline as not-linked. */
static void
on_pad_added (GstElement * dec, GstPad * pad, gpointer user_data)
{
  PadCtx *pc = user_data;
  GstCaps *caps = gst_pad_get_current_caps (pad);
  GstPad *sink;
  gboolean video;
  if (!caps)
    caps = gst_pad_query_caps (pad, NULL);
  video = caps && !gst_caps_is_empty (caps)
      && g_str_has_prefix (gst_structure_get_name (gst_caps_get_structure
          (caps, 0)), "video/");
  if (caps)
    gst_caps_unref (caps);
  if (video && !pc->linked) {
    sink = gst_element_get_static_pad (pc->convert, "sink");
    if (gst_pad_link (pad, sink) == GST_PAD_LINK_OK)
      pc->linked = TRUE;
    gst_object_unref (sink);
  } else {
    GstElement *fs = gst_element_factory_make ("fakesink", NULL);
    GstObject *bin = gst_element_get_parent (dec);
    if (!fs || !bin) {
      if (fs)
        gst_object_unref (fs);
      if (bin)
        gst_object_unref (bin);
      return;
    }
    g_object_set (fs, "sync", FALSE, "async", FALSE, NULL);
    gst_bin_add (GST_BIN (bin), fs);
    gst_element_sync_state_with_parent (fs);
    sink = gst_element_get_static_pad (fs, "sink");
    gst_pad_link (pad, sink);
    gst_object_unref (sink);
    gst_object_unref (bin);
  }
}

static GstElement *
make (const char *factory, char *err, size_t errlen)
{
  GstElement *e = gst_element_factory_make (factory, NULL);
  if (!e)
    snprintf (err, errlen, "the GStreamer element '%s' is not available%s",
        factory, g_str_has_prefix (factory, "skin")
        || !strcmp (factory, "bilateral") || !strcmp (factory, "sobelgrad")
        || !strcmp (factory, "sfgblend") || !strcmp (factory, "roughness") ?
        " (is the skinrough plugin on GST_PLUGIN_PATH_1_0?)" : "");
  return e;
}

static void
draw_progress (const Options * o, double frac, int frames, const char *what)
{
  int i, n = 30, fill;
  if (!o->progress)
    return;
  frac = frac < 0 ? 0 : frac > 1 ? 1 : frac;
  fill = (int) (frac * n + 0.5);
  fputs ("\r[", stderr);
  for (i = 0; i < n; i++)
    fputc (i < fill ? '#' : '-', stderr);
  fprintf (stderr, "] %3d%%  %d frame%s  %s", (int) (100 * frac + 0.5),
      frames, frames == 1 ? "" : "s", what);
  fflush (stderr);
}

/* Runs one input file through the chain. Returns 0, or -1 with *msg. */
static int
run_file (Run * r, const char *path, double prog_lo, double prog_hi,
    gchar ** msg)
{
  const Options *o = r->o;
  GstElement *pipe = NULL, *src, *dec, *conv, *cf, *el[N_STAGES], *rough,
      *conv2, *cf2, *sink;
  GstBus *bus = NULL;
  GstCaps *caps;
  PadCtx pc = { NULL, FALSE };
  GstAppSinkCallbacks cb = { NULL, NULL, on_new_sample };
  char err[512] = "";
  int i, rc = -1, done = 0;
  gint64 dur = -1;

  r->n_frames = 0;
  r->run_msgs = 0;
  r->source = path;
  pipe = gst_pipeline_new ("skinrough");
  if (!(src = make ("filesrc", err, sizeof err))
      || !(dec = make ("decodebin", err, sizeof err))
      || !(conv = make ("videoconvert", err, sizeof err))
      || !(cf = make ("capsfilter", err, sizeof err))
      || !(el[0] = make ("skinstretch", err, sizeof err))
      || !(el[1] = make ("bilateral", err, sizeof err))
      || !(el[2] = make ("sobelgrad", err, sizeof err))
      || !(el[3] = make ("sfgblend", err, sizeof err))
      || !(rough = make ("roughness", err, sizeof err))
      || !(conv2 = make ("videoconvert", err, sizeof err))
      || !(cf2 = make ("capsfilter", err, sizeof err))
      || !(sink = make ("appsink", err, sizeof err))) {
    *msg = g_strdup (err);
    gst_object_unref (pipe);
    return -1;
  }
  gst_bin_add_many (GST_BIN (pipe), src, dec, conv, cf, el[0], el[1], el[2],
      el[3], rough, conv2, cf2, sink, NULL);
  g_object_set (src, "location", path, NULL);
  caps = gst_caps_from_string ("video/x-raw, format=RGB");
  g_object_set (cf, "caps", caps, NULL);
  g_object_set (cf2, "caps", caps, NULL);
  gst_caps_unref (caps);
  /* Through strings, so the properties' exact numeric types do not
   * matter. */
  gst_util_set_object_arg (G_OBJECT (el[3]), "method", o->method);
  {
    gchar num[G_ASCII_DTOSTR_BUF_SIZE];
    gst_util_set_object_arg (G_OBJECT (rough), "pixel-size",
        g_ascii_dtostr (num, sizeof num, o->pixel_size));
    g_snprintf (num, sizeof num, "%ld", o->form_degree);
    gst_util_set_object_arg (G_OBJECT (rough), "form-degree", num);
    if (o->has_roi) {
      static const char *names[4] = { "roi-x", "roi-y", "roi-width",
        "roi-height"
      };
      for (i = 0; i < 4; i++) {
        g_snprintf (num, sizeof num, "%d", o->roi[i]);
        gst_util_set_object_arg (G_OBJECT (rough), names[i], num);
      }
    }
  }
  g_object_set (sink, "sync", FALSE, "emit-signals", FALSE, NULL);
  gst_app_sink_set_callbacks (GST_APP_SINK (sink), &cb, r, NULL);
  if (!gst_element_link (src, dec)
      || !gst_element_link_many (conv, cf, el[0], el[1], el[2], el[3], rough,
          conv2, cf2, sink, NULL)) {
    *msg = g_strdup ("cannot link the skinrough element chain (do the "
        "elements' caps match the contract?)");
    goto out;
  }
  pc.convert = conv;
  g_signal_connect (dec, "pad-added", G_CALLBACK (on_pad_added), &pc);
  g_signal_connect (dec, "no-more-pads", G_CALLBACK (on_no_more_pads), &pc);
  for (i = 0; i < N_STAGES; i++) {
    GstPad *p = gst_element_get_static_pad (el[i], "src");
    g_object_set_data (G_OBJECT (p), "sr-run", r);
    gst_pad_add_probe (p, GST_PAD_PROBE_TYPE_BUFFER, stage_probe,
        GINT_TO_POINTER (i), NULL);
    gst_object_unref (p);
  }
  bus = gst_element_get_bus (pipe);
  gst_bus_set_sync_handler (bus, bus_sync, r, NULL);

  if (gst_element_set_state (pipe, GST_STATE_PLAYING) ==
      GST_STATE_CHANGE_FAILURE) {
    GstMessage *m = gst_bus_timed_pop_filtered (bus, 0, GST_MESSAGE_ERROR);
    if (m) {
      GError *e = NULL;
      gst_message_parse_error (m, &e, NULL);
      *msg = g_strdup (e->message);
      g_error_free (e);
      gst_message_unref (m);
    } else
      *msg = g_strdup ("the pipeline did not start");
    goto out;
  }
  while (!done) {
    GstMessage *m = gst_bus_timed_pop_filtered (bus, 200 * GST_MSECOND,
        GST_MESSAGE_ERROR | GST_MESSAGE_EOS | GST_MESSAGE_APPLICATION);
    if (o->progress) {
      gint64 pos = -1;
      if (dur <= 0)
        gst_element_query_duration (pipe, GST_FORMAT_TIME, &dur);
      g_mutex_lock (&r->lock);
      if (r->frame_pts->len > 0)
        pos = (gint64) g_array_index (r->frame_pts, GstClockTime,
            r->frame_pts->len - 1);
      g_mutex_unlock (&r->lock);
      draw_progress (o, prog_lo + (prog_hi - prog_lo) *
          (dur > 0 && pos >= 0 ? (double) pos / dur : 0),
          (int) r->frame_dirs->len + (r->held ? 1 : 0), "");
    }
    if (!m)
      continue;
    if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_EOS) {
      done = 1;
      rc = 0;
    } else if (GST_MESSAGE_TYPE (m) == GST_MESSAGE_APPLICATION) {
      if (gst_message_has_name (m, "skinrough-no-video")) {
        *msg = g_strdup ("no video stream in the input");
        done = 1;
      }
    } else {
      GError *e = NULL;
      gchar *dbg = NULL;
      gst_message_parse_error (m, &e, &dbg);
      g_mutex_lock (&r->lock);
      /* An error of ours (a write) explains the flow error upstream. */
      *msg = r->error ? g_strdup (r->error) : !pc.linked ?
          g_strdup_printf ("no video stream in the input (%s)", e->message) :
          g_strdup (e->message);
      g_mutex_unlock (&r->lock);
      if (g_getenv ("SKINROUGH_DEBUG") && dbg)
        fprintf (stderr, "skinrough: debug: %s\n", dbg);
      g_clear_error (&e);
      g_free (dbg);
      done = 1;
    }
    gst_message_unref (m);
  }
  if (rc == 0 && !pc.linked) {
    *msg = g_strdup ("no video stream in the input");
    rc = -1;
  }
  if (rc == 0 && r->error) {
    *msg = g_strdup (r->error);
    rc = -1;
  }
  if (rc == 0 && r->n_frames == 0) {
    *msg = g_strdup ("no frame came out of the pipeline");
    rc = -1;
  }
out:
  gst_element_set_state (pipe, GST_STATE_NULL);
  if (bus)
    gst_object_unref (bus);
  gst_object_unref (pipe);
  return rc;
}

/* ---- main -------------------------------------------------------------- */

static int
is_image_name (const char *name)
{
  static const char *ext[] = { ".png", ".jpg", ".jpeg", ".tif", ".tiff",
    ".bmp", ".pnm", ".ppm", ".pgm", ".webp", NULL
  };
  gchar *low = g_ascii_strdown (name, -1);
  int i, yes = 0;
  for (i = 0; ext[i] && !yes; i++)
    yes = g_str_has_suffix (low, ext[i]);
  g_free (low);
  return yes && name[0] != '.';
}

static gint
cmp_str (gconstpointer a, gconstpointer b)
{
  return strcmp (*(char *const *) a, *(char *const *) b);
}

int
main (int argc, char **argv)
{
  Options o;
  Run r;
  GPtrArray *inputs = g_ptr_array_new_with_free_func (g_free);
  int folder = 0, failures = 0, status = 0;
  guint i;
  char err[512];
  GstElementFactory *probe;

  parse_args (argc, argv, &o);

  if (g_file_test (o.input, G_FILE_TEST_IS_DIR)) {
    GDir *d = g_dir_open (o.input, 0, NULL);
    const gchar *name;
    folder = 1;
    if (!d) {
      fprintf (stderr, "skinrough: cannot read the folder '%s': %s\n",
          o.input, g_strerror (errno));
      return 1;
    }
    while ((name = g_dir_read_name (d)))
      if (is_image_name (name))
        g_ptr_array_add (inputs, g_build_filename (o.input, name, NULL));
    g_dir_close (d);
    g_ptr_array_sort (inputs, cmp_str);
    if (inputs->len == 0) {
      fprintf (stderr, "skinrough: the folder '%s' holds no image files\n",
          o.input);
      return 1;
    }
  } else {
    FILE *fp = fopen (o.input, "rb");
    if (!fp) {
      fprintf (stderr, "skinrough: cannot read '%s': %s\n", o.input,
          g_strerror (errno));
      return 1;
    }
    fclose (fp);
    g_ptr_array_add (inputs, g_strdup (o.input));
  }
  if (sr_make_dirs (o.out, err, sizeof err)) {
    fprintf (stderr, "skinrough: %s\n", err);
    return 1;
  }

  sr_use_build_plugin (SR_BUILD_TOOLS_DIR, SR_BUILD_PLUGIN_DIR);
  gst_init (NULL, NULL);
  probe = gst_element_factory_find ("roughness");
  if (!probe) {
    fprintf (stderr, "skinrough: the skinrough GStreamer plugin (element "
        "'roughness') was not found; set GST_PLUGIN_PATH_1_0 to the folder "
        "holding libgstskinrough.so\n");
    return 1;
  }
  gst_object_unref (probe);

  memset (&r, 0, sizeof r);
  r.o = &o;
  g_mutex_init (&r.lock);
  r.stage.pts = GST_CLOCK_TIME_NONE;
  r.stats = g_array_new (FALSE, TRUE, sizeof (Stats));
  r.frame_dirs = g_ptr_array_new_with_free_func (g_free);
  r.frame_src = g_ptr_array_new_with_free_func (g_free);
  r.frame_pts = g_array_new (FALSE, TRUE, sizeof (GstClockTime));
  r.frame_w = g_array_new (FALSE, TRUE, sizeof (int));
  r.frame_h = g_array_new (FALSE, TRUE, sizeof (int));
  r.folder_mode = folder;
  r.first_only = folder;

  for (i = 0; i < inputs->len; i++) {
    const char *path = g_ptr_array_index (inputs, i);
    gchar *msg = NULL;
    guint stats_before = r.stats->len, dirs_before = r.frame_dirs->len;
    r.frame_base = (int) i;
    if (run_file (&r, path, (double) i / inputs->len,
            (double) (i + 1) / inputs->len, &msg) != 0) {
      if (o.progress)
        fputc ('\n', stderr);
      fprintf (stderr, "skinrough: %s: %s\n", path, msg ? msg : "failed");
      g_free (msg);
      failures++;
      g_clear_pointer (&r.error, g_free);
      if (r.held) {
        frame_clear (r.held);
        g_clear_pointer (&r.held, g_free);
      }
      /* Keep the statistics in step with the frames that were written. */
      if (r.stats->len > stats_before + (r.frame_dirs->len - dirs_before))
        g_array_set_size (r.stats, stats_before + (r.frame_dirs->len -
                dirs_before));
      if (!folder)
        break;
      continue;
    }
    /* A single frame: an image, written into DIR itself. */
    if (r.held) {
      if (commit_frame (&r, r.held, o.out)) {
        fprintf (stderr, "skinrough: %s: %s\n", path, r.error);
        failures++;
      }
      frame_clear (r.held);
      g_clear_pointer (&r.held, g_free);
    }
  }
  if (o.progress) {
    draw_progress (&o, 1, (int) r.frame_dirs->len, "done");
    fputc ('\n', stderr);
  }

  /* Statistics: frame k pairs with the k-th roughness message. */
  if (r.stats->len < r.frame_dirs->len && r.frame_dirs->len > 0) {
    fprintf (stderr, "skinrough: roughness posted %u statistics messages "
        "for %u frames\n", r.stats->len, r.frame_dirs->len);
    failures++;
  } else if (r.frame_dirs->len > 0) {
    GString *csv = g_string_new ("frame,source,timestamp,width,height,method,"
        "mean,variance,sa,sq,ssk,sku,sz,roi_x,roi_y,roi_width,roi_height,"
        "roi_mean,roi_variance\n");
    GString *jsonl = g_string_new (NULL);
    int multi = folder || r.frame_dirs->len > 1;
    SrStatsSeries *series = sr_stats_series_new ();
    for (i = 0; i < r.frame_dirs->len; i++) {
      const Stats *st = &g_array_index (r.stats, Stats, i);
      GstClockTime pts = g_array_index (r.frame_pts, GstClockTime, i);
      const char *src = g_ptr_array_index (r.frame_src, i);
      gchar *p = g_build_filename (g_ptr_array_index (r.frame_dirs, i),
          "stats.json", NULL), *sp = NULL;
      GString *j = g_string_new (NULL);
      int W = g_array_index (r.frame_w, int, i);
      int H = g_array_index (r.frame_h, int, i);
      if (i == 0 && o.has_roi && (o.roi[0] > W || o.roi[1] > H))
        fprintf (stderr, "skinrough: warning: the region %d,%d,%d,%d lies "
            "outside the %dx%d image; roi_mean and roi_variance are null\n",
            o.roi[0], o.roi[1], o.roi[2], o.roi[3], W, H);
      stats_json (j, &o, st, W, H, src, (int) i, pts);
      sr_stats_series_add (series, GST_CLOCK_TIME_IS_VALID (pts) ? (double)
          pts / GST_SECOND : NAN, st->mean, st->has_roi ? st->roi_mean : NAN,
          st->sa);
      g_string_append_c (j, '\n');
      if (sr_io_write_file (p, j->str, j->len, err, sizeof err)) {
        fprintf (stderr, "skinrough: %s\n", err);
        failures++;
      }
      g_string_append (jsonl, j->str);
      g_string_append_printf (csv, "%u,", i);
      sp = g_strescape (src, NULL);
      g_string_append_printf (csv, "\"%s\"", sp);
      csv_double (csv, GST_CLOCK_TIME_IS_VALID (pts) ?
          (double) pts / GST_SECOND : NAN);
      g_string_append_printf (csv, ",%d,%d,%s", W, H, o.method);
      csv_double (csv, st->mean);
      csv_double (csv, st->variance);
      csv_double (csv, st->sa);
      csv_double (csv, st->sq);
      csv_double (csv, st->ssk);
      csv_double (csv, st->sku);
      csv_double (csv, st->sz);
      if (st->has_roi) {
        g_string_append_printf (csv, ",%d,%d,%d,%d", st->roi[0], st->roi[1],
            st->roi[2], st->roi[3]);
        csv_double (csv, st->roi_mean);
        csv_double (csv, st->roi_variance);
      } else
        g_string_append (csv, ",,,,,,");
      g_string_append_c (csv, '\n');
      g_free (sp);
      g_free (p);
      g_string_free (j, TRUE);
    }
    if (multi) {
      gchar *p = g_build_filename (o.out, "stats.csv", NULL);
      if (sr_io_write_file (p, csv->str, csv->len, err, sizeof err)) {
        fprintf (stderr, "skinrough: %s\n", err);
        failures++;
      }
      g_free (p);
      p = g_build_filename (o.out, "stats.jsonl", NULL);
      if (sr_io_write_file (p, jsonl->str, jsonl->len, err, sizeof err)) {
        fprintf (stderr, "skinrough: %s\n", err);
        failures++;
      }
      g_free (p);
      p = g_build_filename (o.out, "stats.png", NULL);
      if (sr_stats_series_write_png (series, p, err, sizeof err)) {
        fprintf (stderr, "skinrough: %s\n", err);
        failures++;
      }
      g_free (p);
    }
    sr_stats_series_free (series);
    g_string_free (csv, TRUE);
    g_string_free (jsonl, TRUE);
  }
  status = failures ? 1 : 0;

  g_array_free (r.stats, TRUE);
  g_array_free (r.frame_pts, TRUE);
  g_array_free (r.frame_w, TRUE);
  g_array_free (r.frame_h, TRUE);
  g_ptr_array_free (r.frame_dirs, TRUE);
  g_ptr_array_free (r.frame_src, TRUE);
  g_ptr_array_free (inputs, TRUE);
  frame_clear (&r.stage);
  g_free (r.error);
  g_mutex_clear (&r.lock);
  return status;
}
