/* gsthapticsink.c: hapticsink. Three threads (docs/haptics.md, "Threads"):
 *   - the streaming thread (render) copies the newest surface into the
 *     triple buffer and feeds the watchdog;
 *   - the servo thread ticks at `rate` on absolute deadlines: read the
 *     probe, render the force (core/haptics/render.c), write it, push a log row;
 *     it takes no lock the stream holds and allocates nothing in its loop;
 *   - the housekeeping thread drains the log ring into the CSV file and
 *     posts the 'haptic-stats' message about once a second.
 */
#include "gsthapticsink.h"
#include "skinelements.h"
#include "skinfield.h"
#include "skinmeta.h"

#include "haptics/devices/gpio.h"
#include "haptics/devices/device.h"
#include "haptics/servo_tick.h"
#include "haptics/render.h"
#include "haptics/log_ring.h"
#include "haptics/triple_buffer.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

GST_DEBUG_CATEGORY_STATIC (sr_haptic_sink_debug);
#define GST_CAT_DEFAULT sr_haptic_sink_debug

#define DEFAULT_DEVICE SR_HAPTIC_DEVICE_SIM
#define DEFAULT_RATE 1000
#define DEFAULT_MAX_FORCE 3.3
#define DEFAULT_STIFFNESS 400.0
#define DEFAULT_WATCHDOG 100
#define DEFAULT_RAMP_TIME 20
#define DEFAULT_SLEW_RATE 1000.0
#define DEFAULT_MM_PER_PIXEL 0.1
#define DEFAULT_MM_PER_HEIGHT 0.1
#define DEFAULT_TEXTURE_GAIN 0.3
#define DEFAULT_FRICTION 0.2
#define DEFAULT_FRICTION_GAIN 1.0
#define DEFAULT_FRICTION_MAX 1.5
#define DEFAULT_VENDOR_ID 0x1209
#define DEFAULT_PRODUCT_ID 0x0001
#define DEFAULT_FOOTSWITCH_MODE SR_HAPTIC_FOOTSWITCH_HOLD
#define DEFAULT_VIBRO_SCALE 1.0
#define DEFAULT_SIM_SPEED 20.0
#define DEFAULT_SIM_DEPTH 0.5
#define DEFAULT_SIM_LINES 8
#define LOG_RING_ROWS 16384     /* 16 s at 1 kHz before rows are dropped */
#define FOOTSWITCH_DEBOUNCE 10  /* ticks */
#define VIBRO_PERIOD 10         /* ticks: 100 Hz PWM at 1 kHz */

enum {
  PROP_0,
  PROP_DEVICE,
  PROP_RATE,
  PROP_MAX_FORCE,
  PROP_STIFFNESS,
  PROP_WATCHDOG,
  PROP_RAMP_TIME,
  PROP_SLEW_RATE,
  PROP_LOG_FILE,
  PROP_MM_PER_PIXEL,
  PROP_MM_PER_HEIGHT,
  PROP_ORIGIN_X,
  PROP_ORIGIN_Y,
  PROP_ORIGIN_Z,
  PROP_TEXTURE_GAIN,
  PROP_FRICTION,
  PROP_FRICTION_GAIN,
  PROP_FRICTION_MAX,
  PROP_VENDOR_ID,
  PROP_PRODUCT_ID,
  PROP_SERIAL,
  PROP_PATH,
  PROP_GPIO_CHIP,
  PROP_FOOTSWITCH_LINE,
  PROP_FOOTSWITCH_MODE,
  PROP_FOOTSWITCH_ACTIVE_LOW,
  PROP_VIBRO_LINE,
  PROP_VIBRO_SCALE,
  PROP_FREEZE,
  PROP_PRIORITY,
  PROP_SPIN,
  PROP_MESSAGE,
  PROP_SIM_SPEED,
  PROP_SIM_DEPTH,
  PROP_SIM_LINES,
  PROP_SIM_UNPLUG_AFTER,
};

/* What the servo publishes about once a second (seqlock below). */
typedef struct {
  gdouble rate;                 /* achieved ticks per second, last window */
  gdouble late_fraction;        /* of the window's ticks, late > 1 period */
  gdouble max_lateness_us;      /* window */
  gdouble peak_force;           /* N, window */
  guint64 ticks;                /* since start */
  guint64 missed;               /* ticks late by more than one period */
  guint64 skipped;              /* deadlines given up to catch up */
  gboolean contact;
  gboolean frozen;
  gboolean final;               /* the last, partial window at stop */
} HapticStats;

struct _SrHapticSink {
  GstBaseSink parent;

  /* properties, under the object lock (params: under params_lock) */
  SrHapticDeviceKind device;
  guint rate;
  guint watchdog_ms;
  gchar *log_file;
  guint vendor_id, product_id;
  gchar *serial, *path;
  gchar *gpio_chip;
  gint footswitch_line;
  SrHapticFootswitchMode footswitch_mode;
  gboolean footswitch_active_low;
  gint vibro_line;
  gdouble vibro_scale;
  gboolean freeze;
  gint priority;
  guint spin_us;
  gboolean message;
  gdouble sim_speed, sim_depth;
  gint sim_lines;
  guint sim_unplug_after_ms;

  GMutex params_lock;
  SrHapticParams params;
  atomic_uint params_gen;       /* bumped on every change */

  /* devices, opened at NULL->READY */
  SrHapticDevice *dev;
  SrGpioLine *footswitch, *vibro;

  /* stream side */
  gboolean is_video;
  gint field_width, field_height;
  gboolean warned_no_finite;    /* streaming thread: warned of a NaN frame */
  SrSurfaceExchange *writer_ex; /* the streaming thread's current exchange */
  GPtrArray *retired;           /* exchanges the servo may still read */

  /* shared with the servo, lock-free */
  _Atomic (SrSurfaceExchange *) exchange;
  _Atomic (SrSurfaceExchange *) hazard; /* the exchange the servo reads */
  atomic_llong last_frame_ns;   /* CLOCK_MONOTONIC of the newest buffer */
  atomic_int playing, eos, quit, failed, fs_frozen, running, force_zero;
  atomic_int stream_error;      /* this element refused a buffer or caps */

  /* servo */
  GThread *servo_thread;
  gint64 start_ns;              /* time origin of the log: start() */
  SrHapticServo servo;
  guint servo_rate;
  guint64 servo_watchdog_ns;
  gint servo_priority;
  gint64 servo_spin_ns;
  gdouble servo_vibro_scale;
  SrFootswitch fs;
  SrVibro vib;

  /* housekeeping */
  GThread *house_thread;
  atomic_int house_quit;
  SrLogRing ring;
  FILE *log;
  atomic_uint stats_seq;
  HapticStats stats;
  gboolean post_message;
};

G_DEFINE_TYPE (SrHapticSink, sr_haptic_sink, GST_TYPE_BASE_SINK);
GST_ELEMENT_REGISTER_DEFINE (hapticsink, "hapticsink", GST_RANK_NONE,
    SR_TYPE_HAPTIC_SINK);

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (SR_FIELD_CAPS ("surface") "; video/x-raw"));

/* ---- enums -------------------------------------------------------------- */

