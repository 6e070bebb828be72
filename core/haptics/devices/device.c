/* haptics/devices/device.c: the device interface and its sim and hid backends. */
#include "haptics/devices/device.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *
sr_haptic_status_name (int status)
{
  switch (status) {
    case SR_HAPTIC_OK:
      return "ok";
    case SR_HAPTIC_ENODEV:
      return "no such device";
    case SR_HAPTIC_EIO:
      return "input/output error";
    case SR_HAPTIC_EPROTO:
      return "protocol error";
    case SR_HAPTIC_ETIMEDOUT:
      return "timed out";
    case SR_HAPTIC_EINVAL:
      return "invalid argument";
    default:
      return "unknown error";
  }
}

int
sr_haptic_device_open (SrHapticDevice * d)
{
  int r;
  if (!d)
    return SR_HAPTIC_EINVAL;
  if (d->is_open)
    return SR_HAPTIC_OK;
  d->error[0] = '\0';
  r = d->ops->open (d);
  d->is_open = (r == SR_HAPTIC_OK);
  return r;
}

int
sr_haptic_device_read (SrHapticDevice * d, double t, SrHapticSample * s)
{
  if (!d || !d->is_open) {
    if (d)
      snprintf (d->error, sizeof d->error, "haptic device %s is not open",
          d->name);
    return SR_HAPTIC_EINVAL;
  }
  return d->ops->read (d, t, s);
}

int
sr_haptic_device_write (SrHapticDevice * d, const double force[3],
    unsigned flags)
{
  double f[3];
  if (!d || !d->is_open) {
    if (d)
      snprintf (d->error, sizeof d->error, "haptic device %s is not open",
          d->name);
    return SR_HAPTIC_EINVAL;
  }
  /* last line of defence: a device never sees a non-finite force */
  for (int a = 0; a < 3; a++)
    f[a] = isfinite (force[a]) ? force[a] : 0.0;
  if (!isfinite (force[0]) || !isfinite (force[1]) || !isfinite (force[2]))
    f[0] = f[1] = f[2] = 0.0;
  return d->ops->write (d, f, flags);
}

void
sr_haptic_device_close (SrHapticDevice * d)
{
  if (d && d->is_open) {
    d->ops->close (d);
    d->is_open = false;
  }
}

void
sr_haptic_device_free (SrHapticDevice * d)
{
  if (!d)
    return;
  sr_haptic_device_close (d);
  if (d->ops->destroy)
    d->ops->destroy (d);
  free (d->impl);
  free (d);
}

/* ---- sim ---------------------------------------------------------------- */

typedef struct {
  SrSimPath path;
  const SrHapticSurface *surface;
  const SrHapticParams *params;
  double force[3];
  unsigned flags;
  uint32_t seq;
} Sim;

void
sr_sim_path_init (SrSimPath * p)
{
  p->speed_mm_s = 20.0;
  p->lines = 8;
  p->margin = 0.1;
  p->depth_mm = 0.5;
  p->approach_mm = 2.0;
  p->fail_after_s = 0.0;
}

/* Boustrophedon raster (docs/haptics.md, "sim device"): an approach from
 * approach_mm above the first point down to depth_mm below the surface,
 * then the raster lines left-right, right-left, ... and back along the
 * same path, all at speed_mm_s; the probe stays depth_mm below h(x, y). */
