/* fakehid.h: what the fake HID transports of the tests share (test_hid.c,
 * test_servo.c, test_robust_haptic.c, fuzz_hid.c): setting up the
 * transport, the unplugged device's error, and the input report of a probe
 * pressed into the surface. Header only, as the fuzz target is also built
 * on its own with libFuzzer. */
#ifndef SR_TESTS_FAKEHID_H
#define SR_TESTS_FAKEHID_H

#include <stdint.h>
#include <stdio.h>

#include "haptics/devices/hid_protocol.h"

static inline void
fakehid_close_nothing (SrHidTransport * t)
{
  (void) t;
}

/* Makes t a transport named `name` over the report functions given; close
 * NULL: closing does nothing. Returns t. */
static inline SrHidTransport *
fakehid_init (SrHidTransport * t,
    int (*write_report) (SrHidTransport *, const uint8_t *, size_t),
    int (*read_report) (SrHidTransport *, uint8_t *, size_t, int),
    void (*close) (SrHidTransport *), const char *name)
{
  t->write_report = write_report;
  t->read_report = read_report;
  t->close = close ? close : fakehid_close_nothing;
  snprintf (t->name, sizeof t->name, "%s", name);
  return t;
}

/* What a read or write of an unplugged fake does: the sentence of a device
 * that is gone, and -1. */
static inline int
fakehid_unplugged (SrHidTransport * t)
{
  snprintf (t->error, sizeof t->error, "fake: No such device");
  return -1;
}

/* Encodes into buf the input report, number seq, of a probe 1 mm below
 * height 0 with the force on; returns its size. */
static inline int
fakehid_pressed_report (uint8_t * buf, uint32_t seq)
{
  SrHidInput in = { 0 };
  in.status = SR_HID_STATUS_FORCE_ON;
  in.seq = seq;
  in.pos_um[2] = -1000;
  return (int) sr_hid_encode_input (&in, buf);
}

/* Decodes an output report into the force in newtons and the flags;
 * returns 0, or -1 for a report that does not decode. */
static inline int
fakehid_decode_force (const uint8_t * buf, size_t len, double force[3],
    unsigned *flags)
{
  SrHidOutput o;
  if (sr_hid_decode_output (buf, len, &o) != 0)
    return -1;
  for (int a = 0; a < 3; a++)
    force[a] = o.force_mN[a] * 1e-3;
  *flags = o.flags;
  return 0;
}

#endif
