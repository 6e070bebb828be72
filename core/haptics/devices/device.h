/* haptics/devices/device.h: one small interface over haptic devices.
 *
 *   open   -> SR_OK or an SrStatus (common/status.h), with the sentence in
 *             dev->err
 *   read   -> probe position (device frame, metres) and buttons
 *   write  -> force (N) and flags
 *   close
 *
 * Backends, one file each: sim.c (a probe on a documented scan path,
 * docs/haptics.md) and hid.c (the raw-HID protocol of hid_protocol.h over
 * a transport, hidapi by default, a fake one in the tests). read only
 * polls and write is one system call; a HID device that stops taking
 * reports can block a write up to the kernel's USB timeout, so the servo
 * runtime (haptics/servo.h) calls a device that does real I/O from its
 * own I/O thread (sr_haptic_device_does_io).
 */
#ifndef SR_HAPTIC_DEVICE_H
#define SR_HAPTIC_DEVICE_H

#include <stdbool.h>
#include <stdint.h>

#include "common/status.h"
#include "haptics/render.h"
#include "haptics/devices/hid_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif


typedef struct {
  double pos[3];                /* metres, device frame */
  uint32_t buttons;
  uint32_t seq;                 /* report sequence (sim: tick) */
  bool fresh;                   /* a new report arrived this read */
} SrHapticSample;

typedef struct SrHapticDevice SrHapticDevice;

typedef struct {
  SrStatus (*open) (SrHapticDevice * d);
  /* t: seconds since the servo started, on its schedule */
  SrStatus (*read) (SrHapticDevice * d, double t, SrHapticSample * s);
  SrStatus (*write) (SrHapticDevice * d, const double force[3],
      unsigned flags);
  void (*close) (SrHapticDevice * d);
  void (*destroy) (SrHapticDevice * d);
  bool does_io;                 /* system calls that may block: I/O thread */
} SrHapticDeviceOps;

/* write flags */
#define SR_HAPTIC_WRITE_ENABLE 0x1u

struct SrHapticDevice {
  const SrHapticDeviceOps *ops;
  void *impl;
  bool is_open;
  char name[300];               /* says which device, for messages */
  SrError err;                  /* the last error, with its sentence */
};

SrStatus sr_haptic_device_open (SrHapticDevice * d);
SrStatus sr_haptic_device_read (SrHapticDevice * d, double t,
    SrHapticSample * s);
SrStatus sr_haptic_device_write (SrHapticDevice * d, const double force[3],
    unsigned flags);
/* The backend makes system calls that may block (hid), so a servo calls it
 * off its own thread; false for the sim. */
bool sr_haptic_device_does_io (const SrHapticDevice * d);
void sr_haptic_device_close (SrHapticDevice * d);
void sr_haptic_device_free (SrHapticDevice * d);

/* ---- sim (sim.c) ---------------------------------------------------------- */

typedef struct {
  double speed_mm_s;            /* along the path (default 20) */
  int lines;                    /* raster lines (default 8) */
  double margin;                /* grid fraction left out each side (0.1) */
  double depth_mm;              /* below the surface (default 0.5) */
  double approach_mm;           /* starts this far above (default 2) */
  double fail_after_s;          /* > 0: behaves as unplugged from then on */
} SrSimPath;

void sr_sim_path_init (SrSimPath * p);
SrHapticDevice *sr_haptic_device_new_sim (const SrSimPath * path);
/* The surface and workspace the probe scans; the pointers must stay valid
 * until the next call (the servo sets them every tick). NULL: no surface,
 * the probe waits 10 mm above the origin. */
void sr_haptic_device_sim_set_surface (SrHapticDevice * d,
    const SrHapticSurface * s, const SrHapticParams * p);
/* The path itself (position at time t), for tests and docs. */
void sr_sim_path_position (const SrSimPath * path, const SrHapticSurface * s,
    const SrHapticParams * p, double t, double pos[3]);
/* The last force written (tests). */
void sr_haptic_device_sim_last_force (SrHapticDevice * d, double f[3],
    unsigned *flags);

/* ---- hid (hid.c) ---------------------------------------------------------- */

typedef SrHidTransport *(*SrHidOpenFunc) (const SrHidMatch * m, void *user,
    char *err, size_t errlen);

typedef struct {
  uint16_t vendor_id, product_id;
  char serial[64];
  char path[256];
  double max_force;             /* N, sent in every output report */
  double stale_timeout_s;       /* no input report this long: SR_ERR_TIMEOUT */
} SrHidConfig;

void sr_hid_config_init (SrHidConfig * c);
/* open_fn NULL: hidapi; in a build without hidapi (meson -Dhidapi=disabled)
 * opening it then fails with SR_ERR_UNSUPPORTED and a sentence saying so. */
SrHapticDevice *sr_haptic_device_new_hid (const SrHidConfig * c,
    SrHidOpenFunc open_fn, void *open_user);

#ifdef __cplusplus
}
#endif
#endif
