/* pre/stretch.c: see stretch.h. */
#include "pre/stretch.h"
#include "common/names.h"

#include <math.h>
#include <stdlib.h>

/* BT.601 luma on values scaled to [0,1]; the 1/255 is folded in. */
#define KR (0.299 / 255.0)
#define KG (0.587 / 255.0)
#define KB (0.114 / 255.0)

static void
luma_gray8 (const uint8_t * row, int width, double *out)
{
  for (int x = 0; x < width; x++)
    out[x] = row[x] * (1.0 / 255.0);
}

static void
luma_gray16_le (const uint8_t * row, int width, double *out)
{
  for (int x = 0; x < width; x++)
    out[x] = (double) (row[2 * x] | (row[2 * x + 1] << 8)) * (1.0 / 65535.0);
}

/* Packed 8-bit RGB variants: bytes per pixel and the R/B offsets. */
#define DEFINE_LUMA_PACKED(name, bpp, ro, go, bo)                        \
  static void                                                            \
  name (const uint8_t * row, int width, double *out)                     \
  {                                                                      \
    for (int x = 0; x < width; x++) {                                    \
      const uint8_t *p = row + (size_t) x * (bpp);                       \
      out[x] = KR * p[ro] + KG * p[go] + KB * p[bo];                     \
    }                                                                    \
  }

DEFINE_LUMA_PACKED (luma_rgb, 3, 0, 1, 2)
DEFINE_LUMA_PACKED (luma_bgr, 3, 2, 1, 0)
DEFINE_LUMA_PACKED (luma_rgbx, 4, 0, 1, 2)
DEFINE_LUMA_PACKED (luma_bgrx, 4, 2, 1, 0)

static void
luma_yuy2 (const uint8_t * row, int width, double *out)
{
  for (int x = 0; x < width; x++)
    out[x] = row[2 * x] * (1.0 / 255.0);
}

static const SrLumaRowFunc row_funcs[SR_PIXEL_N_LAYOUTS] = {
  luma_gray8, luma_gray16_le, luma_rgb, luma_bgr, luma_rgbx, luma_bgrx,
  luma_yuy2
};

static const char *const layout_names[SR_PIXEL_N_LAYOUTS] = {
  "GRAY8", "GRAY16_LE", "RGB", "BGR", "RGBX", "BGRX", "YUY2"
};

SrLumaRowFunc
sr_luma_row_func (SrPixelLayout layout)
{
  if ((unsigned) layout >= SR_PIXEL_N_LAYOUTS)
    return NULL;
  return row_funcs[layout];
}

const char *
sr_pixel_layout_name (SrPixelLayout layout)
{
  return sr_name_of (layout_names, SR_PIXEL_N_LAYOUTS, (int) layout);
}

SrStatus
sr_luma_image (SrPixelLayout layout, const uint8_t * src, size_t stride,
    int width, int height, float *out)
{
  SrLumaRowFunc f = sr_luma_row_func (layout);
  double *row;
  if (!f || !src || !out || width <= 0 || height <= 0)
    return SR_ERR_ARG;
  row = malloc (sizeof (double) * (size_t) width);
  if (!row)
    return SR_ERR_NOMEM;
  for (int y = 0; y < height; y++) {
    float *o = out + (size_t) y * width;
    f (src + (size_t) y * stride, width, row);
    for (int x = 0; x < width; x++)
      o[x] = (float) row[x];
  }
  free (row);
  return SR_OK;
}

SrStatus
sr_stretch_image (SrLumaRowFunc luma, const uint8_t * src, size_t stride,
    int width, int height, float *out, double *row_scratch, double *c_out,
    double *d_out)
{
  double *row = row_scratch;
  double c = INFINITY, d = -INFINITY, inv;

  if (!luma || !src || !out || width <= 0 || height <= 0)
    return SR_ERR_ARG;
  if (!row) {
    row = malloc (sizeof (double) * (size_t) width);
    if (!row)
      return SR_ERR_NOMEM;
  }
  /* Pass 1: c and d. The rows are converted again in pass 2 rather than
   * kept as float, so the stretch never amplifies a float rounding of g. */
  for (int y = 0; y < height; y++) {
    luma (src + (size_t) y * stride, width, row);
    for (int x = 0; x < width; x++) {
      if (row[x] < c)
        c = row[x];
      if (row[x] > d)
        d = row[x];
    }
  }
  /* Eq. (1); a constant frame has no contrast to stretch: all zeros. */
  inv = d > c ? 1.0 / (d - c) : 0.0;
  for (int y = 0; y < height; y++) {
    float *o = out + (size_t) y * width;
    luma (src + (size_t) y * stride, width, row);
    for (int x = 0; x < width; x++)
      o[x] = (float) ((row[x] - c) * inv);
  }
  if (row != row_scratch)
    free (row);
  if (c_out)
    *c_out = c;
  if (d_out)
    *d_out = d;
  return SR_OK;
}

void
sr_stretch_f32 (float *data, size_t n)
{
  double c = INFINITY, d = -INFINITY, inv;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite (data[i]))
      continue;
    if (data[i] < c)
      c = data[i];
    if (data[i] > d)
      d = data[i];
  }
  inv = d > c ? 1.0 / (d - c) : 0.0;
  for (size_t i = 0; i < n; i++)
    if (isfinite (data[i]))
      data[i] = (float) (((double) data[i] - c) * inv);
}
