/* fuzz_caps.c: libFuzzer target for caps parsing in the elements: the
 * input is a caps string; sr_field_info_from_caps parses it, then every
 * skinrough element is offered it as its sink caps through a GstHarness,
 * and, when taken and small, fed one buffer of the size the caps imply.
 *
 * Checks: a parse either succeeds with a valid kind and positive size whose
 * byte count is the planes times the plane size, or fails with a sentence;
 * no element crashes, asserts or logs a GLib critical (a critical aborts,
 * except inside gst_caps_from_string itself). The harnesses live for the whole run, so each element also sees
 * every sequence of caps the fuzzer makes. */
#include <gst/gst.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "skinfield.h"

int LLVMFuzzerTestOneInput (const uint8_t * data, size_t size);

#ifdef SR_FUZZ_STATIC_PLUGIN
GST_PLUGIN_STATIC_DECLARE (skinrough);
#endif

static const char *const element_names[] = { "skinstretch", "bilateral",
  "sobelgrad", "sfgblend", "roughness", "hapticsink"
};

#define N_ELEMENTS (sizeof (element_names) / sizeof (element_names[0]))
#define MAX_PUSH_BYTES (3 * 16 * 16 * 4)
/* Fields larger than this are parsed but not offered to the elements: their
 * per-size work (surface solver, mesh tables) is legitimately seconds to
 * minutes and gigabytes near the caps' 32767 limit, which only slows the
 * search; test_robust_elements covers 1920x1080. */
#define MAX_NEGOTIATE_SAMPLES (3 * 64 * 64)

static GstHarness *harness[N_ELEMENTS];
static int in_parse;

/* A GLib critical or error fails the run, except those GStreamer's own
 * caps parser logs for a malformed string (its behaviour, not ours). */
static void
log_handler (const gchar * domain, GLogLevelFlags level, const gchar * msg,
    gpointer user)
{
  if ((level & (G_LOG_LEVEL_CRITICAL | G_LOG_LEVEL_ERROR)) && !in_parse) {
    g_printerr ("fuzz_caps: %s: %s\n", domain ? domain : "", msg);
    abort ();
  }
}

static void
setup_once (void)
{
  static int done;
  if (done)
    return;
  done = 1;
  gst_init (NULL, NULL);
  g_log_set_default_handler (log_handler, NULL);
#ifdef SR_FUZZ_STATIC_PLUGIN
  GST_PLUGIN_STATIC_REGISTER (skinrough);
#endif
  for (size_t i = 0; i < N_ELEMENTS; i++) {
    harness[i] = gst_harness_new (element_names[i]);
    if (!harness[i]) {
      g_printerr ("fuzz_caps: element %s not found (GST_PLUGIN_PATH_1_0?)\n",
          element_names[i]);
      abort ();
    }
  }
}

/* The bytes one buffer of these caps needs, 0 when unknown. */
static gsize
caps_bytes (const GstCaps * caps)
{
  SrFieldInfo fi;
  GstVideoInfo vi;
  if (sr_field_info_from_caps (&fi, caps, NULL))
    return sr_field_info_size (&fi);
  if (gst_video_info_from_caps (&vi, caps))
    return GST_VIDEO_INFO_SIZE (&vi);
  return 0;
}

static void
check_parse (const GstCaps * caps)
{
  SrFieldInfo fi;
  gchar *why = NULL;
  if (sr_field_info_from_caps (&fi, caps, &why)) {
    if (why || fi.kind < 0 || fi.kind >= SR_FIELD_N_KINDS || fi.width < 1 ||
        fi.height < 1)
      abort ();
    if (sr_field_info_size (&fi) != sr_field_kind_planes (fi.kind) *
        sr_field_info_plane_size (&fi) ||
        sr_field_info_plane_size (&fi) != (gsize) fi.width * fi.height * 4)
      abort ();
    /* and back: the caps it builds parse to the same */
    {
      GstCaps *c2 = sr_field_info_to_caps (&fi);
      SrFieldInfo f2;
      if (!sr_field_info_from_caps (&f2, c2, NULL) || f2.kind != fi.kind ||
          f2.width != fi.width || f2.height != fi.height)
        abort ();
      gst_caps_unref (c2);
    }
  } else if (!why || !why[0]) {
    abort ();                   /* a refusal must say why */
  }
  g_free (why);
}

int
LLVMFuzzerTestOneInput (const uint8_t * data, size_t size)
{
  gchar *text;
  GstCaps *caps;
  gsize bytes;

  setup_once ();
  text = g_strndup ((const gchar *) data, size);
  in_parse = 1;
  caps = gst_caps_from_string (text);
  in_parse = 0;
  g_free (text);
  if (!caps)
    return 0;
  check_parse (caps);
  if (!gst_caps_is_fixed (caps) || gst_caps_is_any (caps)) {
    gst_caps_unref (caps);
    return 0;
  }
  bytes = caps_bytes (caps);
  if (bytes / 4 > MAX_NEGOTIATE_SAMPLES) {
    gst_caps_unref (caps);
    return 0;
  }
  for (size_t i = 0; i < N_ELEMENTS; i++) {
    GstHarness *h = harness[i];
    GstSegment seg;
    GstBuffer *out;
    if (!gst_pad_push_event (h->srcpad, gst_event_new_caps (caps)))
      continue;
    gst_segment_init (&seg, GST_FORMAT_TIME);
    gst_pad_push_event (h->srcpad, gst_event_new_segment (&seg));
    if (bytes > 0 && bytes <= MAX_PUSH_BYTES) {
      GstBuffer *b = gst_buffer_new_allocate (NULL, bytes, NULL);
      gst_buffer_memset (b, 0, size ? data[0] : 0, bytes);
      gst_harness_push (h, b);
    }
    while ((out = gst_harness_try_pull (h)))
      gst_buffer_unref (out);
    /* drop the events the element sent downstream and upstream (the
     * harness queues both for ever otherwise) */
    {
      GstEvent *e;
      while ((e = gst_harness_try_pull_event (h)))
        gst_event_unref (e);
      while ((e = gst_harness_try_pull_upstream_event (h)))
        gst_event_unref (e);
    }
  }
  gst_caps_unref (caps);
  return 0;
}
