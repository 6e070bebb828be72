/* haptics/devices/hid_protocol.c: report encoding and the hidapi transport. */
#include "haptics/devices/hid_protocol.h"

#include <hidapi/hidapi.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

static void
put_u16 (uint8_t * b, uint16_t v)
{
  b[0] = v & 0xff;
  b[1] = v >> 8;
}

static void
put_u32 (uint8_t * b, uint32_t v)
{
  b[0] = v & 0xff;
  b[1] = (v >> 8) & 0xff;
  b[2] = (v >> 16) & 0xff;
  b[3] = v >> 24;
}

static uint16_t
get_u16 (const uint8_t * b)
{
  return (uint16_t) (b[0] | (b[1] << 8));
}

static uint32_t
get_u32 (const uint8_t * b)
{
  return (uint32_t) b[0] | ((uint32_t) b[1] << 8) | ((uint32_t) b[2] << 16)
      | ((uint32_t) b[3] << 24);
}

size_t
sr_hid_encode_output (const SrHidOutput * o, uint8_t * buf)
{
  memset (buf, 0, SR_HID_REPORT_SIZE);
  buf[0] = SR_HID_OUTPUT_REPORT_ID;
  buf[1] = SR_HID_PROTOCOL_VERSION;
  put_u16 (buf + 2, o->flags);
  put_u32 (buf + 4, o->seq);
  for (int a = 0; a < 3; a++)
    put_u32 (buf + 8 + 4 * a, (uint32_t) o->force_mN[a]);
  put_u32 (buf + 20, o->max_force_mN);
  return SR_HID_REPORT_SIZE;
}

int
sr_hid_decode_output (const uint8_t * buf, size_t len, SrHidOutput * o)
{
  if (len < 24 || buf[0] != SR_HID_OUTPUT_REPORT_ID
      || buf[1] != SR_HID_PROTOCOL_VERSION)
    return -1;
  o->flags = get_u16 (buf + 2);
  o->seq = get_u32 (buf + 4);
  for (int a = 0; a < 3; a++)
    o->force_mN[a] = (int32_t) get_u32 (buf + 8 + 4 * a);
  o->max_force_mN = get_u32 (buf + 20);
  return 0;
}

size_t
sr_hid_encode_input (const SrHidInput * in, uint8_t * buf)
{
  memset (buf, 0, SR_HID_REPORT_SIZE);
  buf[0] = SR_HID_INPUT_REPORT_ID;
  buf[1] = SR_HID_PROTOCOL_VERSION;
  put_u16 (buf + 2, in->status);
  put_u32 (buf + 4, in->seq);
  for (int a = 0; a < 3; a++)
    put_u32 (buf + 8 + 4 * a, (uint32_t) in->pos_um[a]);
  put_u32 (buf + 20, in->buttons);
  put_u32 (buf + 24, in->ack_seq);
  return SR_HID_REPORT_SIZE;
}

int
sr_hid_decode_input (const uint8_t * buf, size_t len, SrHidInput * in)
{
  if (len < SR_HID_INPUT_MIN_SIZE || buf[0] != SR_HID_INPUT_REPORT_ID
      || buf[1] != SR_HID_PROTOCOL_VERSION)
    return -1;
  in->status = get_u16 (buf + 2);
  in->seq = get_u32 (buf + 4);
  for (int a = 0; a < 3; a++)
    in->pos_um[a] = (int32_t) get_u32 (buf + 8 + 4 * a);
  in->buttons = get_u32 (buf + 20);
  in->ack_seq = get_u32 (buf + 24);
  return 0;
}

int32_t
sr_hid_newton_to_mN (double f)
{
  double m = f * 1000.0;
  if (!isfinite (m))
    return 0;
  if (m > 2147483647.0)
    return INT32_MAX;
  if (m < -2147483648.0)
    return INT32_MIN;
  return (int32_t) lround (m);
}

/* ---- hidapi transport -------------------------------------------------- */

typedef struct {
  SrHidTransport t;
  hid_device *dev;
} HidapiTransport;

static void
wide_to_utf8 (const wchar_t * w, char *out, size_t n)
{
  if (!w) {
    snprintf (out, n, "(none)");
    return;
  }
  if (wcstombs (out, w, n) == (size_t) - 1 && n)
    snprintf (out, n, "(unprintable)");
  out[n - 1] = '\0';
}

static void
hidapi_note_error (HidapiTransport * h, const char *what)
{
  char msg[160];
  wide_to_utf8 (hid_error (h->dev), msg, sizeof msg);
  snprintf (h->t.error, sizeof h->t.error, "%s on HID device %s failed: %s",
      what, h->t.name, msg);
}

static int
hidapi_write (SrHidTransport * t, const uint8_t * buf, size_t len)
{
  HidapiTransport *h = (HidapiTransport *) t;
  int r = hid_write (h->dev, buf, len);
  if (r < 0)
    hidapi_note_error (h, "writing a report");
  return r;
}