#define SR_TYPE_HAPTIC_DEVICE_KIND (sr_haptic_device_kind_get_type ())
static GType
sr_haptic_device_kind_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {SR_HAPTIC_DEVICE_SIM, "Simulated probe on a scan path", "sim"},
    {SR_HAPTIC_DEVICE_HID, "Raw-HID device (skinrough HID protocol)", "hid"},
    {0, NULL, NULL}
  };
  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("SrHapticDeviceKind", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

#define SR_TYPE_HAPTIC_FOOTSWITCH_MODE (sr_haptic_footswitch_mode_get_type ())
static GType
sr_haptic_footswitch_mode_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {SR_HAPTIC_FOOTSWITCH_HOLD, "Frozen while the switch is pressed", "hold"},
    {SR_HAPTIC_FOOTSWITCH_TOGGLE, "Each press freezes or unfreezes",
        "toggle"},
    {0, NULL, NULL}
  };
  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("SrHapticFootswitchMode", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

/* ---- time --------------------------------------------------------------- */

static inline gint64
mono_ns (void)
{
  struct timespec ts;
  clock_gettime (CLOCK_MONOTONIC, &ts);
  return (gint64) ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static inline struct timespec
ns_to_ts (gint64 ns)
{
  struct timespec ts;
  ts.tv_sec = ns / 1000000000;
  ts.tv_nsec = ns % 1000000000;
  return ts;
}

/* ---- stats seqlock: one writer (servo), one reader (housekeeping) ------- */

static void
stats_publish (SrHapticSink * self, const HapticStats * s)
{
  unsigned q = atomic_load_explicit (&self->stats_seq, memory_order_relaxed);
  atomic_store_explicit (&self->stats_seq, q + 1, memory_order_relaxed);
  atomic_thread_fence (memory_order_release);
  memcpy (&self->stats, s, sizeof *s);
  atomic_store_explicit (&self->stats_seq, q + 2, memory_order_release);
}

static gboolean
stats_read (SrHapticSink * self, HapticStats * s, unsigned *seq)
{
  for (int tries = 0; tries < 100; tries++) {
    unsigned a = atomic_load_explicit (&self->stats_seq, memory_order_acquire);
    if (a & 1)
      continue;
    memcpy (s, &self->stats, sizeof *s);
    atomic_thread_fence (memory_order_acquire);
    if (atomic_load_explicit (&self->stats_seq, memory_order_relaxed) == a) {
      *seq = a;
      return TRUE;
    }
  }
  return FALSE;
}

/* ---- servo thread ------------------------------------------------------- */

static void
post_stream_status (SrHapticSink * self, GstStreamStatusType type)
{
  GstMessage *msg = gst_message_new_stream_status (GST_OBJECT_CAST (self),
      type, GST_ELEMENT_CAST (self));
  GValue val = G_VALUE_INIT;
  g_value_init (&val, G_TYPE_POINTER);
  g_value_set_pointer (&val, g_thread_self ());
  gst_message_set_stream_status_object (msg, &val);
  g_value_unset (&val);
  gst_element_post_message (GST_ELEMENT_CAST (self), msg);
}

/* The hazard-pointer read of the current exchange: publish what we are
 * about to read, then check it is still current, so that the streaming
 * thread never frees it under us. */
static SrSurfaceExchange *
servo_take_exchange (SrHapticSink * self)
{
  for (;;) {
    SrSurfaceExchange *ex = atomic_load (&self->exchange);
    atomic_store (&self->hazard, ex);
    if (atomic_load (&self->exchange) == ex)
      return ex;
  }
}

/* Page faults in the servo loop wait for the process's memory map lock,
 * which a busy streaming thread may hold; fault in the stack and the
 * rendering code once before the first deadline. */
static void __attribute__ ((noinline))
servo_warm_up (SrHapticSink * self)
{
  volatile char stack[64 * 1024];
  static const float z[4] = { 0.0f, 0.0f, 0.0f, 1.0f }, R[4] = { 0 };
  const SrHapticSurface s = { 2, 2, z, R };
  const double probe[3] = { 0.0, 0.0, -1e-3 };
  SrHapticState st;
  SrHapticOutput out;
  for (size_t i = 0; i < sizeof stack; i += 512)
    stack[i] = 0;
  sr_haptic_state_init (&st);
  sr_haptics_render (&st, &self->servo.params, &s, probe, FALSE, 1e-3, &out);
  sr_haptics_render (&st, &self->servo.params, &s, probe, TRUE, 1e-3, &out);
}

/* The window's figures into st (servo_loop's locals). */
#define STATS_FILL(is_final) G_STMT_START { \
  st.rate = win_ticks * 1e9 / (now - win_start); \
  st.late_fraction = win_ticks ? (gdouble) win_late / win_ticks : 0.0; \
  st.max_lateness_us = win_max_late; \
  st.peak_force = win_peak; \
  st.ticks = ticks; \
  st.missed = missed; \
  st.skipped = skipped; \
  st.contact = sv->out.contact; \
  st.frozen = atomic_load (&self->fs_frozen); \
  st.final = (is_final); \
} G_STMT_END

static gpointer
servo_loop (gpointer data)
{
  SrHapticSink *self = data;
  SrHapticServo *sv = &self->servo;
  const gint64 period = 1000000000 / self->servo_rate;
  const gint64 wd_ns = (gint64) self->servo_watchdog_ns;
  gint64 start, log0, deadline, now, prev, win_start, quit_at = 0;
  guint64 n = 0, ticks = 0, missed = 0, skipped = 0, win_ticks = 0,
      win_late = 0;
  gdouble win_peak = 0.0, win_max_late = 0.0;
  guint seen_gen = G_MAXUINT;
  gint vib_level = 0;
  HapticStats st;

  post_stream_status (self, GST_STREAM_STATUS_TYPE_ENTER);
  if (self->servo_priority > 0) {
    struct sched_param sp = { 0 };
    int r;
    sp.sched_priority = self->servo_priority;
    r = pthread_setschedparam (pthread_self (), SCHED_FIFO, &sp);
    if (r != 0)
      GST_WARNING_OBJECT (self, "could not give the servo thread SCHED_FIFO "
          "priority %d: %s", self->servo_priority, g_strerror (r));
  }

  servo_warm_up (self);
  start = mono_ns ();
  log0 = self->start_ns;
  prev = start - period;
  win_start = start;
  deadline = start;
  memset (&st, 0, sizeof st);

  for (;;) {
    struct timespec ts = ns_to_ts (deadline - self->servo_spin_ns);
    const SrHapticSurface *surface = NULL;
    SrSurfaceExchange *ex;
    gboolean stopping, wd = FALSE;
    gint64 late, last_frame;
    int r;

    while (clock_nanosleep (CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) ==
        EINTR);
    /* optional busy wait over the last stretch: the wake-up latency of a
     * sleeping thread (tens to hundreds of us) becomes a few us */
    now = mono_ns ();
    while (now < deadline && self->servo_spin_ns > 0)
      now = mono_ns ();
    late = now - deadline;
    if (late > period)
      missed++, win_late++;
    if (late > win_max_late * 1e3)
      win_max_late = late * 1e-3;

    ex = servo_take_exchange (self);
    if (ex)
      surface = sr_surface_exchange_acquire (ex);

    /* property changes, without ever waiting for the lock */
    if (atomic_load (&self->params_gen) != seen_gen &&
        g_mutex_trylock (&self->params_lock)) {
      seen_gen = atomic_load (&self->params_gen);
      sv->params = self->params;
      g_mutex_unlock (&self->params_lock);
    }

    if (self->footswitch) {
      gboolean f = sr_footswitch_update (&self->fs,
          sr_gpio_get (self->footswitch));
      atomic_store (&self->fs_frozen, f);
    }

    last_frame = atomic_load (&self->last_frame_ns);
    if (wd_ns > 0 && last_frame > 0 && now - last_frame > wd_ns)
      wd = TRUE;
    stopping = !atomic_load (&self->playing) || atomic_load (&self->eos) ||
        atomic_load (&self->quit) || atomic_load (&self->stream_error) || wd;

    r = sr_haptic_servo_tick (sv, surface, (gdouble) (n * period) * 1e-9,
        (now - prev) * 1e-9, stopping);
    prev = now;
    ticks++;
    win_ticks++;

    if (self->vibro) {
      gdouble duty = sv->out.contact ? sv->out.roughness /
          self->servo_vibro_scale : 0.0;
      gint level = sr_vibro_update (&self->vib, stopping ? 0.0 : duty);
      if (level != vib_level && sr_gpio_set (self->vibro, level) == 0)
        vib_level = level;
    }

    if (self->log) {
      SrLogRow row;
      row.v[0] = (now - log0) * 1e-9;
      memcpy (&row.v[1], sv->sample.pos, 3 * sizeof (double));
      memcpy (&row.v[4], sv->out.force, 3 * sizeof (double));
      sr_log_ring_push (&self->ring, &row);
    }
    if (sv->out.magnitude > win_peak)
      win_peak = sv->out.magnitude;
    atomic_store (&self->force_zero, sv->out.magnitude == 0.0);

    if (r != SR_HAPTIC_OK) {
      atomic_store (&self->failed, 1);
      atomic_store (&self->force_zero, 1);
      break;
    }

    if (now - win_start >= 1000000000) {
      STATS_FILL (FALSE);
      stats_publish (self, &st);
      win_start = now;
      win_ticks = win_late = 0;
      win_peak = win_max_late = 0.0;
    }

    if (atomic_load (&self->quit)) {
      /* ramp down first; bounded in case the ramp never completes */
      if (!quit_at)
        quit_at = now;
      if (sv->out.magnitude == 0.0 || now - quit_at > 500000000)
        break;
    }

    n++;
    deadline = start + (gint64) n * period;
    if (now - deadline >= period) {
      /* more than a period behind: give up the deadlines in between */
      guint64 k = (guint64) ((now - start) / period) + 1;
      skipped += k - n;
      n = k;
      deadline = start + (gint64) n * period;
    }
  }

  /* the last, partial window, so totals reach the bus on stop */
  if (now > win_start) {
    STATS_FILL (TRUE);
    stats_publish (self, &st);
  }

  if (atomic_load (&self->failed)) {
    SrHapticDevice *d = sv->dev;
    GST_ELEMENT_ERROR (self, RESOURCE, READ,
        ("The haptic device %s failed (%s); the force loop has stopped and "
            "the force is zero.", d->name, sr_haptic_status_name (sv->failed)),
        ("%s", d->error));
  } else {
    const double zero[3] = { 0.0, 0.0, 0.0 };
    sr_haptic_device_write (sv->dev, zero, 0);
  }
  if (self->vibro)
    sr_gpio_set (self->vibro, 0);
  atomic_store (&self->hazard, NULL);
  post_stream_status (self, GST_STREAM_STATUS_TYPE_LEAVE);
  return NULL;
}

/* ---- housekeeping thread ------------------------------------------------ */

static void
drain_log (SrHapticSink * self)
{
  SrLogRow rows[256];
  size_t n;
  if (!self->log)
    return;
  while ((n = sr_log_ring_pop (&self->ring, rows, G_N_ELEMENTS (rows))) > 0) {
    for (size_t i = 0; i < n; i++) {
      const double *v = rows[i].v;
      fprintf (self->log, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", v[0], v[1],
          v[2], v[3], v[4], v[5], v[6]);
    }
  }
}

static gpointer
house_loop (gpointer data)
{
  SrHapticSink *self = data;
  unsigned posted = 0;
  for (;;) {
    HapticStats st;
    unsigned seq;
    gboolean last = atomic_load (&self->house_quit);
    drain_log (self);
    if (self->post_message && stats_read (self, &st, &seq) && seq != posted
        && seq != 0) {
      GstStructure *s = gst_structure_new ("haptic-stats",
          "rate", G_TYPE_DOUBLE, st.rate,
          "ticks", G_TYPE_UINT64, st.ticks,
          "missed-deadlines", G_TYPE_UINT64, st.missed,
          "skipped-deadlines", G_TYPE_UINT64, st.skipped,
          "late-fraction", G_TYPE_DOUBLE, st.late_fraction,
          "max-lateness", G_TYPE_DOUBLE, st.max_lateness_us,
          "peak-force", G_TYPE_DOUBLE, st.peak_force,
          "contact", G_TYPE_BOOLEAN, st.contact,
          "frozen", G_TYPE_BOOLEAN, st.frozen,
          "final", G_TYPE_BOOLEAN, st.final,
          "dropped-log-rows", G_TYPE_UINT64,
          (guint64) atomic_load (&self->ring.dropped), NULL);
      posted = seq;
      gst_element_post_message (GST_ELEMENT_CAST (self),
          gst_message_new_element (GST_OBJECT_CAST (self), s));
    }
    if (last)
      break;
    g_usleep (10000);
  }
  if (self->log)
    fflush (self->log);
  return NULL;
}

/* ---- surface exchange (streaming thread) -------------------------------- */

static void
free_retired (SrHapticSink * self, gboolean all)
{
  SrSurfaceExchange *h = atomic_load (&self->hazard);
  for (guint i = 0; i < self->retired->len;) {
    SrSurfaceExchange *ex = g_ptr_array_index (self->retired, i);
    if (all || ex != h) {
      sr_surface_exchange_free (ex);
      g_ptr_array_remove_index_fast (self->retired, i);
    } else
      i++;
  }
}

/* A new size: new slots, swapped in atomically; the old ones are freed
 * once the servo has let go of them (never while it reads them). */
static gboolean
ensure_exchange (SrHapticSink * self, gint w, gint h)
{
  SrSurfaceExchange *nex, *old;
  if (self->writer_ex && self->writer_ex->width == w &&
      self->writer_ex->height == h) {
    if (self->retired->len)
      free_retired (self, FALSE);
    return TRUE;
  }
  nex = sr_surface_exchange_new (w, h);
  if (!nex)
    return FALSE;
  old = atomic_exchange (&self->exchange, nex);
  self->writer_ex = nex;
  if (old)
    g_ptr_array_add (self->retired, old);
  free_retired (self, FALSE);
  GST_DEBUG_OBJECT (self, "surface slots for %dx%d", w, h);
  return TRUE;
}

/* ---- GstBaseSink -------------------------------------------------------- */

static gboolean
sr_haptic_sink_set_caps (GstBaseSink * bsink, GstCaps * caps)
{
  SrHapticSink *self = SR_HAPTIC_SINK (bsink);
  GstStructure *s = gst_caps_get_structure (caps, 0);

  if (gst_structure_has_name (s, "video/x-raw")) {
    /* the surface comes with each buffer's meta, sized there */
    self->is_video = TRUE;
    return TRUE;
  } else {
    SrFieldInfo info;
    gchar *why = NULL;
    if (!sr_field_info_from_caps (&info, caps, &why)) {
      GST_ELEMENT_ERROR (self, STREAM, FORMAT,
          ("hapticsink cannot use these caps: %s", why), (NULL));
      g_free (why);
      return FALSE;
    }
    if (info.kind != SR_FIELD_SURFACE) {
      GST_ELEMENT_ERROR (self, STREAM, FORMAT,
          ("hapticsink takes the surface field, not '%s'",
              sr_field_kind_name (info.kind)), (NULL));
      return FALSE;
    }
    self->is_video = FALSE;
    self->field_width = info.width;
    self->field_height = info.height;
    if (!ensure_exchange (self, info.width, info.height)) {
      GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
          ("Out of memory for %dx%d surface slots", info.width, info.height),
          (NULL));
      return FALSE;
    }
  }
  return TRUE;
}

