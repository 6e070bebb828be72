/* haptics/servo.c: the servo runtime, see servo.h. */
#include "haptics/servo.h"

#include "haptics/log_ring.h"
#include "haptics/servo_tick.h"
#include "haptics/triple_buffer.h"

#include <dlfcn.h>
#include <errno.h>
#include <link.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <semaphore.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#define LOG_RING_ROWS 16384     /* 16 s at 1 kHz before rows are dropped */
#define FOOTSWITCH_DEBOUNCE 10  /* samples */
#define VIBRO_PERIOD 10         /* ticks: 100 Hz PWM at 1 kHz */
#define SERVO_STACK (256 * 1024)
#define MAX_RETIRED 64
#define LAT_WINDOW 512          /* latency samples kept per window */
/* latency histogram: 0.1 ms bins to 100 ms, 1 ms bins to 10 s, 100 ms
 * bins to 100 s; the last bin holds the rest */
#define LAT_FINE 1000
#define LAT_MID (LAT_FINE + 9900)
#define LAT_BINS (LAT_MID + 900)
#define QUIT_RAMP_NS 500000000  /* the longest ramp down at stop */

typedef struct {
  double force[3];
  unsigned flags;
  double t;                     /* the tick's scheduled time, s */
  int vibro;                    /* vibro line level */
} IoCommand;

typedef struct {
  SrHapticSample sample;
  bool valid;                   /* the device answered at least once */
} IoSample;

struct SrServo {
  /* fixed while running */
  SrServoConfig cfg;
  char *log_path;
  SrHapticDevice *dev;
  SrGpioLine *footswitch, *vibro;
  bool io_dev;                  /* the device is called on the I/O thread */
  bool io_thread_on;            /* device or GPIO lines: an I/O thread */
  int64_t period_ns, watchdog_ns, spin_ns, stall_ns, timeout_ns;
  SrServoCallback cb;
  void *user;

  /* parameters: a seqlock the servo reads without waiting */
  pthread_mutex_t params_lock;  /* between callers only */
  atomic_uint params_seq;
  SrHapticParams params;

  /* stream state */
  atomic_int playing, eos, stream_error, flushing, quit, force_zero;
  atomic_llong last_frame_ns;

  /* surface hand-over: the servo publishes the exchange it reads in
   * `hazard`, so the streaming thread never frees it under it */
  _Atomic (SrSurfaceExchange *) exchange;
  _Atomic (SrSurfaceExchange *) hazard;
  SrSurfaceExchange *writer_ex;
  SrSurfaceExchange *retired[MAX_RETIRED];
  int n_retired;

  /* servo thread */
  pthread_t servo_thread;
  void *stack;
  size_t stack_size;
  SrHapticServo sv;
  SrVibro vib;
  int64_t start_ns;
  SrSurfaceExchange *lat_ex;
  uint64_t lat_serial;
  double lat_win[LAT_WINDOW];
  unsigned lat_n;
  double lat_max;
  uint64_t lat_total;
  uint32_t lat_hist[LAT_BINS];

  /* statistics: seqlock, writer the servo, reader the house thread */
  atomic_uint stats_seq;
  SrServoStats stats;
  atomic_int stats_now;         /* a caller wants a window closed now */
  atomic_uint stats_delivered;  /* the house thread delivered this seq */

  /* servo -> house thread */
  atomic_int rt_state;          /* 0 not yet, 1 real-time, -errno refused */
  atomic_int cpu_refused;       /* errno + 1 */
  atomic_int fs_frozen;
  atomic_int failed;            /* 0, 1 failed, 2 reported */
  SrError fail_err;             /* written before failed = 1 */
  atomic_uint stalls_begun, stalls_ended;
  atomic_llong last_stall_ns;

  /* I/O thread */
  pthread_t io_thread;
  sem_t io_wake;
  atomic_uint cmd_seq;
  IoCommand cmd;
  atomic_uint smp_seq;
  IoSample smp;
  atomic_llong io_busy_since;
  atomic_int io_failed;
  SrError io_err;               /* written before io_failed */
  atomic_int io_quit;
  atomic_int io_done;           /* first of the I/O thread (at its end) and
                                 * stop (giving up on it) to set it */
  SrFootswitch fs;

  /* house thread */
  pthread_t house_thread;
  atomic_int house_quit;
  SrLogRing ring;
  FILE *log;
};

static void servo_free (SrServo * s);

/* ---- clock -------------------------------------------------------------- */

