/* pre/sobel.c: see sobel.h. */
#include "pre/sobel.h"
#include "common/grid.h"

#include <math.h>
#include <stdlib.h>

SrStatus
sr_sobel_f32 (const float *src, int width, int height, double scale,
    float *gx, float *gy, float *scratch)
{
  float *restrict s, *restrict t, *buf = scratch;
  const float k = (float) scale;

  if (!src || !gx || !gy || width <= 0 || height <= 0 || !isfinite (scale))
    return SR_ERR_ARG;
  if (!buf) {
    buf = malloc (sizeof (float) * 2 * (size_t) width);
    if (!buf)
      return SR_ERR_NOMEM;
  }
  s = buf;                      /* vertical smoothing  [1 2 1]^T  */
  t = buf + width;              /* vertical difference [-1 0 1]^T */
  for (int y = 0; y < height; y++) {
    const float *restrict rm =
        src + (size_t) sr_reflect101_1 (y - 1, height) * width;
    const float *restrict r0 = src + (size_t) y * width;
    const float *restrict rp =
        src + (size_t) sr_reflect101_1 (y + 1, height) * width;
    float *restrict ox = gx + (size_t) y * width;
    float *restrict oy = gy + (size_t) y * width;

    for (int x = 0; x < width; x++) {
      s[x] = rm[x] + 2.0f * r0[x] + rp[x];
      t[x] = rp[x] - rm[x];
    }
    if (width == 1) {
      ox[0] = k * (s[0] - s[0]);
      oy[0] = k * (4.0f * t[0]);
      continue;
    }
    /* Horizontal pass: gx = [-1 0 1] s, gy = [1 2 1] t. */
    ox[0] = k * (s[1] - s[1]);
    oy[0] = k * (t[1] + 2.0f * t[0] + t[1]);
    for (int x = 1; x < width - 1; x++) {
      ox[x] = k * (s[x + 1] - s[x - 1]);
      oy[x] = k * (t[x - 1] + 2.0f * t[x] + t[x + 1]);
    }
    ox[width - 1] = k * (s[width - 2] - s[width - 2]);
    oy[width - 1] = k * (t[width - 2] + 2.0f * t[width - 1] + t[width - 2]);
  }
  if (buf != scratch)
    free (buf);
  return SR_OK;
}

size_t
sr_sobel_mark_missing (const float *src, size_t n, double saturation,
    float *gx, float *gy)
{
  size_t marked = 0;
  const int sat_on = saturation > 0.0;
  /* Compared in float32, the type of the field: a pixel stored as 0.9f
   * reaches a saturation of 0.9. */
  const float thr = (float) saturation;
  if (!sat_on && !sr_has_nonfinite_f32 (src, n))
    return 0;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite (src[i]) || (sat_on && src[i] >= thr)) {
      gx[i] = NAN;
      gy[i] = NAN;
      marked++;
    }
  }
  return marked;
}
