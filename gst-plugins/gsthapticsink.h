/* gsthapticsink.h: hapticsink, haptic palpation of the surface field at a
 * servo rate of about 1 kHz (docs/haptics.md). The rendering model is
 * core/haptics/render.c; devices are core/haptics/devices/device.c and core/haptics/devices/gpio.c; this
 * element is the threads, properties, buffers and messages around them. */
#ifndef SR_HAPTIC_SINK_H
#define SR_HAPTIC_SINK_H

#include <gst/gst.h>
#include <gst/base/gstbasesink.h>

G_BEGIN_DECLS

#define SR_TYPE_HAPTIC_SINK (sr_haptic_sink_get_type ())
G_DECLARE_FINAL_TYPE (SrHapticSink, sr_haptic_sink, SR, HAPTIC_SINK,
    GstBaseSink)

typedef enum {
  SR_HAPTIC_DEVICE_SIM = 0,
  SR_HAPTIC_DEVICE_HID = 1,
} SrHapticDeviceKind;

typedef enum {
  SR_HAPTIC_FOOTSWITCH_HOLD = 0,
  SR_HAPTIC_FOOTSWITCH_TOGGLE = 1,
} SrHapticFootswitchMode;

G_END_DECLS
#endif