static int
hidapi_read (SrHidTransport * t, uint8_t * buf, size_t len, int timeout_ms)
{
  HidapiTransport *h = (HidapiTransport *) t;
  int r = hid_read_timeout (h->dev, buf, len, timeout_ms);
  if (r < 0)
    hidapi_note_error (h, "reading a report");
  return r;
}

static void
hidapi_close (SrHidTransport * t)
{
  HidapiTransport *h = (HidapiTransport *) t;
  if (h->dev)
    hid_close (h->dev);
  free (h);
}

static int
hidapi_init (char *err, size_t errlen)
{
  static int done = 0;
  if (done)
    return 0;
  if (hid_init () != 0) {
    snprintf (err, errlen, "hidapi could not be initialised");
    return -1;
  }
  done = 1;
  return 0;
}

static void
describe_match (const SrHidMatch * m, char *out, size_t n)
{
  if (m->path && m->path[0])
    snprintf (out, n, "at path %s", m->path);
  else
    snprintf (out, n, "with vendor-id 0x%04x product-id 0x%04x%s%s",
        m->vendor_id, m->product_id,
        m->serial && m->serial[0] ? " serial " : "",
        m->serial && m->serial[0] ? m->serial : "");
}

SrHidTransport *
sr_hid_transport_open_hidapi (const SrHidMatch * m, char *err, size_t errlen)
{
  char want[200];
  hid_device *dev = NULL;
  char path[120] = "", serial[64] = "";
  uint16_t vid = m->vendor_id, pid = m->product_id;
  HidapiTransport *h;

  describe_match (m, want, sizeof want);
  if (hidapi_init (err, errlen) < 0)
    return NULL;
  if (m->path && m->path[0]) {
    dev = hid_open_path (m->path);
    snprintf (path, sizeof path, "%s", m->path);
  } else {
    struct hid_device_info *list, *d;
    if (vid == 0 && pid == 0) {
      snprintf (err, errlen, "refusing to open any HID device: set vendor-id "
          "and product-id (or path) of the haptic device");
      return NULL;
    }
    list = hid_enumerate (vid, pid);
    for (d = list; d; d = d->next) {
      char s[64];
      wide_to_utf8 (d->serial_number, s, sizeof s);
      if (m->serial && m->serial[0] && strcmp (s, m->serial) != 0)
        continue;
      snprintf (path, sizeof path, "%s", d->path);
      snprintf (serial, sizeof serial, "%s", s);
      vid = d->vendor_id;
      pid = d->product_id;
      break;
    }
    hid_free_enumeration (list);
    if (!path[0]) {
      snprintf (err, errlen, "no HID device %s is attached (is it plugged "
          "in, and does the udev rule of docs/haptics.md give you access?)",
          want);
      return NULL;
    }
    dev = hid_open_path (path);
  }
  if (!dev) {
    snprintf (err, errlen, "the HID device %s (%s) could not be opened: "
        "no such device or no permission (see the udev rule in "
        "docs/haptics.md)", want, path);
    return NULL;
  }
  h = calloc (1, sizeof *h);
  if (!h) {
    hid_close (dev);
    snprintf (err, errlen, "out of memory");
    return NULL;
  }
  h->dev = dev;
  h->t.write_report = hidapi_write;
  h->t.read_report = hidapi_read;
  h->t.close = hidapi_close;
  if (serial[0])
    snprintf (h->t.name, sizeof h->t.name, "%04x:%04x serial %s (%s)", vid,
        pid, serial, path);
  else
    snprintf (h->t.name, sizeof h->t.name, "%04x:%04x (%s)", vid, pid, path);
  return &h->t;
}

int
sr_hid_list_devices (uint16_t vendor_id, uint16_t product_id,
    void (*line) (void *user, const char *text), void *user, char *err,
    size_t errlen)
{
  struct hid_device_info *list, *d;
  int n = 0;
  if (hidapi_init (err, errlen) < 0)
    return -1;
  list = hid_enumerate (vendor_id, product_id);
  for (d = list; d; d = d->next) {
    char text[640], man[80], prod[80], ser[64];
    wide_to_utf8 (d->manufacturer_string, man, sizeof man);
    wide_to_utf8 (d->product_string, prod, sizeof prod);
    wide_to_utf8 (d->serial_number, ser, sizeof ser);
    snprintf (text, sizeof text, "%04x:%04x  %s  serial %s  \"%s\" \"%s\"  "
        "usage-page 0x%04x usage 0x%04x interface %d", d->vendor_id,
        d->product_id, d->path, ser, man, prod, d->usage_page, d->usage,
        d->interface_number);
    line (user, text);
    n++;
  }
  hid_free_enumeration (list);
  return n;
}