static GstFlowReturn render_surface (SrHapticSink * self, GstBuffer * buf);

static GstFlowReturn
sr_haptic_sink_render (GstBaseSink * bsink, GstBuffer * buf)
{
  SrHapticSink *self = SR_HAPTIC_SINK (bsink);
  GstFlowReturn ret = render_surface (self, buf);
  /* any error here ramps the force down at once, not after the watchdog */
  if (ret != GST_FLOW_OK)
    atomic_store (&self->stream_error, 1);
  return ret;
}

static GstFlowReturn
render_surface (SrHapticSink * self, GstBuffer * buf)
{
  GstBuffer *surf = buf;
  GstMapInfo map;
  gint w, h;
  gsize plane, need;
  gboolean freeze;

  atomic_store (&self->last_frame_ns, mono_ns ());
  if (atomic_load (&self->failed))
    return GST_FLOW_ERROR;      /* the servo already posted the error */

  GST_OBJECT_LOCK (self);
  freeze = self->freeze;
  GST_OBJECT_UNLOCK (self);

  if (self->is_video) {
    SrSurfaceMeta *m = sr_buffer_get_surface_meta (buf);
    if (!m || !m->surface) {
      GST_ELEMENT_ERROR (self, STREAM, FORMAT,
          ("A video buffer reached hapticsink without the surface meta."),
          ("hapticsink takes the annotated video of roughness, which carries "
              "the surface as SrSurfaceMeta, or application/x-skinfield, "
              "kind=surface; this video/x-raw buffer carries no surface"));
      return GST_FLOW_ERROR;
    }
    surf = m->surface;
    w = m->width;
    h = m->height;
  } else {
    w = self->field_width;
    h = self->field_height;
  }
  if (w < 1 || h < 1) {
    GST_ELEMENT_ERROR (self, STREAM, FORMAT,
        ("The surface has an invalid size %dx%d.", w, h), (NULL));
    return GST_FLOW_ERROR;
  }
  if (!ensure_exchange (self, w, h)) {
    GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
        ("Out of memory for %dx%d surface slots", w, h), (NULL));
    return GST_FLOW_ERROR;
  }
  /* the footswitch (or the freeze property) holds the palpated frame */
  if (freeze || atomic_load (&self->fs_frozen))
    return GST_FLOW_OK;

  plane = (gsize) w * (gsize) h * sizeof (gfloat);
  need = 3 * plane;
  if (!gst_buffer_map (surf, &map, GST_MAP_READ)) {
    GST_ELEMENT_ERROR (self, RESOURCE, READ,
        ("Could not read the surface buffer."), (NULL));
    return GST_FLOW_ERROR;
  }
  if (map.size < need) {
    gst_buffer_unmap (surf, &map);
    GST_ELEMENT_ERROR (self, STREAM, FORMAT,
        ("The surface buffer holds %" G_GSIZE_FORMAT " bytes, but a %dx%d "
            "surface (planes z, K, R) needs %" G_GSIZE_FORMAT ".", map.size,
            w, h, need), (NULL));
    return GST_FLOW_ERROR;
  }
  memcpy (sr_surface_exchange_back_z (self->writer_ex), map.data, plane);
  memcpy (sr_surface_exchange_back_R (self->writer_ex), map.data + 2 * plane,
      plane);
  {
    /* a frame with no finite height renders zero force (docs/haptics.md,
     * H9); say so once per run of such frames */
    const gfloat *z = (const gfloat *) map.data;
    gsize i, n = (gsize) w * h;
    for (i = 0; i < n && !isfinite (z[i]); i++);
    if (i == n && !self->warned_no_finite)
      GST_ELEMENT_WARNING (self, STREAM, FORMAT,
          ("The %dx%d surface has no finite height (all NaN or Inf): the "
              "force is zero until a valid frame arrives.", w, h), (NULL));
    self->warned_no_finite = (i == n);
  }
  gst_buffer_unmap (surf, &map);
  sr_surface_exchange_publish (self->writer_ex);
  return GST_FLOW_OK;
}

