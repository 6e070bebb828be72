/* pre/sobel.h: image gradients by the 3x3 Sobel operator (the paper's
 * eqs. 7-11), reflect-101 borders, times `scale`:
 *
 *   gx = scale * [-1 0 1; -2 0 2; -1 0 1] * I     (x = column, rightward)
 *   gy = scale * [-1 -2 -1; 0 0 0; 1 2 1] * I     (y = row, downward)
 *
 * scale 0.125 makes a ramp I = a*x give gx = a. A frame 1 pixel wide
 * (tall) reflects onto the pixel itself, so gx (gy) is 0 there.
 * Planes are float32, row-major, tightly packed (width floats a row).
 */
#ifndef SR_SOBEL_H
#define SR_SOBEL_H

#include <stddef.h>

#include "common/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* gx and gy of src. `scratch` holds 2 * width floats (allocate once per
 * size), or NULL to allocate for the call. The zero-weight taps are not
 * evaluated (as in cv::Sobel), so a NaN pixel reaches the gradients of
 * its neighbours but not its own; sr_sobel_mark_missing covers that.
 * Returns SR_OK, SR_ERR_ARG on bad arguments, SR_ERR_NOMEM. */
SrStatus sr_sobel_f32 (const float *src, int width, int height, double scale,
    float *gx, float *gy, float *scratch);

/* Sets gx = gy = NaN at every pixel whose intensity is not finite or,
 * when saturation > 0, reaches saturation (I >= saturation): a missing
 * facet for the surface solver. Returns the number of pixels marked. */
size_t sr_sobel_mark_missing (const float *src, size_t n, double saturation,
    float *gx, float *gy);

#ifdef __cplusplus
}
#endif
#endif