void
sr_sim_path_position (const SrSimPath * sp, const SrHapticSurface * s,
    const SrHapticParams * p, double t, double pos[3])
{
  double m = sp->margin, sc = p->mm_per_pixel, speed = sp->speed_mm_s;
  double u0, u1, v0, v1, dv, lu, lg, l, u, v, ta;
  int L = sp->lines > 0 ? sp->lines : 1, k;

  if (!s || !s->z || s->width < 1 || s->height < 1) {
    pos[0] = p->origin_mm[0] * 1e-3;
    pos[1] = p->origin_mm[1] * 1e-3;
    pos[2] = (p->origin_mm[2] + 10.0) * 1e-3;
    return;
  }
  u0 = m * (s->width - 1);
  u1 = (1.0 - m) * (s->width - 1);
  v0 = m * (s->height - 1);
  v1 = (1.0 - m) * (s->height - 1);
  dv = L > 1 ? (v1 - v0) / (L - 1) : 0.0;
  lu = u1 - u0;
  lg = L * lu + (L - 1) * dv;   /* path length, grid units */
  ta = speed > 0.0 ? (sp->approach_mm + sp->depth_mm) / speed : 0.0;

  if (t < ta || lg <= 0.0 || speed <= 0.0) {
    double x, y;
    sr_haptics_grid_to_device (p, s, u0, v0, &x, &y);
    pos[0] = x;
    pos[1] = y;
    pos[2] = sr_haptics_height (p, s, x, y) - sp->depth_mm * 1e-3;
    if (t < ta)
      pos[2] = sr_haptics_height (p, s, x, y)
          + (sp->approach_mm - speed * t) * 1e-3;
    return;
  }
  l = fmod (speed * (t - ta) / sc, 2.0 * lg);
  if (l > lg)
    l = 2.0 * lg - l;           /* back along the same path */
  k = (lu + dv) > 0.0 ? (int) floor (l / (lu + dv)) : 0;
  if (k > L - 1)
    k = L - 1;
  l -= k * (lu + dv);
  if (l <= lu) {
    u = (k % 2 == 0) ? u0 + l : u1 - l;
    v = v0 + k * dv;
  } else {
    u = (k % 2 == 0) ? u1 : u0;
    v = v0 + k * dv + (l - lu);
  }
  sr_haptics_grid_to_device (p, s, u, v, &pos[0], &pos[1]);
  pos[2] = sr_haptics_height (p, s, pos[0], pos[1]) - sp->depth_mm * 1e-3;
}

static int
sim_open (SrHapticDevice * d)
{
  Sim *sim = d->impl;
  sim->seq = 0;
  return SR_HAPTIC_OK;
}

static int
sim_read (SrHapticDevice * d, double t, SrHapticSample * s)
{
  Sim *sim = d->impl;
  if (sim->path.fail_after_s > 0.0 && t >= sim->path.fail_after_s) {
    snprintf (d->error, sizeof d->error, "haptic device %s: simulated unplug "
        "after %.3f s", d->name, sim->path.fail_after_s);
    return SR_HAPTIC_EIO;
  }
  if (sim->params)
    sr_sim_path_position (&sim->path, sim->surface, sim->params, t, s->pos);
  else {
    s->pos[0] = s->pos[1] = 0.0;
    s->pos[2] = 0.01;
  }
  s->buttons = 0;
  s->seq = sim->seq++;
  s->fresh = true;
  return SR_HAPTIC_OK;
}

static int
sim_write (SrHapticDevice * d, const double force[3], unsigned flags)
{
  Sim *sim = d->impl;
  memcpy (sim->force, force, sizeof sim->force);
  sim->flags = flags;
  return SR_HAPTIC_OK;
}

static void
sim_close (SrHapticDevice * d)
{
  Sim *sim = d->impl;
  sim->force[0] = sim->force[1] = sim->force[2] = 0.0;
  sim->flags = 0;
}

static const SrHapticDeviceOps sim_ops = {
  sim_open, sim_read, sim_write, sim_close, NULL
};

SrHapticDevice *
sr_haptic_device_new_sim (const SrSimPath * path)
{
  SrHapticDevice *d = calloc (1, sizeof *d);
  Sim *sim = calloc (1, sizeof *sim);
  if (!d || !sim) {
    free (d);
    free (sim);
    return NULL;
  }
  if (path)
    sim->path = *path;
  else
    sr_sim_path_init (&sim->path);
  d->ops = &sim_ops;
  d->impl = sim;
  snprintf (d->name, sizeof d->name, "sim");
  return d;
}