static gboolean
sr_haptic_sink_event (GstBaseSink * bsink, GstEvent * event)
{
  SrHapticSink *self = SR_HAPTIC_SINK (bsink);
  switch (GST_EVENT_TYPE (event)) {
    case GST_EVENT_EOS:
      atomic_store (&self->eos, 1);
      /* the force is zero before anyone hears of the EOS */
      if (atomic_load (&self->running)) {
        gint64 until = mono_ns () + 600000000;
        while (!atomic_load (&self->force_zero) && mono_ns () < until)
          g_usleep (1000);
      }
      break;
    case GST_EVENT_STREAM_START:
    case GST_EVENT_FLUSH_STOP:
      atomic_store (&self->eos, 0);
      atomic_store (&self->stream_error, 0);
      break;
    default:
      break;
  }
  return GST_BASE_SINK_CLASS (sr_haptic_sink_parent_class)->event (bsink,
      event);
}

static gboolean
sr_haptic_sink_start (GstBaseSink * bsink)
{
  SrHapticSink *self = SR_HAPTIC_SINK (bsink);
  gchar *log_file;
  GError *err = NULL;

  GST_OBJECT_LOCK (self);
  log_file = g_strdup (self->log_file);
  self->servo_rate = self->rate;
  self->servo_watchdog_ns = (guint64) self->watchdog_ms * 1000000;
  self->servo_priority = self->priority;
  self->servo_spin_ns = MIN ((gint64) self->spin_us * 1000,
      1000000000 / self->rate / 2);
  self->servo_vibro_scale = self->vibro_scale;
  self->post_message = self->message;
  sr_footswitch_init (&self->fs, (SrFootswitchMode) self->footswitch_mode,
      FOOTSWITCH_DEBOUNCE);
  GST_OBJECT_UNLOCK (self);
  sr_vibro_init (&self->vib, VIBRO_PERIOD);

  if (log_file && log_file[0]) {
    self->log = fopen (log_file, "w");
    if (!self->log) {
      GST_ELEMENT_ERROR (self, RESOURCE, OPEN_WRITE,
          ("Could not open the log file '%s' for writing: %s", log_file,
              g_strerror (errno)), (NULL));
      g_free (log_file);
      return FALSE;
    }
    setvbuf (self->log, NULL, _IOFBF, 1 << 16);
    fputs ("t,x,y,z,fx,fy,fz\n", self->log);
    if (!sr_log_ring_init (&self->ring, LOG_RING_ROWS)) {
      fclose (self->log);
      self->log = NULL;
      g_free (log_file);
      GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
          ("Out of memory for the log ring"), (NULL));
      return FALSE;
    }
  } else {
    atomic_init (&self->ring.dropped, 0);
  }
  g_free (log_file);

  g_mutex_lock (&self->params_lock);
  sr_haptic_servo_init (&self->servo, self->dev, &self->params);
  g_mutex_unlock (&self->params_lock);
  atomic_store (&self->params_gen, atomic_load (&self->params_gen) + 1);
  atomic_store (&self->playing, 0);
  atomic_store (&self->eos, 0);
  atomic_store (&self->quit, 0);
  atomic_store (&self->failed, 0);
  atomic_store (&self->stream_error, 0);
  atomic_store (&self->force_zero, 1);
  atomic_store (&self->last_frame_ns, 0);
  atomic_store (&self->house_quit, 0);
  atomic_store (&self->stats_seq, 0);

  self->start_ns = mono_ns ();
  self->house_thread = g_thread_try_new ("hapticsink-house", house_loop, self,
      &err);
  if (self->house_thread)
    self->servo_thread = g_thread_try_new ("hapticsink-servo", servo_loop,
        self, &err);
  if (!self->servo_thread) {
    GST_ELEMENT_ERROR (self, RESOURCE, FAILED,
        ("Could not start the haptic servo thread: %s",
            err ? err->message : "unknown error"), (NULL));
    g_clear_error (&err);
    if (self->house_thread) {
      atomic_store (&self->house_quit, 1);
      g_thread_join (self->house_thread);
      self->house_thread = NULL;
    }
    return FALSE;
  }
  atomic_store (&self->running, 1);
  return TRUE;
}

