/* pre/stretch.h: grey conversion and contrast stretch (the paper's eq. 1).
 *
 * In:  one image of width x height pixels in one of the SrPixelLayout
 *      layouts, rows `stride` bytes apart (padding allowed).
 * Out: float32 intensity, tightly packed (width floats a row):
 *        g = 0.299 R + 0.587 G + 0.114 B   (BT.601 luma, values in [0,1]),
 *            or the grey / Y value scaled to [0,1];
 *        I = (g - c) / (d - c)             (eq. 1, c/d = frame min/max);
 *      a constant frame gives all zeros.
 * Everything is computed in double and rounded to float once at the end.
 */
#ifndef SR_STRETCH_H
#define SR_STRETCH_H

#include <stddef.h>
#include <stdint.h>

#include "common/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  SR_PIXEL_GRAY8 = 0,           /* 1 byte a pixel; also the Y plane of I420, NV12 */
  SR_PIXEL_GRAY16_LE,           /* 2 bytes, little endian, full scale 65535 */
  SR_PIXEL_RGB,                 /* 3 bytes R G B */
  SR_PIXEL_BGR,
  SR_PIXEL_RGBX,                /* 4 bytes, the 4th ignored (RGBx, RGBA) */
  SR_PIXEL_BGRX,                /* (BGRx, BGRA) */
  SR_PIXEL_YUY2,                /* Y0 U Y1 V: Y at every even byte */
  SR_PIXEL_N_LAYOUTS
} SrPixelLayout;

/* Converts one row of `width` pixels to luma g in [0,1] (double). */
typedef void (*SrLumaRowFunc) (const uint8_t * row, int width, double *out);

/* The row converter of a layout, or NULL for an unknown one. Pick it once
 * per format and reuse it. */
SrLumaRowFunc sr_luma_row_func (SrPixelLayout layout);
const char *sr_pixel_layout_name (SrPixelLayout layout);

/* Luma of a whole image, without the stretch, as float (width a row).
 * Returns SR_OK, SR_ERR_ARG on bad arguments, SR_ERR_NOMEM. */
SrStatus sr_luma_image (SrPixelLayout layout, const uint8_t * src, size_t stride,
    int width, int height, float *out);

/* Grey conversion + eq. (1). `row_scratch` holds `width` doubles (the
 * caller allocates it once per size); with NULL the function allocates
 * it for the call. Optionally returns c and d (NULL to skip).
 * Returns SR_OK, SR_ERR_ARG on bad arguments, SR_ERR_NOMEM. */
SrStatus sr_stretch_image (SrLumaRowFunc luma, const uint8_t * src, size_t stride,
    int width, int height, float *out, double *row_scratch,
    double *c_out, double *d_out);

/* Eq. (1) in place on a float plane of n values. Non-finite values are
 * left out of the min/max and stay as they are. */
void sr_stretch_f32 (float *data, size_t n);

#ifdef __cplusplus
}
#endif
#endif