void
sr_haptic_device_sim_set_surface (SrHapticDevice * d,
    const SrHapticSurface * s, const SrHapticParams * p)
{
  Sim *sim;
  if (!d || d->ops != &sim_ops)
    return;                     /* other devices have a real probe */
  sim = d->impl;
  sim->surface = s;
  sim->params = p;
}

void
sr_haptic_device_sim_last_force (SrHapticDevice * d, double f[3],
    unsigned *flags)
{
  Sim *sim;
  if (!d || d->ops != &sim_ops)
    return;
  sim = d->impl;
  memcpy (f, sim->force, sizeof sim->force);
  if (flags)
    *flags = sim->flags;
}

/* ---- hid ---------------------------------------------------------------- */

typedef struct {
  SrHidConfig cfg;
  SrHidOpenFunc open_fn;
  void *open_user;
  SrHidTransport *tr;
  uint32_t seq;
  bool heartbeat;
  bool have_input;
  double last_fresh_t;          /* < 0: no read yet */
  SrHapticSample last;
} Hid;

void
sr_hid_config_init (SrHidConfig * c)
{
  memset (c, 0, sizeof *c);
  c->vendor_id = 0x1209;
  c->product_id = 0x0001;
  c->max_force = 3.3;
  c->stale_timeout_s = 0.25;
}

static SrHidTransport *
open_hidapi (const SrHidMatch * m, void *user, char *err, size_t errlen)
{
  return sr_hid_transport_open_hidapi (m, err, errlen);
}

static void
hid_describe (SrHapticDevice * d)
{
  Hid *h = d->impl;
  if (h->cfg.path[0])
    snprintf (d->name, sizeof d->name, "hid %s", h->cfg.path);
  else
    snprintf (d->name, sizeof d->name, "hid %04x:%04x%s%s", h->cfg.vendor_id,
        h->cfg.product_id, h->cfg.serial[0] ? " serial " : "", h->cfg.serial);
}

static int
hid_open (SrHapticDevice * d)
{
  Hid *h = d->impl;
  SrHidMatch m = { h->cfg.vendor_id, h->cfg.product_id, h->cfg.serial,
    h->cfg.path
  };
  char err[300] = "";
  hid_describe (d);
  h->tr = h->open_fn (&m, h->open_user, err, sizeof err);
  if (!h->tr) {
    snprintf (d->error, sizeof d->error, "haptic device %s: %s", d->name,
        err[0] ? err : "could not be opened");
    return SR_HAPTIC_ENODEV;
  }
  if (h->tr->name[0])
    snprintf (d->name, sizeof d->name, "hid %s", h->tr->name);
  h->seq = 0;
  h->heartbeat = false;
  h->have_input = false;
  h->last_fresh_t = -1.0;
  memset (&h->last, 0, sizeof h->last);
  return SR_HAPTIC_OK;
}

