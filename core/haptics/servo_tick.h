/* haptics/servo_tick.h: one servo tick, device to device: read the probe, render
 * (haptics.h), write the force. The hapticsink servo thread calls it at
 * `rate`; tests call it with a fake device transport.
 *
 * On any device error the commanded force becomes zero, one last
 * zero-force, force-disabled report is attempted, and the servo stays
 * failed (every later tick returns the same error without touching the
 * device). No allocation.
 */
#ifndef SR_HAPTIC_SERVO_H
#define SR_HAPTIC_SERVO_H

#include "haptics/devices/device.h"
#include "haptics/render.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  SrHapticDevice *dev;
  SrHapticParams params;
  SrHapticState state;
  SrHapticSample sample;        /* the last probe reading */
  SrHapticOutput out;           /* the last commanded force */
  int failed;                   /* 0, or the device error that stopped it */
} SrHapticServo;

void sr_haptic_servo_init (SrHapticServo * sv, SrHapticDevice * dev,
    const SrHapticParams * params);
/* t: scheduled time since start (s), dt: time since the previous tick (s).
 * Returns SR_HAPTIC_OK or the device error (dev->error says more). */
int sr_haptic_servo_tick (SrHapticServo * sv, const SrHapticSurface * surface,
    double t, double dt, bool stopping);

#ifdef __cplusplus
}
#endif
#endif