int64_t
sr_servo_now_ns (void)
{
  struct timespec ts;
  clock_gettime (CLOCK_MONOTONIC, &ts);
  return (int64_t) ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static struct timespec
ns_to_ts (int64_t ns)
{
  struct timespec ts;
  ts.tv_sec = ns / 1000000000;
  ts.tv_nsec = ns % 1000000000;
  return ts;
}

/* ---- seqlocks: one writer, readers retry, nobody waits ------------------- */

static void
seq_write (atomic_uint * seq, void *dst, const void *src, size_t n)
{
  unsigned q = atomic_load_explicit (seq, memory_order_relaxed);
  atomic_store_explicit (seq, q + 1, memory_order_relaxed);
  atomic_thread_fence (memory_order_release);
  memcpy (dst, src, n);
  atomic_store_explicit (seq, q + 2, memory_order_release);
}

/* One attempt; false when a write was under way. *got: the sequence read. */
static bool
seq_try_read (atomic_uint * seq, void *dst, const void *src, size_t n,
    unsigned *got)
{
  unsigned a = atomic_load_explicit (seq, memory_order_acquire);
  if (a & 1)
    return false;
  memcpy (dst, src, n);
  atomic_thread_fence (memory_order_acquire);
  if (atomic_load_explicit (seq, memory_order_relaxed) != a)
    return false;
  if (got)
    *got = a;
  return true;
}

static bool
seq_read (atomic_uint * seq, void *dst, const void *src, size_t n,
    unsigned *got)
{
  for (int tries = 0; tries < 100; tries++)
    if (seq_try_read (seq, dst, src, n, got))
      return true;
  return false;
}

/* ---- configuration ------------------------------------------------------ */

void
sr_servo_config_init (SrServoConfig * c)
{
  memset (c, 0, sizeof *c);
  c->rate = 1000;
  c->watchdog_ms = 100;
  c->priority = SR_SERVO_PRIORITY_AUTO;
  c->cpu = -1;
  c->spin_us = 0;
  c->io_stall_ms = 20;
  c->io_timeout_ms = 1000;
  c->vibro_scale = 1.0;
  c->footswitch_mode = SR_FOOTSWITCH_HOLD;
  c->log_path = NULL;
}

/* ---- memory: the servo's pages stay resident ----------------------------- */

static void
lock_pages (const void *p, size_t n)
{
  if (p && n)
    (void) mlock (p, n);        /* best effort: fine without it */
}

static void
unlock_pages (const void *p, size_t n)
{
  if (p && n)
    (void) munlock (p, n);
}

/* The code the loop runs (this library, libc, libm) is mapped and locked
 * before the first deadline, so no tick waits for a page fault. */
typedef struct {
  const void *addr[3];
} TextWanted;

static int
lock_text_of (struct dl_phdr_info *info, size_t size, void *data)
{
  TextWanted *w = data;
  for (int i = 0; i < info->dlpi_phnum; i++) {
    const ElfW (Phdr) * ph = &info->dlpi_phdr[i];
    uintptr_t lo = info->dlpi_addr + ph->p_vaddr, hi = lo + ph->p_memsz;
    bool wanted = false;
    if (ph->p_type != PT_LOAD || !(ph->p_flags & PF_X))
      continue;
    for (int k = 0; k < 3; k++)
      if ((uintptr_t) w->addr[k] >= lo && (uintptr_t) w->addr[k] < hi)
        wanted = true;
    if (wanted) {
      uintptr_t page = (uintptr_t) sysconf (_SC_PAGESIZE);
      lo &= ~(page - 1);
      lock_pages ((const void *) lo, hi - lo);
    }
  }
  return 0;
}

static void
lock_code (void)
{
  TextWanted w = { {(const void *) sr_servo_start,
          (const void *) clock_nanosleep, (const void *) sqrt} };
  dl_iterate_phdr (lock_text_of, &w);
}

static void
exchange_free (SrSurfaceExchange * ex)
{
  if (!ex)
    return;
  unlock_pages (ex->store, 6 * (size_t) ex->width * ex->height *
      sizeof (float));
  sr_surface_exchange_free (ex);
}

/* ---- surface hand-over (the streaming thread) ---------------------------- */

static void
free_retired (SrServo * s, bool all)
{
  SrSurfaceExchange *h = atomic_load (&s->hazard);
  for (int i = 0; i < s->n_retired;) {
    if (all || s->retired[i] != h) {
      exchange_free (s->retired[i]);
      s->retired[i] = s->retired[--s->n_retired];
    } else
      i++;
  }
}

/* A new size: new slots, swapped in atomically; the old ones are freed
 * once the servo has let go of them (never while it reads them). */
static SrStatus
ensure_exchange (SrServo * s, int w, int h, SrError * err)
{
  SrSurfaceExchange *nex, *old;
  if (s->n_retired)
    free_retired (s, false);
  if (s->writer_ex && s->writer_ex->width == w && s->writer_ex->height == h)
    return SR_OK;
  if (s->n_retired >= MAX_RETIRED)
    return sr_error_set (err, SR_ERR_STATE, "the haptic servo still reads "
        "%d older surface sizes; try again", s->n_retired);
  nex = sr_surface_exchange_new (w, h);
  if (!nex)
    return sr_error_set (err, SR_ERR_NOMEM, "out of memory for %dx%d "
        "surface slots", w, h);
  lock_pages (nex->store, 6 * (size_t) w * h * sizeof (float));
  old = atomic_exchange (&s->exchange, nex);
  s->writer_ex = nex;
  if (old)
    s->retired[s->n_retired++] = old;
  free_retired (s, false);
  return SR_OK;
}

SrStatus
sr_servo_reserve (SrServo * s, int width, int height, SrError * err)
{
  if (!s || width < 1 || height < 1)
    return sr_error_set (err, SR_ERR_ARG, "the surface has an invalid size "
        "%dx%d", width, height);
  return ensure_exchange (s, width, height, err);
}

void
sr_servo_feed (SrServo * s)
{
  atomic_store (&s->last_frame_ns, sr_servo_now_ns ());
}

SrStatus
sr_servo_publish (SrServo * s, int width, int height, const float *z,
    const float *R, int64_t capture_ns, SrError * err)
{
  size_t plane;
  SrStatus st;
  sr_servo_feed (s);
  if (!z || width < 1 || height < 1)
    return sr_error_set (err, SR_ERR_ARG, "the surface has an invalid size "
        "%dx%d", width, height);
  if ((st = ensure_exchange (s, width, height, err)) != SR_OK)
    return st;
  plane = (size_t) width * height * sizeof (float);
  memcpy (sr_surface_exchange_back_z (s->writer_ex), z, plane);
  if (R)
    memcpy (sr_surface_exchange_back_R (s->writer_ex), R, plane);
  else
    memset (sr_surface_exchange_back_R (s->writer_ex), 0, plane);
  sr_surface_exchange_publish_stamped (s->writer_ex, capture_ns);
  return SR_OK;
}

/* The hazard-pointer read of the current exchange: publish what we are
 * about to read, then check it is still current. */
static SrSurfaceExchange *
take_exchange (SrServo * s)
{
  for (;;) {
    SrSurfaceExchange *ex = atomic_load (&s->exchange);
    atomic_store (&s->hazard, ex);
    if (atomic_load (&s->exchange) == ex)
      return ex;
  }
}

/* ---- state -------------------------------------------------------------- */

void
sr_servo_set_params (SrServo * s, const SrHapticParams * p)
{
  pthread_mutex_lock (&s->params_lock);
  seq_write (&s->params_seq, &s->params, p, sizeof *p);
  pthread_mutex_unlock (&s->params_lock);
}

void
sr_servo_set_playing (SrServo * s, bool playing)
{
  atomic_store (&s->playing, playing);
}

void
sr_servo_set_eos (SrServo * s, bool eos)
{
  atomic_store (&s->eos, eos);
}

void
sr_servo_set_stream_error (SrServo * s, bool error)
{
  atomic_store (&s->stream_error, error);
}

void
sr_servo_set_flushing (SrServo * s, bool flushing)
{
  atomic_store (&s->flushing, flushing);
}

bool
sr_servo_wait_force_zero (SrServo * s, int timeout_ms)
{
  int64_t until = sr_servo_now_ns () + (int64_t) timeout_ms * 1000000;
  while (!atomic_load (&s->force_zero)) {
    if (sr_servo_now_ns () >= until)
      return false;
    usleep (1000);
  }
  return true;
}

bool
sr_servo_frozen (SrServo * s)
{
  return atomic_load (&s->fs_frozen);
}

bool
sr_servo_failed (SrServo * s)
{
  return atomic_load (&s->failed) == 2;
}

bool
sr_servo_read_stats (SrServo * s, SrServoStats * out)
{
  unsigned q;
  return seq_read (&s->stats_seq, out, &s->stats, sizeof *out, &q) && q != 0;
}

/* ---- latency ------------------------------------------------------------ */

static int
cmp_double (const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;
  return (x > y) - (x < y);
}

static double
hist_quantile (const uint32_t * hist, uint64_t total, double q)
{
  uint64_t want = (uint64_t) ceil (q * total), acc = 0;
  if (want < 1)
    want = 1;
  for (int b = 0; b < LAT_BINS; b++) {
    acc += hist[b];
    if (acc >= want)
      return b < LAT_FINE ? (b + 0.5) * 0.1 : b < LAT_MID ?
          100.0 + (b - LAT_FINE) + 0.5 : 10000.0 + (b - LAT_MID + 0.5) * 100.0;
  }
  return 100000.0;
}

/* The first tick that renders a newly published surface. */
static void
note_latency (SrServo * s, SrSurfaceExchange * ex, int64_t now)
{
  int64_t stamp;
  uint64_t serial;
  double ms;
  int bin;
  sr_surface_exchange_front_info (ex, &stamp, &serial);
  if (serial == 0 || (ex == s->lat_ex && serial == s->lat_serial))
    return;
  s->lat_ex = ex;
  s->lat_serial = serial;
  if (stamp <= 0 || now < stamp)
    return;
  ms = (now - stamp) * 1e-6;
  if (s->lat_n < LAT_WINDOW)
    s->lat_win[s->lat_n++] = ms;
  if (ms > s->lat_max)
    s->lat_max = ms;
  bin = ms < 100.0 ? (int) (ms * 10.0) : ms < 10000.0 ?
      LAT_FINE + (int) (ms - 100.0) : LAT_MID + (int) ((ms - 10000.0) / 100.0);
  s->lat_hist[bin < LAT_BINS ? bin : LAT_BINS - 1]++;
  s->lat_total++;
}

static void
fill_latency (SrServo * s, SrServoStats * st)
{
  st->latency_frames = s->lat_n;
  if (s->lat_n) {
    qsort (s->lat_win, s->lat_n, sizeof (double), cmp_double);
    st->latency_median_ms = s->lat_win[(s->lat_n + 1) / 2 - 1];
    st->latency_p95_ms = s->lat_win[(unsigned) ceil (0.95 * s->lat_n) - 1];
    st->latency_max_ms = s->lat_max;
  } else
    st->latency_median_ms = st->latency_p95_ms = st->latency_max_ms = 0.0;
  st->total_latency_frames = s->lat_total;
  st->total_latency_median_ms = s->lat_total ?
      hist_quantile (s->lat_hist, s->lat_total, 0.5) : 0.0;
  st->total_latency_p95_ms = s->lat_total ?
      hist_quantile (s->lat_hist, s->lat_total, 0.95) : 0.0;
  s->lat_n = 0;
  s->lat_max = 0.0;
}

/* ---- I/O thread ---------------------------------------------------------- */

static void
set_fifo (int priority)
{
  struct sched_param sp = { 0 };
  sp.sched_priority = priority;
  (void) pthread_setschedparam (pthread_self (), SCHED_FIFO, &sp);
}

static void *
io_loop (void *data)
{
  SrServo *s = data;
  unsigned seen = 0;
  int vib_level = 0;
  SrHapticSample smp;

  pthread_setname_np (pthread_self (), "sr-servo-io");
  /* the servo's first post: its own scheduling is settled */
  while (sem_wait (&s->io_wake) != 0 && errno == EINTR);
  if (atomic_load (&s->rt_state) > 0)
    set_fifo (s->cfg.priority > 1 ? s->cfg.priority - 1 :
        s->cfg.priority == SR_SERVO_PRIORITY_AUTO ?
        SR_SERVO_AUTO_PRIORITY - 1 : 1);
  memset (&smp, 0, sizeof smp);
  for (;;) {
    IoCommand c;
    unsigned cs;
    SrStatus r = SR_OK;

    while (sem_wait (&s->io_wake) != 0 && errno == EINTR);
    if (!seq_read (&s->cmd_seq, &c, &s->cmd, sizeof c, &cs) || cs == seen) {
      if (atomic_load (&s->io_quit))
        break;
      continue;
    }
    seen = cs;
    atomic_store (&s->io_busy_since, sr_servo_now_ns ());
    if (s->io_dev) {
      r = sr_haptic_device_write (s->dev, c.force, c.flags);
      if (r == SR_OK)
        r = sr_haptic_device_read (s->dev, c.t, &smp);
    }
    if (s->footswitch) {
      bool f = sr_footswitch_update (&s->fs, sr_gpio_get (s->footswitch));
      atomic_store (&s->fs_frozen, f);
    }
    if (s->vibro && c.vibro != vib_level && sr_gpio_set (s->vibro,
            c.vibro) == 0)
      vib_level = c.vibro;
    atomic_store (&s->io_busy_since, 0);
    if (r != SR_OK) {
      /* one last zero-force, force-disabled report, as servo_tick does */
      const double zero[3] = { 0.0, 0.0, 0.0 };
      s->io_err = s->dev->err;
      sr_haptic_device_write (s->dev, zero, 0);
      atomic_store_explicit (&s->io_failed, r, memory_order_release);
      break;
    }
    if (s->io_dev) {
      IoSample out = { smp, true };
      seq_write (&s->smp_seq, &s->smp, &out, sizeof out);
    }
    /* at stop, the last command (zero force) is written first */
    if (atomic_load (&s->io_quit) && atomic_load (&s->cmd_seq) == seen)
      break;
  }
  if (s->vibro && vib_level)
    sr_gpio_set (s->vibro, 0);
  if (atomic_exchange (&s->io_done, 1)) {
    /* stop gave up waiting for this thread: what it left is ours */
    sr_haptic_device_free (s->dev);
    sr_gpio_release (s->footswitch);
    sr_gpio_release (s->vibro);
    servo_free (s);
  }
  return NULL;
}

static void
io_post (SrServo * s, const double force[3], unsigned flags, double t,
    int vibro)
{
  IoCommand c;
  memcpy (c.force, force, sizeof c.force);
  c.flags = flags;
  c.t = t;
  c.vibro = vibro;
  seq_write (&s->cmd_seq, &s->cmd, &c, sizeof c);
  sem_post (&s->io_wake);
}

/* ---- servo thread -------------------------------------------------------- */

static void
event (SrServo * s, SrServoEventType type, SrStatus st, const char *msg,
    const SrServoStats * stats)
{
  SrServoEvent ev = { type, st, msg, stats };
  if (s->cb)
    s->cb (s->user, &ev);
}

/* Real-time scheduling and the CPU, from the servo thread itself. */
static void
servo_schedule (SrServo * s)
{
  int prio = s->cfg.priority == SR_SERVO_PRIORITY_AUTO ?
      SR_SERVO_AUTO_PRIORITY : s->cfg.priority;
  if (prio > 0) {
    struct sched_param sp = { 0 };
    int r;
    sp.sched_priority = prio;
    r = pthread_setschedparam (pthread_self (), SCHED_FIFO, &sp);
    atomic_store (&s->rt_state, r == 0 ? 1 : -r);
  }
  if (s->cfg.cpu >= 0) {
    cpu_set_t set;
    int r;
    CPU_ZERO (&set);
    CPU_SET (s->cfg.cpu, &set);
    r = pthread_setaffinity_np (pthread_self (), sizeof set, &set);
    if (r != 0)
      atomic_store (&s->cpu_refused, r + 1);
  }
}

/* Page faults in the loop wait for the process's memory map lock, which a
 * busy streaming thread may hold: fault in the stack and the rendering
 * code before the first deadline. */
static void __attribute__ ((noinline))
servo_warm_up (SrServo * s)
{
  volatile char stack[64 * 1024];
  static const float z[4] = { 0.0f, 0.0f, 0.0f, 1.0f }, R[4] = { 0 };
  const SrHapticSurface surf = { 2, 2, z, R };
  const double probe[3] = { 0.0, 0.0, -1e-3 };
  SrHapticState st;
  SrHapticOutput out;
  double v[8] = { 3, 1, 2, 5, 4, 8, 7, 6 };
  for (size_t i = 0; i < sizeof stack; i += 512)
    stack[i] = 0;
  sr_haptic_state_init (&st);
  sr_haptics_render (&st, &s->sv.params, &surf, probe, false, 1e-3, &out);
  sr_haptics_render (&st, &s->sv.params, &surf, probe, true, 1e-3, &out);
  qsort (v, 8, sizeof (double), cmp_double);
  (void) sr_servo_now_ns ();
}

typedef struct {
  uint64_t ticks, missed, skipped, win_ticks, win_late;
  double win_peak, win_max_late_us;
  int64_t win_start;
} Counters;

static void
publish_stats (SrServo * s, Counters * k, int64_t now, bool final)
{
  SrServoStats st;
  memset (&st, 0, sizeof st);
  st.rate = now > k->win_start ? k->win_ticks * 1e9 / (now - k->win_start)
      : 0.0;
  st.late_fraction = k->win_ticks ? (double) k->win_late / k->win_ticks : 0.0;
  st.max_lateness_us = k->win_max_late_us;
  st.peak_force = k->win_peak;
  st.ticks = k->ticks;
  st.missed = k->missed;
  st.skipped = k->skipped;
  st.dropped_log_rows = atomic_load (&s->ring.dropped);
  st.contact = s->sv.out.contact;
  st.frozen = atomic_load (&s->fs_frozen);
  st.final = final;
  st.eos = atomic_load (&s->eos);
  st.realtime = atomic_load (&s->rt_state) > 0;
  st.priority = st.realtime ? (s->cfg.priority == SR_SERVO_PRIORITY_AUTO ?
      SR_SERVO_AUTO_PRIORITY : s->cfg.priority) : 0;
  st.io_stalled = atomic_load (&s->stalls_begun) !=
      atomic_load (&s->stalls_ended);
  fill_latency (s, &st);
  seq_write (&s->stats_seq, &s->stats, &st, sizeof st);
  k->win_start = now;
  k->win_ticks = k->win_late = 0;
  k->win_peak = k->win_max_late_us = 0.0;
}

static void
servo_fail (SrServo * s, SrStatus st, const SrError * why)
{
  if (why && why->msg[0])
    s->fail_err = *why;
  else
    sr_error_set (&s->fail_err, st, "haptic device %s failed (%s)",
        s->dev->name, sr_status_name (st));
  s->fail_err.status = st;
  sr_haptic_servo_zero (&s->sv);
  s->sv.failed = st;
}

/* One tick for a device on the I/O thread: the newest probe sample, the
 * force, handed over without waiting. Returns SR_OK or why it failed. */
static SrStatus
io_tick (SrServo * s, const SrHapticSurface * surface, double t, double dt,
    bool stopping, int64_t now, bool *stalled, int vibro)
{
  int64_t busy = atomic_load (&s->io_busy_since);
  SrStatus r = atomic_load_explicit (&s->io_failed, memory_order_acquire);
  IoSample smp;
  unsigned flags;

  if (r != SR_OK) {
    servo_fail (s, r, &s->io_err);
    return r;
  }
  if (busy > 0 && now - busy > s->timeout_ns) {
    SrError e;
    sr_error_set (&e, SR_ERR_TIMEOUT, "haptic device %s took no report for "
        "%.0f ms (a write is blocked): the force loop has stopped",
        s->dev->name, (now - busy) * 1e-6);
    servo_fail (s, SR_ERR_TIMEOUT, &e);
    return SR_ERR_TIMEOUT;
  }
  if (busy > 0 && now - busy > s->stall_ns) {
    if (!*stalled) {
      *stalled = true;
      atomic_store (&s->last_stall_ns, now - busy);
      atomic_fetch_add (&s->stalls_begun, 1);
    }
  } else if (*stalled) {
    *stalled = false;
    atomic_fetch_add (&s->stalls_ended, 1);
  }
  if (seq_try_read (&s->smp_seq, &smp, &s->smp, sizeof smp, NULL)
      && smp.valid)
    s->sv.sample = smp.sample;
  /* the force ramps down while the device does not take it; the device
   * itself drops it on its heartbeat rule */
  flags = sr_haptic_servo_render (&s->sv, surface, dt, stopping || *stalled);
  io_post (s, s->sv.out.force, flags, t, vibro);
  return SR_OK;
}

static void *
servo_loop (void *data)
{
  SrServo *s = data;
  SrHapticServo *sv = &s->sv;
  const int64_t period = s->period_ns;
  int64_t start, deadline, now = 0, prev, quit_at = 0;
  uint64_t n = 0;
  unsigned seen_params = 1;
  int vib_level = 0;
  bool stalled = false;
  Counters k;

  event (s, SR_SERVO_EV_THREAD_ENTER, SR_OK, NULL, NULL);
  pthread_setname_np (pthread_self (), "sr-servo");
  servo_schedule (s);
  lock_code ();
  if (s->io_thread_on)
    sem_post (&s->io_wake);     /* the I/O thread may start (rt_state set) */
  servo_warm_up (s);
  memset (&k, 0, sizeof k);
  start = sr_servo_now_ns ();
  prev = start - period;
  k.win_start = start;
  deadline = start;

  for (;;) {
    struct timespec ts = ns_to_ts (deadline - s->spin_ns);
    const SrHapticSurface *surface = NULL;
    SrSurfaceExchange *ex;
    SrHapticParams p;
    bool stopping, wd = false;
    int64_t late, last_frame;
    unsigned q;
    double t, dt;
    SrStatus r;

    while (clock_nanosleep (CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) ==
        EINTR);
    /* the busy wait over the last stretch turns the wake-up latency of a
     * sleeping thread (tens to hundreds of us) into a few us */
    now = sr_servo_now_ns ();
    while (now < deadline && s->spin_ns > 0)
      now = sr_servo_now_ns ();
    late = now - deadline;
    if (late > period)
      k.missed++, k.win_late++;
    if (late * 1e-3 > k.win_max_late_us)
      k.win_max_late_us = late * 1e-3;

    ex = take_exchange (s);
    if (ex && (surface = sr_surface_exchange_acquire (ex)))
      note_latency (s, ex, now);

    /* property changes, without ever waiting for the writer */
    if (atomic_load_explicit (&s->params_seq, memory_order_relaxed) !=
        seen_params && seq_try_read (&s->params_seq, &p, &s->params,
            sizeof p, &q)) {
      seen_params = q;
      sv->params = p;
    }

    last_frame = atomic_load (&s->last_frame_ns);
    if (s->watchdog_ns > 0 && last_frame > 0 &&
        now - last_frame > s->watchdog_ns)
      wd = true;
    stopping = !atomic_load (&s->playing) || atomic_load (&s->eos) ||
        atomic_load (&s->quit) || atomic_load (&s->stream_error) ||
        atomic_load (&s->flushing) || wd;

    t = (double) ((int64_t) n * period) * 1e-9;
    dt = (now - prev) * 1e-9;
    if (s->vibro) {
      double duty = sv->out.contact ? sv->out.roughness /
          s->cfg.vibro_scale : 0.0;
      vib_level = sr_vibro_update (&s->vib, stopping ? 0.0 : duty);
    }
    if (s->io_dev)
      r = io_tick (s, surface, t, dt, stopping, now, &stalled, vib_level);
    else {
      r = sr_haptic_servo_tick (sv, surface, t, dt, stopping);
      if (r != SR_OK)
        servo_fail (s, r, &s->dev->err);
      else if (s->io_thread_on)
        io_post (s, sv->out.force, 0, t, vib_level);
    }
    prev = now;
    k.ticks++;
    k.win_ticks++;

    if (s->log) {
      SrLogRow row;
      row.v[0] = (now - s->start_ns) * 1e-9;
      memcpy (&row.v[1], sv->sample.pos, 3 * sizeof (double));
      memcpy (&row.v[4], sv->out.force, 3 * sizeof (double));
      sr_log_ring_push (&s->ring, &row);
    }
    if (sv->out.magnitude > k.win_peak)
      k.win_peak = sv->out.magnitude;
    atomic_store (&s->force_zero, sv->out.magnitude == 0.0);
    if (r != SR_OK) {
      atomic_store (&s->force_zero, 1);
      break;
    }

    if (now - k.win_start >= 1000000000 || atomic_load (&s->stats_now)) {
      publish_stats (s, &k, now, false);
      atomic_store (&s->stats_now, 0);  /* after: the seqlock has moved */
    }

    if (atomic_load (&s->quit)) {
      /* ramp down first; bounded in case the ramp never completes */
      if (!quit_at)
        quit_at = now;
      if (sv->out.magnitude == 0.0 || now - quit_at > QUIT_RAMP_NS)
        break;
    }

    n++;
    deadline = start + (int64_t) n * period;
    if (now - deadline >= period) {
      /* more than a period behind: give up the deadlines in between */
      uint64_t kk = (uint64_t) ((now - start) / period) + 1;
      k.skipped += kk - n;
      n = kk;
      deadline = start + (int64_t) n * period;
    }
  }

  /* the last, partial window, so totals reach the caller on stop */
  publish_stats (s, &k, now > k.win_start ? now : k.win_start + 1, true);

  {
    const double zero[3] = { 0.0, 0.0, 0.0 };
    if (s->io_thread_on)
      io_post (s, zero, 0, (double) ((int64_t) n * period) * 1e-9, 0);
    if (!s->io_dev)
      sr_haptic_device_write (s->dev, zero, 0);
  }
  if (sv->failed)
    atomic_store_explicit (&s->failed, 1, memory_order_release);
  atomic_store (&s->hazard, NULL);
  event (s, SR_SERVO_EV_THREAD_LEAVE, SR_OK, NULL, NULL);
  return NULL;
}

/* ---- house thread -------------------------------------------------------- */

static void
drain_log (SrServo * s)
{
  SrLogRow rows[256];
  size_t n;
  if (!s->log)
    return;
  while ((n = sr_log_ring_pop (&s->ring, rows, 256)) > 0)
    for (size_t i = 0; i < n; i++) {
      const double *v = rows[i].v;
      fprintf (s->log, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", v[0], v[1],
          v[2], v[3], v[4], v[5], v[6]);
    }
}

static atomic_int rt_warned_once;

static void
report_schedule (SrServo * s, bool *rt_done)
{
  int rt = atomic_load (&s->rt_state), cpu = atomic_load (&s->cpu_refused);
  char msg[900];
  if (*rt_done || rt == 0)
    return;
  *rt_done = true;
  if (rt < 0 && (s->cfg.priority != SR_SERVO_PRIORITY_AUTO ||
          atomic_exchange (&rt_warned_once, 1) == 0)) {
    int prio = s->cfg.priority == SR_SERVO_PRIORITY_AUTO ?
        SR_SERVO_AUTO_PRIORITY : s->cfg.priority;
    snprintf (msg, sizeof msg, "The haptic servo runs without real-time "
        "scheduling: SCHED_FIFO priority %d was refused (%s), so its ticks "
        "may come late while the video is processed. To allow it, run as "
        "root or give the program CAP_SYS_NICE (setcap cap_sys_nice+ep "
        "PROGRAM), or raise the user's real-time limit in "
        "/etc/security/limits.conf (e.g. \"@audio - rtprio 95\", then log in "
        "again), or install rtkit; priority=0 runs without it and without "
        "this warning.", prio, strerror (-rt));
    event (s, SR_SERVO_EV_RT_REFUSED, SR_ERR_UNSUPPORTED, msg, NULL);
  }
  if (cpu) {
    snprintf (msg, sizeof msg, "The haptic servo could not be pinned to CPU "
        "%d (%s); it runs on any CPU.", s->cfg.cpu, strerror (cpu - 1));
    event (s, SR_SERVO_EV_RT_REFUSED, SR_ERR_UNSUPPORTED, msg, NULL);
  }
}

static void *
house_loop (void *data)
{
  SrServo *s = data;
  unsigned posted = 0, begun = 0, ended = 0;
  bool rt_done = false;
  pthread_setname_np (pthread_self (), "sr-servo-house");
  for (;;) {
    SrServoStats st;
    unsigned seq, b, e;
    bool last = atomic_load (&s->house_quit);
    char msg[600];

    drain_log (s);
    report_schedule (s, &rt_done);
    b = atomic_load (&s->stalls_begun);
    e = atomic_load (&s->stalls_ended);
    if (b != begun) {
      begun = b;
      snprintf (msg, sizeof msg, "The haptic device %s stalled: it has taken "
          "no force report for %.0f ms (its write blocks). The servo keeps "
          "its rate and ramps the force down; the device drops its force by "
          "its own heartbeat rule, and the loop stops if it does not answer "
          "within %u ms.", s->dev->name,
          atomic_load (&s->last_stall_ns) * 1e-6, s->cfg.io_timeout_ms);
      event (s, SR_SERVO_EV_IO_STALL, SR_ERR_TIMEOUT, msg, NULL);
    }
    if (e != ended && e == b) {
      ended = e;
      snprintf (msg, sizeof msg, "The haptic device %s answers again; the "
          "force ramps back up.", s->dev->name);
      event (s, SR_SERVO_EV_IO_RECOVERED, SR_OK, msg, NULL);
    }
    if (seq_read (&s->stats_seq, &st, &s->stats, sizeof st, &seq) &&
        seq != posted && seq != 0) {
      posted = seq;
      event (s, SR_SERVO_EV_STATS, SR_OK, NULL, &st);
      atomic_store (&s->stats_delivered, seq);
    }
    if (atomic_load_explicit (&s->failed, memory_order_acquire) == 1) {
      event (s, SR_SERVO_EV_FAILED, s->fail_err.status, s->fail_err.msg,
          NULL);
      atomic_store (&s->failed, 2);
    }
    if (last)
      break;
    usleep (10000);
  }
  if (s->log)
    fflush (s->log);
  return NULL;
}

/* ---- start and stop ------------------------------------------------------- */

static SrStatus
start_servo_thread (SrServo * s, SrError * err)
{
  pthread_attr_t attr;
  size_t page = (size_t) sysconf (_SC_PAGESIZE);
  int r;

  /* its own stack, faulted in and locked, with a guard page below */
  s->stack_size = SERVO_STACK + page;
  s->stack = mmap (NULL, s->stack_size, PROT_READ | PROT_WRITE,
      MAP_PRIVATE | MAP_ANONYMOUS | MAP_STACK | MAP_POPULATE, -1, 0);
  pthread_attr_init (&attr);
  if (s->stack != MAP_FAILED) {
    mprotect (s->stack, page, PROT_NONE);
    lock_pages ((char *) s->stack + page, SERVO_STACK);
    pthread_attr_setstack (&attr, (char *) s->stack + page, SERVO_STACK);
  } else
    s->stack = NULL;
  r = pthread_create (&s->servo_thread, &attr, servo_loop, s);
  pthread_attr_destroy (&attr);
  if (r != 0)
    return sr_error_set (err, SR_ERR_NOMEM, "could not start the haptic "
        "servo thread: %s", strerror (r));
  return SR_OK;
}

static void
servo_free (SrServo * s)
{
  free_retired (s, true);
  exchange_free (atomic_load (&s->exchange));
  if (s->ring.rows) {
    unlock_pages (s->ring.rows, (s->ring.mask + 1) * sizeof (SrLogRow));
    sr_log_ring_clear (&s->ring);
  }
  if (s->stack)
    munmap (s->stack, s->stack_size);
  if (s->log)
    fclose (s->log);
  sem_destroy (&s->io_wake);
  pthread_mutex_destroy (&s->params_lock);
  free (s->log_path);
  unlock_pages (s, sizeof *s);
  free (s);
}

SrServo *
sr_servo_start (SrHapticDevice * dev, SrGpioLine * footswitch,
    SrGpioLine * vibro, const SrServoConfig * cfg,
    const SrHapticParams * params, SrServoCallback cb, void *user,
    SrError * err)
{
  SrServo *s = NULL;
  SrServoConfig c;
  long page = sysconf (_SC_PAGESIZE);

  if (!dev || !dev->is_open || !params) {
    sr_error_set (err, SR_ERR_STATE, "the haptic servo needs an open device");
    return NULL;
  }
  if (cfg)
    c = *cfg;
  else
    sr_servo_config_init (&c);
  if (c.rate < 100 || c.rate > 10000) {
    sr_error_set (err, SR_ERR_ARG, "servo rate %u Hz is outside 100 to 10000",
        c.rate);
    return NULL;
  }
  if (posix_memalign ((void **) &s, (size_t) page, sizeof *s) != 0) {
    sr_error_set (err, SR_ERR_NOMEM, "out of memory for the haptic servo");
    return NULL;
  }
  memset (s, 0, sizeof *s);
  lock_pages (s, sizeof *s);
  s->cfg = c;
  s->log_path = c.log_path ? strdup (c.log_path) : NULL;
  s->cfg.log_path = s->log_path;
  s->dev = dev;
  s->footswitch = footswitch;
  s->vibro = vibro;
  s->io_dev = sr_haptic_device_does_io (dev);
  s->io_thread_on = s->io_dev || footswitch || vibro;
  s->period_ns = 1000000000 / c.rate;
  s->watchdog_ns = (int64_t) c.watchdog_ms * 1000000;
  s->spin_ns = (int64_t) c.spin_us * 1000;
  if (s->spin_ns > s->period_ns / 2)
    s->spin_ns = s->period_ns / 2;
  s->stall_ns = (int64_t) (c.io_stall_ms ? c.io_stall_ms : 1) * 1000000;
  s->timeout_ns = (int64_t) (c.io_timeout_ms ? c.io_timeout_ms : 1) * 1000000;
  s->cb = cb;
  s->user = user;
  pthread_mutex_init (&s->params_lock, NULL);
  s->params = *params;
  atomic_init (&s->params_seq, 0);
  atomic_init (&s->force_zero, 1);
  sem_init (&s->io_wake, 0, 0);
  s->smp.sample.pos[2] = 1.0;   /* no position yet: far above everything */
  sr_haptic_servo_init (&s->sv, dev, params);
  s->sv.sample.pos[2] = 1.0;
  sr_footswitch_init (&s->fs, c.footswitch_mode, FOOTSWITCH_DEBOUNCE);
  sr_vibro_init (&s->vib, VIBRO_PERIOD);

  if (s->log_path && s->log_path[0]) {
    s->log = fopen (s->log_path, "w");
    if (!s->log) {
      sr_error_set (err, SR_ERR_IO, "could not open the log file '%s' for "
          "writing: %s", s->log_path, strerror (errno));
      servo_free (s);
      return NULL;
    }
    setvbuf (s->log, NULL, _IOFBF, 1 << 16);
    fputs ("t,x,y,z,fx,fy,fz\n", s->log);
    if (!sr_log_ring_init (&s->ring, LOG_RING_ROWS)) {
      sr_error_set (err, SR_ERR_NOMEM, "out of memory for the log ring");
      servo_free (s);
      return NULL;
    }
    lock_pages (s->ring.rows, (s->ring.mask + 1) * sizeof (SrLogRow));
  } else
    atomic_init (&s->ring.dropped, 0);

  s->start_ns = sr_servo_now_ns ();
  if (pthread_create (&s->house_thread, NULL, house_loop, s) != 0) {
    sr_error_set (err, SR_ERR_NOMEM, "could not start the haptic "
        "housekeeping thread");
    servo_free (s);
    return NULL;
  }
  if (start_servo_thread (s, err) != SR_OK) {
    atomic_store (&s->house_quit, 1);
    pthread_join (s->house_thread, NULL);
    servo_free (s);
    return NULL;
  }
  if (s->io_thread_on) {
    /* it starts after the servo has set its own scheduling (the first
     * sem_post comes from there) */
    if (pthread_create (&s->io_thread, NULL, io_loop, s) != 0) {
      s->io_thread_on = false;
      atomic_store (&s->quit, 1);
      pthread_join (s->servo_thread, NULL);
      atomic_store (&s->house_quit, 1);
      pthread_join (s->house_thread, NULL);
      sr_error_set (err, SR_ERR_NOMEM, "could not start the haptic I/O "
          "thread");
      servo_free (s);
      return NULL;
    }
  }
  return s;
}

bool
sr_servo_stop (SrServo * s)
{
  bool mine = true;
  if (!s)
    return true;
  atomic_store (&s->playing, 0);
  atomic_store (&s->quit, 1);
  pthread_join (s->servo_thread, NULL);
  if (s->io_thread_on) {
    struct timespec until;
    atomic_store (&s->io_quit, 1);
    sem_post (&s->io_wake);
    clock_gettime (CLOCK_REALTIME, &until);
    until.tv_nsec += SR_SERVO_STOP_IO_WAIT_MS * 1000000L;
    until.tv_sec += until.tv_nsec / 1000000000L;
    until.tv_nsec %= 1000000000L;
    if (pthread_timedjoin_np (s->io_thread, NULL, &until) != 0) {
      /* a device call is blocked: the thread finishes it, then frees */
      if (atomic_exchange (&s->io_done, 1) == 0) {
        pthread_detach (s->io_thread);
        mine = false;
      } else
        pthread_join (s->io_thread, NULL);
    }
  }
  atomic_store (&s->house_quit, 1);
  pthread_join (s->house_thread, NULL);
  if (mine)
    servo_free (s);
  return mine;
}

bool
sr_servo_post_stats_now (SrServo * s, int timeout_ms)
{
  int64_t until = sr_servo_now_ns () + (int64_t) timeout_ms * 1000000;
  unsigned target;
  atomic_store (&s->stats_now, 1);
  /* the servo writes a new window, then clears the request ... */
  while (atomic_load (&s->stats_now)) {
    if (sr_servo_now_ns () >= until)
      return false;
    usleep (1000);
  }
  /* ... and the house thread delivers it */
  target = atomic_load (&s->stats_seq);
  while ((int) (atomic_load (&s->stats_delivered) - target) < 0) {
    if (sr_servo_now_ns () >= until)
      return false;
    usleep (1000);
  }
  return true;
}
