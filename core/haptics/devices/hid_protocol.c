/* haptics/devices/hid_protocol.c: report encoding and decoding (the hidapi
 * transport is hid_hidapi.c). */
#include "haptics/devices/hid_protocol.h"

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
