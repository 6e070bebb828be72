/* elemtest.h: what the skinstretch, bilateral and sobelgrad element tests
 * (test_skinstretch.c, test_bilateral.c, test_sobelgrad.c, the chain case of
 * test_pre_pipeline.c) share: the sizes and formats they walk, caps, frames
 * with the values the test reads back itself, and bus and blurb checks. */
#ifndef SR_TESTS_PRE_ELEMTEST_H
#define SR_TESTS_PRE_ELEMTEST_H

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>

#include "skinmeta.h"
#include "testutil.h"

/* Frame sizes every element walks: an odd one whose strides are padded,
 * and the degenerate ones. */
extern const int elem_sizes[][2];
extern const int elem_n_sizes;
/* Seeds a generator with `seed`, then runs fn (rng, w, h) for each size of
 * elem_sizes in turn. */
void elem_each_size (uint64_t seed, void (*fn) (SrTestRng * rng, int w,
        int h));

/* Where the test finds the grey value of each format: the byte offsets of
 * R, G, B in a pixel of plane 0 (grey formats: r = the value's byte). */
typedef struct {
  const char *name;
  int rgb;                      /* 1: R/G/B offsets, 0: one grey/Y byte */
  int r, g, b;
  int pstride;                  /* bytes between pixels in plane 0 */
  int gray16;
} FormatDesc;

/* The 11 formats of skinstretch's template; [0] is GRAY8, [2] RGB. */
extern const FormatDesc elem_formats[];
extern const int elem_n_formats;

GstCaps *video_caps (const char *fmt, int w, int h);
GstCaps *field_caps (const char *kind, int w, int h);

/* The plugin registered the meta API; the copy of skinmeta.c linked into
 * the test program must not register it a second time, so look it up. */
SrSourceFrameMeta *source_meta (GstBuffer * b);

/* Random video frame laid out by GstVideoInfo (strides padded for odd
 * widths); `expect` gets the luma the test reads from the bytes. */
GstBuffer *make_video_frame (const FormatDesc * F, const GstVideoInfo * vi,
    SrTestRng * rng, int constant, double *expect);

/* A w x h field of uniform random values; `copy` gets them as doubles. */
GstBuffer *random_field (SrTestRng * rng, int w, int h, double *copy);
/* A field holding v[0..n) as float32. */
GstBuffer *field_from (const double *v, int n);

/* Largest |out - ref| over n floats; fails unless out holds n floats. */
double max_diff_buffer (GstBuffer * out, const double *ref, size_t n);

/* A bus of the harness's element, to read its error messages. */
GstBus *harness_bus (GstHarness * hs);
/* Pops the error message on the bus, which must mention `needle`. */
void expect_error (GstBus * bus, const char *needle);

/* Pushes a buffer of `bytes` bytes into hs, which must answer
 * GST_FLOW_ERROR with an error message on bus mentioning needle. */
void expect_size_error (GstHarness * hs, GstBus * bus, gsize bytes,
    const char *needle);

/* A fresh harness of element with src caps: its first buffer (bytes long)
 * must be refused with GST_FLOW_NOT_NEGOTIATED. Takes caps. */
void expect_not_negotiated (const char *element, GstCaps * caps, gsize bytes);

/* A suite holding one test case, both called name; timeout in seconds, 0
 * for Check's default. The case comes back through tc. */
Suite *elem_suite (const char *name, int timeout, TCase ** tc);

/* Every property the element declares itself states its default (and the
 * unit where it has one) and is mutable in PLAYING. */
void check_inspect_blurbs (const char *element);

#endif