static gboolean
sr_haptic_sink_stop (GstBaseSink * bsink)
{
  SrHapticSink *self = SR_HAPTIC_SINK (bsink);
  atomic_store (&self->playing, 0);
  atomic_store (&self->quit, 1);
  if (self->servo_thread) {
    g_thread_join (self->servo_thread);
    self->servo_thread = NULL;
  }
  atomic_store (&self->running, 0);
  atomic_store (&self->house_quit, 1);
  if (self->house_thread) {
    g_thread_join (self->house_thread);
    self->house_thread = NULL;
  }
  if (self->log) {
    fclose (self->log);
    self->log = NULL;
    sr_log_ring_clear (&self->ring);
  }
  /* the servo is gone: every exchange can go */
  free_retired (self, TRUE);
  sr_surface_exchange_free (atomic_exchange (&self->exchange, NULL));
  self->writer_ex = NULL;
  return TRUE;
}

/* ---- devices ------------------------------------------------------------ */

static gboolean
open_devices (SrHapticSink * self)
{
  SrHapticDeviceKind kind;
  SrHidConfig hc;
  SrSimPath sp;
  gchar *chip;
  gint fs_line, vib_line;
  gboolean active_low;
  char err[512];

  sr_hid_config_init (&hc);
  sr_sim_path_init (&sp);
  GST_OBJECT_LOCK (self);
  kind = self->device;
  hc.vendor_id = self->vendor_id;
  hc.product_id = self->product_id;
  g_strlcpy (hc.serial, self->serial ? self->serial : "", sizeof hc.serial);
  g_strlcpy (hc.path, self->path ? self->path : "", sizeof hc.path);
  sp.speed_mm_s = self->sim_speed;
  sp.depth_mm = self->sim_depth;
  sp.lines = self->sim_lines;
  sp.fail_after_s = self->sim_unplug_after_ms * 1e-3;
  chip = g_strdup (self->gpio_chip);
  fs_line = self->footswitch_line;
  vib_line = self->vibro_line;
  active_low = self->footswitch_active_low;
  GST_OBJECT_UNLOCK (self);
  g_mutex_lock (&self->params_lock);
  hc.max_force = self->params.max_force;
  g_mutex_unlock (&self->params_lock);

  if (kind == SR_HAPTIC_DEVICE_HID)
    self->dev = sr_haptic_device_new_hid (&hc, NULL, NULL);
  else
    self->dev = sr_haptic_device_new_sim (&sp);
  if (!self->dev) {
    GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
        ("Out of memory for the haptic device"), (NULL));
    goto fail;
  }
  if (sr_haptic_device_open (self->dev) != SR_HAPTIC_OK) {
    GST_ELEMENT_ERROR (self, RESOURCE, NOT_FOUND,
        ("The haptic device %s is not available (not attached, or no "
            "permission to open it).", self->dev->name),
        ("%s", self->dev->error));
    goto fail;
  }
  if ((fs_line >= 0 || vib_line >= 0) && (!chip || !chip[0])) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("A footswitch or vibro line is set but no gpio-chip."), (NULL));
    goto fail;
  }
  if (fs_line >= 0) {
    self->footswitch = sr_gpio_open_input (chip, (unsigned) fs_line,
        active_low, "hapticsink-footswitch", err, sizeof err);
    if (!self->footswitch) {
      GST_ELEMENT_ERROR (self, RESOURCE, NOT_FOUND,
          ("The footswitch GPIO (chip '%s', line %d) is not available.",
              chip, fs_line), ("%s", err));
      goto fail;
    }
  }
  if (vib_line >= 0) {
    self->vibro = sr_gpio_open_output (chip, (unsigned) vib_line,
        "hapticsink-vibro", err, sizeof err);
    if (!self->vibro) {
      GST_ELEMENT_ERROR (self, RESOURCE, NOT_FOUND,
          ("The vibrotactile GPIO (chip '%s', line %d) is not available.",
              chip, vib_line), ("%s", err));
      goto fail;
    }
  }
  g_free (chip);
  return TRUE;

fail:
  g_free (chip);
  sr_gpio_release (self->footswitch);
  sr_gpio_release (self->vibro);
  self->footswitch = self->vibro = NULL;
  sr_haptic_device_free (self->dev);
  self->dev = NULL;
  return FALSE;
}

static void
close_devices (SrHapticSink * self)
{
  sr_gpio_release (self->footswitch);
  sr_gpio_release (self->vibro);
  self->footswitch = self->vibro = NULL;
  sr_haptic_device_free (self->dev);
  self->dev = NULL;
  atomic_store (&self->fs_frozen, 0);
}

static GstStateChangeReturn
sr_haptic_sink_change_state (GstElement * element, GstStateChange transition)
{
  SrHapticSink *self = SR_HAPTIC_SINK (element);
  GstStateChangeReturn ret;

  switch (transition) {
    case GST_STATE_CHANGE_NULL_TO_READY:
      if (!open_devices (self))
        return GST_STATE_CHANGE_FAILURE;
      break;
    case GST_STATE_CHANGE_PAUSED_TO_PLAYING:
      atomic_store (&self->playing, 1);
      break;
    case GST_STATE_CHANGE_PLAYING_TO_PAUSED:
      /* before the base class: the ramp down starts at once */
      atomic_store (&self->playing, 0);
      break;
    default:
      break;
  }

  ret = GST_ELEMENT_CLASS (sr_haptic_sink_parent_class)->change_state (element,
      transition);
  if (ret == GST_STATE_CHANGE_FAILURE) {
    if (transition == GST_STATE_CHANGE_NULL_TO_READY)
      close_devices (self);
    return ret;
  }

  switch (transition) {
    case GST_STATE_CHANGE_READY_TO_NULL:
      close_devices (self);
      break;
    default:
      break;
  }
  return ret;
}

/* ---- properties --------------------------------------------------------- */

static void
set_param (SrHapticSink * self, double *field, double value)
{
  g_mutex_lock (&self->params_lock);
  *field = value;
  g_mutex_unlock (&self->params_lock);
  atomic_fetch_add (&self->params_gen, 1);
}

static double
get_param (SrHapticSink * self, const double *field)
{
  double v;
  g_mutex_lock (&self->params_lock);
  v = *field;
  g_mutex_unlock (&self->params_lock);
  return v;
}

