/* haptics/servo_tick.c: see haptic_servo.h. */
#include "haptics/servo_tick.h"

#include <string.h>

void
sr_haptic_servo_init (SrHapticServo * sv, SrHapticDevice * dev,
    const SrHapticParams * params)
{
  memset (sv, 0, sizeof *sv);
  sv->dev = dev;
  sv->params = *params;
  sr_haptic_state_init (&sv->state);
}

static int
fail (SrHapticServo * sv, int status)
{
  const double zero[3] = { 0.0, 0.0, 0.0 };
  memset (sv->out.force, 0, sizeof sv->out.force);
  sv->out.magnitude = 0.0;
  sv->state.gain = 0.0;
  sv->state.contact = false;
  memset (sv->state.slewed, 0, sizeof sv->state.slewed);
  /* keep the device's own message, the zero write may overwrite it */
  if (sv->dev) {
    char keep[sizeof sv->dev->error];
    memcpy (keep, sv->dev->error, sizeof keep);
    sr_haptic_device_write (sv->dev, zero, 0);
    memcpy (sv->dev->error, keep, sizeof keep);
  }
  sv->failed = status;
  return status;
}

int
sr_haptic_servo_tick (SrHapticServo * sv, const SrHapticSurface * surface,
    double t, double dt, bool stopping)
{
  int r;
  unsigned flags;
  if (sv->failed)
    return sv->failed;
  sr_haptic_device_sim_set_surface (sv->dev, surface, &sv->params);
  r = sr_haptic_device_read (sv->dev, t, &sv->sample);
  if (r != SR_HAPTIC_OK)
    return fail (sv, r);
  sr_haptics_render (&sv->state, &sv->params, surface, sv->sample.pos,
      stopping, dt, &sv->out);
  flags = sv->state.gain > 0.0 ? SR_HAPTIC_WRITE_ENABLE : 0;
  r = sr_haptic_device_write (sv->dev, sv->out.force, flags);
  if (r != SR_HAPTIC_OK)
    return fail (sv, r);
  return SR_HAPTIC_OK;
}