static int
hid_read (SrHapticDevice * d, double t, SrHapticSample * s)
{
  Hid *h = d->impl;
  uint8_t buf[SR_HID_REPORT_SIZE];
  bool fresh = false;

  if (h->last_fresh_t < 0.0)
    h->last_fresh_t = t;
  /* drain what is queued, keep the newest position */
  for (int n = 0; n < 32; n++) {
    SrHidInput in;
    int r = h->tr->read_report (h->tr, buf, sizeof buf, 0);
    if (r < 0) {
      snprintf (d->error, sizeof d->error, "haptic device %s stopped "
          "answering (unplugged?): %s", d->name, h->tr->error);
      return SR_HAPTIC_EIO;
    }
    if (r == 0)
      break;
    if (buf[0] != SR_HID_INPUT_REPORT_ID)
      continue;                 /* another report of the device: not ours */
    if (sr_hid_decode_input (buf, (size_t) r, &in) < 0) {
      snprintf (d->error, sizeof d->error, "haptic device %s sent an input "
          "report of %d bytes, version %u: expected %d bytes or more, "
          "version %u (docs/haptics.md)", d->name, r, r > 1 ? buf[1] : 0,
          SR_HID_INPUT_MIN_SIZE, SR_HID_PROTOCOL_VERSION);
      return SR_HAPTIC_EPROTO;
    }
    for (int a = 0; a < 3; a++)
      h->last.pos[a] = in.pos_um[a] * 1e-6;
    h->last.buttons = in.buttons;
    h->last.seq = in.seq;
    fresh = true;
  }
  if (fresh) {
    h->have_input = true;
    h->last_fresh_t = t;
  } else if (t - h->last_fresh_t > h->cfg.stale_timeout_s) {
    snprintf (d->error, sizeof d->error, "haptic device %s sent no input "
        "report for %.0f ms", d->name, (t - h->last_fresh_t) * 1e3);
    return SR_HAPTIC_ETIMEDOUT;
  }
  *s = h->last;
  s->fresh = fresh;
  if (!h->have_input) {
    /* no position yet: far above everything, so nothing is touched */
    s->pos[0] = s->pos[1] = 0.0;
    s->pos[2] = 1.0;
  }
  return SR_HAPTIC_OK;
}

static int
hid_send (SrHapticDevice * d, const double force[3], unsigned flags)
{
  Hid *h = d->impl;
  uint8_t buf[SR_HID_REPORT_SIZE];
  SrHidOutput o;
  int r;

  h->heartbeat = !h->heartbeat;
  o.flags = (uint16_t) (((flags & SR_HAPTIC_WRITE_ENABLE) ? SR_HID_FLAG_ENABLE
          : 0) | (h->heartbeat ? SR_HID_FLAG_HEARTBEAT : 0));
  o.seq = h->seq++;
  for (int a = 0; a < 3; a++)
    o.force_mN[a] = sr_hid_newton_to_mN (force[a]);
  o.max_force_mN = (uint32_t) (h->cfg.max_force > 0.0 ?
      sr_hid_newton_to_mN (h->cfg.max_force) : 0);
  sr_hid_encode_output (&o, buf);
  r = h->tr->write_report (h->tr, buf, sizeof buf);
  if (r < 0) {
    snprintf (d->error, sizeof d->error, "haptic device %s stopped "
        "answering (unplugged?): %s", d->name, h->tr->error);
    return SR_HAPTIC_EIO;
  }
  if (r != (int) sizeof buf) {
    snprintf (d->error, sizeof d->error, "haptic device %s took %d of %zu "
        "bytes of an output report", d->name, r, sizeof buf);
    return SR_HAPTIC_EIO;
  }
  return SR_HAPTIC_OK;
}

static void
hid_close (SrHapticDevice * d)
{
  Hid *h = d->impl;
  const double zero[3] = { 0.0, 0.0, 0.0 };
  if (!h->tr)
    return;
  /* best effort: leave the device disabled with zero force */
  hid_send (d, zero, 0);
  h->tr->close (h->tr);
  h->tr = NULL;
}

static const SrHapticDeviceOps hid_ops = {
  hid_open, hid_read, hid_send, hid_close, NULL
};

SrHapticDevice *
sr_haptic_device_new_hid (const SrHidConfig * c, SrHidOpenFunc open_fn,
    void *open_user)
{
  SrHapticDevice *d = calloc (1, sizeof *d);
  Hid *h = calloc (1, sizeof *h);
  if (!d || !h) {
    free (d);
    free (h);
    return NULL;
  }
  if (c)
    h->cfg = *c;
  else
    sr_hid_config_init (&h->cfg);
  h->open_fn = open_fn ? open_fn : open_hidapi;
  h->open_user = open_user;
  d->ops = &hid_ops;
  d->impl = h;
  hid_describe (d);
  return d;
}