static void
sr_haptic_sink_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  SrHapticSink *self = SR_HAPTIC_SINK (object);
  SrHapticParams *p = &self->params;

  switch (prop_id) {
    case PROP_MAX_FORCE:
      set_param (self, &p->max_force, g_value_get_double (value));
      return;
    case PROP_STIFFNESS:
      set_param (self, &p->stiffness, g_value_get_double (value));
      return;
    case PROP_RAMP_TIME:
      set_param (self, &p->ramp_time, g_value_get_uint (value) * 1e-3);
      return;
    case PROP_SLEW_RATE:
      set_param (self, &p->slew_rate, g_value_get_double (value));
      return;
    case PROP_MM_PER_PIXEL:
      set_param (self, &p->mm_per_pixel, g_value_get_double (value));
      return;
    case PROP_MM_PER_HEIGHT:
      set_param (self, &p->mm_per_height, g_value_get_double (value));
      return;
    case PROP_ORIGIN_X:
      set_param (self, &p->origin_mm[0], g_value_get_double (value));
      return;
    case PROP_ORIGIN_Y:
      set_param (self, &p->origin_mm[1], g_value_get_double (value));
      return;
    case PROP_ORIGIN_Z:
      set_param (self, &p->origin_mm[2], g_value_get_double (value));
      return;
    case PROP_TEXTURE_GAIN:
      set_param (self, &p->texture_gain, g_value_get_double (value));
      return;
    case PROP_FRICTION:
      set_param (self, &p->friction_base, g_value_get_double (value));
      return;
    case PROP_FRICTION_GAIN:
      set_param (self, &p->friction_gain, g_value_get_double (value));
      return;
    case PROP_FRICTION_MAX:
      set_param (self, &p->friction_max, g_value_get_double (value));
      return;
    default:
      break;
  }

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_DEVICE:
      self->device = g_value_get_enum (value);
      break;
    case PROP_RATE:
      self->rate = g_value_get_uint (value);
      break;
    case PROP_WATCHDOG:
      self->watchdog_ms = g_value_get_uint (value);
      break;
    case PROP_LOG_FILE:
      g_free (self->log_file);
      self->log_file = g_value_dup_string (value);
      break;
    case PROP_VENDOR_ID:
      self->vendor_id = g_value_get_uint (value);
      break;
    case PROP_PRODUCT_ID:
      self->product_id = g_value_get_uint (value);
      break;
    case PROP_SERIAL:
      g_free (self->serial);
      self->serial = g_value_dup_string (value);
      break;
    case PROP_PATH:
      g_free (self->path);
      self->path = g_value_dup_string (value);
      break;
    case PROP_GPIO_CHIP:
      g_free (self->gpio_chip);
      self->gpio_chip = g_value_dup_string (value);
      break;
    case PROP_FOOTSWITCH_LINE:
      self->footswitch_line = g_value_get_int (value);
      break;
    case PROP_FOOTSWITCH_MODE:
      self->footswitch_mode = g_value_get_enum (value);
      break;
    case PROP_FOOTSWITCH_ACTIVE_LOW:
      self->footswitch_active_low = g_value_get_boolean (value);
      break;
    case PROP_VIBRO_LINE:
      self->vibro_line = g_value_get_int (value);
      break;
    case PROP_VIBRO_SCALE:
      self->vibro_scale = g_value_get_double (value);
      break;
    case PROP_FREEZE:
      self->freeze = g_value_get_boolean (value);
      break;
    case PROP_PRIORITY:
      self->priority = g_value_get_int (value);
      break;
    case PROP_SPIN:
      self->spin_us = g_value_get_uint (value);
      break;
    case PROP_MESSAGE:
      self->message = g_value_get_boolean (value);
      break;
    case PROP_SIM_SPEED:
      self->sim_speed = g_value_get_double (value);
      break;
    case PROP_SIM_DEPTH:
      self->sim_depth = g_value_get_double (value);
      break;
    case PROP_SIM_LINES:
      self->sim_lines = g_value_get_int (value);
      break;
    case PROP_SIM_UNPLUG_AFTER:
      self->sim_unplug_after_ms = g_value_get_uint (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
sr_haptic_sink_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  SrHapticSink *self = SR_HAPTIC_SINK (object);
  SrHapticParams *p = &self->params;

  switch (prop_id) {
    case PROP_MAX_FORCE:
      g_value_set_double (value, get_param (self, &p->max_force));
      return;
    case PROP_STIFFNESS:
      g_value_set_double (value, get_param (self, &p->stiffness));
      return;
    case PROP_RAMP_TIME:
      g_value_set_uint (value,
          (guint) lround (get_param (self, &p->ramp_time) * 1e3));
      return;
    case PROP_SLEW_RATE:
      g_value_set_double (value, get_param (self, &p->slew_rate));
      return;
    case PROP_MM_PER_PIXEL:
      g_value_set_double (value, get_param (self, &p->mm_per_pixel));
      return;
    case PROP_MM_PER_HEIGHT:
      g_value_set_double (value, get_param (self, &p->mm_per_height));
      return;
    case PROP_ORIGIN_X:
      g_value_set_double (value, get_param (self, &p->origin_mm[0]));
      return;
    case PROP_ORIGIN_Y:
      g_value_set_double (value, get_param (self, &p->origin_mm[1]));
      return;
    case PROP_ORIGIN_Z:
      g_value_set_double (value, get_param (self, &p->origin_mm[2]));
      return;
    case PROP_TEXTURE_GAIN:
      g_value_set_double (value, get_param (self, &p->texture_gain));
      return;
    case PROP_FRICTION:
      g_value_set_double (value, get_param (self, &p->friction_base));
      return;
    case PROP_FRICTION_GAIN:
      g_value_set_double (value, get_param (self, &p->friction_gain));
      return;
    case PROP_FRICTION_MAX:
      g_value_set_double (value, get_param (self, &p->friction_max));
      return;
    default:
      break;
  }

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_DEVICE:
      g_value_set_enum (value, self->device);
      break;
    case PROP_RATE:
      g_value_set_uint (value, self->rate);
      break;
    case PROP_WATCHDOG:
      g_value_set_uint (value, self->watchdog_ms);
      break;
    case PROP_LOG_FILE:
      g_value_set_string (value, self->log_file);
      break;
    case PROP_VENDOR_ID:
      g_value_set_uint (value, self->vendor_id);
      break;
    case PROP_PRODUCT_ID:
      g_value_set_uint (value, self->product_id);
      break;
    case PROP_SERIAL:
      g_value_set_string (value, self->serial);
      break;
    case PROP_PATH:
      g_value_set_string (value, self->path);
      break;
    case PROP_GPIO_CHIP:
      g_value_set_string (value, self->gpio_chip);
      break;
    case PROP_FOOTSWITCH_LINE:
      g_value_set_int (value, self->footswitch_line);
      break;
    case PROP_FOOTSWITCH_MODE:
      g_value_set_enum (value, self->footswitch_mode);
      break;
    case PROP_FOOTSWITCH_ACTIVE_LOW:
      g_value_set_boolean (value, self->footswitch_active_low);
      break;
    case PROP_VIBRO_LINE:
      g_value_set_int (value, self->vibro_line);
      break;
    case PROP_VIBRO_SCALE:
      g_value_set_double (value, self->vibro_scale);
      break;
    case PROP_FREEZE:
      g_value_set_boolean (value, self->freeze);
      break;
    case PROP_PRIORITY:
      g_value_set_int (value, self->priority);
      break;
    case PROP_SPIN:
      g_value_set_uint (value, self->spin_us);
      break;
    case PROP_MESSAGE:
      g_value_set_boolean (value, self->message);
      break;
    case PROP_SIM_SPEED:
      g_value_set_double (value, self->sim_speed);
      break;
    case PROP_SIM_DEPTH:
      g_value_set_double (value, self->sim_depth);
      break;
    case PROP_SIM_LINES:
      g_value_set_int (value, self->sim_lines);
      break;
    case PROP_SIM_UNPLUG_AFTER:
      g_value_set_uint (value, self->sim_unplug_after_ms);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
sr_haptic_sink_finalize (GObject * object)
{
  SrHapticSink *self = SR_HAPTIC_SINK (object);
  close_devices (self);
  free_retired (self, TRUE);
  g_ptr_array_unref (self->retired);
  sr_surface_exchange_free (atomic_load (&self->exchange));
  g_free (self->log_file);
  g_free (self->serial);
  g_free (self->path);
  g_free (self->gpio_chip);
  g_mutex_clear (&self->params_lock);
  G_OBJECT_CLASS (sr_haptic_sink_parent_class)->finalize (object);
}

#define PFLAGS (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS)
#define PFLAGS_READY (PFLAGS | GST_PARAM_MUTABLE_READY)
#define PFLAGS_PLAYING (PFLAGS | GST_PARAM_MUTABLE_PLAYING)

static void
sr_haptic_sink_class_init (SrHapticSinkClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseSinkClass *bsink_class = GST_BASE_SINK_CLASS (klass);

  GST_DEBUG_CATEGORY_INIT (sr_haptic_sink_debug, "hapticsink", 0,
      "haptic palpation of the skin surface");

  gobject_class->set_property = sr_haptic_sink_set_property;
  gobject_class->get_property = sr_haptic_sink_get_property;
  gobject_class->finalize = sr_haptic_sink_finalize;

  /* device */
  g_object_class_install_property (gobject_class, PROP_DEVICE,
      g_param_spec_enum ("device", "Device", "Haptic device backend: sim (a "
          "probe on a scan path) or hid (the raw-HID protocol of "
          "docs/haptics.md). Default sim", SR_TYPE_HAPTIC_DEVICE_KIND,
          DEFAULT_DEVICE, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_RATE,
      g_param_spec_uint ("rate", "Rate", "Servo rate in Hz (100 to 10000). "
          "Default 1000", 100, 10000, DEFAULT_RATE, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_PRIORITY,
      g_param_spec_int ("priority", "Priority", "SCHED_FIFO priority of the "
          "servo thread (1 to 99; 0 leaves the scheduling alone, for an "
          "application to set on the STREAM_STATUS message). Default 0",
          0, 99, 0, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_SPIN,
      g_param_spec_uint ("spin", "Spin", "Microseconds the servo busy-waits "
          "before each deadline instead of sleeping (0 to 5000, at most half "
          "a period): better timing for that much CPU. Default 0", 0, 5000, 0,
          PFLAGS_READY));
  /* rendering */
  g_object_class_install_property (gobject_class, PROP_STIFFNESS,
      g_param_spec_double ("stiffness", "Stiffness", "Penalty stiffness k in "
          "N/m (0 to 10000). Default 400", 0.0, 10000.0, DEFAULT_STIFFNESS,
          PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_TEXTURE_GAIN,
      g_param_spec_double ("texture-gain", "Texture gain", "Lateral texture "
          "force per unit slope and newton of normal force (0 to 10). "
          "Default 0.3", 0.0, 10.0, DEFAULT_TEXTURE_GAIN, PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_FRICTION,
      g_param_spec_double ("friction", "Friction", "Friction coefficient on "
          "a smooth surface, mu0 (0 to 2). Default 0.2", 0.0, 2.0,
          DEFAULT_FRICTION, PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_FRICTION_GAIN,
      g_param_spec_double ("friction-gain", "Friction gain", "Increase of the "
          "friction coefficient per unit of roughness R: mu = mu0 + gain R "
          "(0 to 100). Default 1", 0.0, 100.0, DEFAULT_FRICTION_GAIN,
          PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_FRICTION_MAX,
      g_param_spec_double ("friction-max", "Friction max", "Upper limit of "
          "the friction coefficient (0 to 5). Default 1.5", 0.0, 5.0,
          DEFAULT_FRICTION_MAX, PFLAGS_PLAYING));
  /* workspace */
  g_object_class_install_property (gobject_class, PROP_MM_PER_PIXEL,
      g_param_spec_double ("mm-per-pixel", "mm per pixel", "Workspace scale: "
          "device millimetres per grid step of the surface (0.001 to 100). "
          "Default 0.1", 0.001, 100.0, DEFAULT_MM_PER_PIXEL, PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_MM_PER_HEIGHT,
      g_param_spec_double ("mm-per-height", "mm per height unit", "Workspace "
          "scale: device millimetres per unit of surface height (0 to 100). "
          "Default 0.1", 0.0, 100.0, DEFAULT_MM_PER_HEIGHT, PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_ORIGIN_X,
      g_param_spec_double ("origin-x", "Origin x", "Device x in mm under the "
          "surface centre (-1000 to 1000). Default 0", -1000.0, 1000.0, 0.0,
          PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_ORIGIN_Y,
      g_param_spec_double ("origin-y", "Origin y", "Device y in mm under the "
          "surface centre (-1000 to 1000). Default 0", -1000.0, 1000.0, 0.0,
          PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_ORIGIN_Z,
      g_param_spec_double ("origin-z", "Origin z", "Device z in mm of "
          "surface height 0 (-1000 to 1000). Default 0", -1000.0, 1000.0, 0.0,
          PFLAGS_PLAYING));
  /* safety */
  g_object_class_install_property (gobject_class, PROP_MAX_FORCE,
      g_param_spec_double ("max-force", "Max force", "Limit of the force "
          "magnitude in N (0 to 50). Default 3.3", 0.0, 50.0,
          DEFAULT_MAX_FORCE, PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_SLEW_RATE,
      g_param_spec_double ("slew-rate", "Slew rate", "Limit of the rate of "
          "change of the force in N/s (0 = no limit, up to 1000000). "
          "Default 1000", 0.0, 1e6, DEFAULT_SLEW_RATE, PFLAGS_PLAYING));
  g_object_class_install_property (gobject_class, PROP_WATCHDOG,
      g_param_spec_uint ("watchdog", "Watchdog", "Milliseconds without a new "
          "frame after which the force ramps to zero (0 = off, up to 60000). "
          "Default 100", 0, 60000, DEFAULT_WATCHDOG, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_RAMP_TIME,
      g_param_spec_uint ("ramp-time", "Ramp time", "Milliseconds for the "
          "force gain to ramp from 1 to 0 on EOS, PAUSED, watchdog, and back "
          "up (0 = immediate, up to 1000). Default 20", 0, 1000,
          DEFAULT_RAMP_TIME, PFLAGS_PLAYING));
  /* log and messages */
  g_object_class_install_property (gobject_class, PROP_LOG_FILE,
      g_param_spec_string ("log-file", "Log file", "CSV file, one row per "
          "servo tick: t,x,y,z,fx,fy,fz (s since start, probe m, force N). "
          "Default none", NULL, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_MESSAGE,
      g_param_spec_boolean ("message", "Message", "Post the 'haptic-stats' "
          "element message about once a second. Default true", TRUE,
          PFLAGS_READY));
  /* hid */
  g_object_class_install_property (gobject_class, PROP_VENDOR_ID,
      g_param_spec_uint ("vendor-id", "Vendor ID", "USB vendor ID of the HID "
          "device (0 to 0xffff). Default 0x1209 (pid.codes)", 0, 0xffff,
          DEFAULT_VENDOR_ID, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_PRODUCT_ID,
      g_param_spec_uint ("product-id", "Product ID", "USB product ID of the "
          "HID device (0 to 0xffff). Default 0x0001", 0, 0xffff,
          DEFAULT_PRODUCT_ID, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_SERIAL,
      g_param_spec_string ("serial", "Serial", "Serial number of the HID "
          "device, to pick one of several. Default any", NULL, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_PATH,
      g_param_spec_string ("path", "Path", "hidraw path of the HID device "
          "(e.g. /dev/hidraw3); overrides the IDs. Default none", NULL,
          PFLAGS_READY));
  /* gpio */
  g_object_class_install_property (gobject_class, PROP_GPIO_CHIP,
      g_param_spec_string ("gpio-chip", "GPIO chip", "GPIO chip of the "
          "footswitch and vibro lines: name, path, label or number "
          "(libgpiod). Default none", NULL, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_FOOTSWITCH_LINE,
      g_param_spec_int ("footswitch-line", "Footswitch line", "GPIO line "
          "offset of the footswitch, which freezes the palpated frame (-1 = "
          "none, up to 1023). Default -1", -1, 1023, -1, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_FOOTSWITCH_MODE,
      g_param_spec_enum ("footswitch-mode", "Footswitch mode", "hold: frozen "
          "while pressed; toggle: each press freezes or unfreezes. Default "
          "hold", SR_TYPE_HAPTIC_FOOTSWITCH_MODE, DEFAULT_FOOTSWITCH_MODE,
          PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_FOOTSWITCH_ACTIVE_LOW,
      g_param_spec_boolean ("footswitch-active-low", "Footswitch active low",
          "The footswitch pulls the line low when pressed (pull-up bias on). "
          "Default true", TRUE, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_VIBRO_LINE,
      g_param_spec_int ("vibro-line", "Vibro line", "GPIO line offset of a "
          "vibrotactile actuator, pulsed with a duty cycle R / vibro-scale "
          "while in contact (-1 = none, up to 1023). Default -1", -1, 1023,
          -1, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_VIBRO_SCALE,
      g_param_spec_double ("vibro-scale", "Vibro scale", "Roughness R that "
          "gives a 100% vibro duty cycle (0.000001 to 1000000). Default 1",
          1e-6, 1e6, DEFAULT_VIBRO_SCALE, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_FREEZE,
      g_param_spec_boolean ("freeze", "Freeze", "Keep palpating the current "
          "frame while the video goes on (as the footswitch does). Default "
          "false", FALSE, PFLAGS_PLAYING));
  /* sim */
  g_object_class_install_property (gobject_class, PROP_SIM_SPEED,
      g_param_spec_double ("sim-speed", "Sim speed", "Speed of the sim probe "
          "along its scan path in mm/s (0.01 to 1000). Default 20", 0.01,
          1000.0, DEFAULT_SIM_SPEED, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_SIM_DEPTH,
      g_param_spec_double ("sim-depth", "Sim depth", "Depth of the sim probe "
          "below the surface in mm (0 to 10). Default 0.5", 0.0, 10.0,
          DEFAULT_SIM_DEPTH, PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_SIM_LINES,
      g_param_spec_int ("sim-lines", "Sim lines", "Raster lines of the sim "
          "scan path (1 to 1000). Default 8", 1, 1000, DEFAULT_SIM_LINES,
          PFLAGS_READY));
  g_object_class_install_property (gobject_class, PROP_SIM_UNPLUG_AFTER,
      g_param_spec_uint ("sim-unplug-after", "Sim unplug after", "The sim "
          "device acts as unplugged this many ms after the servo starts, to "
          "try an application's error handling (0 = never, up to 3600000). "
          "Default 0", 0, 3600000, 0, PFLAGS_READY));

  gst_element_class_add_static_pad_template (element_class, &sink_template);
  gst_element_class_set_static_metadata (element_class,
      "Haptic surface sink", "Sink/Haptic",
      "Renders the skin surface and its roughness as force on a haptic "
      "device at about 1 kHz, with force, slew and watchdog limits",
      "skinrough");

  element_class->change_state =
      GST_DEBUG_FUNCPTR (sr_haptic_sink_change_state);
  bsink_class->set_caps = GST_DEBUG_FUNCPTR (sr_haptic_sink_set_caps);
  bsink_class->render = GST_DEBUG_FUNCPTR (sr_haptic_sink_render);
  bsink_class->event = GST_DEBUG_FUNCPTR (sr_haptic_sink_event);
  bsink_class->start = GST_DEBUG_FUNCPTR (sr_haptic_sink_start);
  bsink_class->stop = GST_DEBUG_FUNCPTR (sr_haptic_sink_stop);

  /* the meta this element reads is registered by the plugin itself */
  sr_surface_meta_get_info ();
  gst_type_mark_as_plugin_api (SR_TYPE_HAPTIC_DEVICE_KIND, 0);
  gst_type_mark_as_plugin_api (SR_TYPE_HAPTIC_FOOTSWITCH_MODE, 0);
}

static void
sr_haptic_sink_init (SrHapticSink * self)
{
  self->device = DEFAULT_DEVICE;
  self->rate = DEFAULT_RATE;
  self->watchdog_ms = DEFAULT_WATCHDOG;
  self->vendor_id = DEFAULT_VENDOR_ID;
  self->product_id = DEFAULT_PRODUCT_ID;
  self->footswitch_line = -1;
  self->footswitch_mode = DEFAULT_FOOTSWITCH_MODE;
  self->footswitch_active_low = TRUE;
  self->vibro_line = -1;
  self->vibro_scale = DEFAULT_VIBRO_SCALE;
  self->message = TRUE;
  self->sim_speed = DEFAULT_SIM_SPEED;
  self->sim_depth = DEFAULT_SIM_DEPTH;
  self->sim_lines = DEFAULT_SIM_LINES;

  g_mutex_init (&self->params_lock);
  sr_haptic_params_init (&self->params);
  self->params.max_force = DEFAULT_MAX_FORCE;
  self->params.stiffness = DEFAULT_STIFFNESS;
  self->params.slew_rate = DEFAULT_SLEW_RATE;
  self->params.ramp_time = DEFAULT_RAMP_TIME * 1e-3;
  self->params.mm_per_pixel = DEFAULT_MM_PER_PIXEL;
  self->params.mm_per_height = DEFAULT_MM_PER_HEIGHT;
  self->params.texture_gain = DEFAULT_TEXTURE_GAIN;
  self->params.friction_base = DEFAULT_FRICTION;
  self->params.friction_gain = DEFAULT_FRICTION_GAIN;
  self->params.friction_max = DEFAULT_FRICTION_MAX;
  atomic_init (&self->params_gen, 0);

  self->retired = g_ptr_array_new ();
  atomic_init (&self->exchange, NULL);
  atomic_init (&self->hazard, NULL);
  atomic_init (&self->last_frame_ns, 0);
  atomic_init (&self->playing, 0);
  atomic_init (&self->eos, 0);
  atomic_init (&self->quit, 0);
  atomic_init (&self->failed, 0);
  atomic_init (&self->stream_error, 0);
  atomic_init (&self->fs_frozen, 0);
  atomic_init (&self->running, 0);
  atomic_init (&self->force_zero, 1);
  atomic_init (&self->house_quit, 0);
  atomic_init (&self->stats_seq, 0);
  /* the surface is rendered when it arrives, not at its timestamp */
  gst_base_sink_set_sync (GST_BASE_SINK (self), FALSE);
}
