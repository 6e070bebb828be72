/* pre/bilateral.h: the bilateral filter of the paper's eqs. (2)-(6).
 *
 *   J(p) = 1/W_p * sum_{q in S(p)} G_s(|p-q|) G_r(I(p)-I(q)) I(q)   (eq. 2-4)
 *   W_p  =         sum_{q in S(p)} G_s(|p-q|) G_r(I(p)-I(q))        (eq. 5-6)
 *
 * S(p) is the circular window dx^2 + dy^2 <= radius^2 around p, pixels
 * outside the frame are reflected without repeating the edge (reflect-101,
 * repeated as often as needed for windows larger than the frame), and
 * G(d) = exp(-d^2 / (2 sigma^2)) in space (pixels) and range (intensity).
 *
 * Planes are float32, row-major, tightly packed (width floats a row);
 * src and dst must not overlap.
 */
#ifndef SR_BILATERAL_H
#define SR_BILATERAL_H

#include <stddef.h>

#include "common/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The filter. Radius 0 copies src. A frame of finite values goes to
 * sr_bilateral_simd_f32 (bilateral_simd.h: the sums in SIMD lanes, within
 * about 1e-7 of the direct sums). Where that refuses (extreme radius or
 * values), a finite frame goes to cv::bilateralFilter (within 1e-6 of the
 * direct sums at the defaults, see the tests), unless sigma-range is so
 * small against the frame's range
 * that OpenCV's 4096-bin range table could err by 1e-4 (about
 * sigma_range < 0.0034 (max - min) at the default radius and sigma-space);
 * such frames and frames holding NaN or Inf go to sr_bilateral_direct_f32:
 * OpenCV indexes its table with pixel differences and must never see
 * non-finite ones. Returns SR_OK, SR_ERR_ARG on bad arguments (radius < 0,
 * sigma <= 0, sizes <= 0, overlapping planes), SR_ERR_NOMEM, or the
 * status of cv::bilateralFilter's failure. */
SrStatus sr_bilateral_f32 (const float *src, float *dst, int width, int height,
    int radius, double sigma_space, double sigma_range);

/* The direct sums in C (double accumulators). Non-finite neighbours are
 * left out of both sums; a non-finite centre gives NaN. Returns SR_OK,
 * SR_ERR_ARG, SR_ERR_NOMEM. */
SrStatus sr_bilateral_direct_f32 (const float *src, float *dst, int width,
    int height, int radius, double sigma_space, double sigma_range);

/* sr_reflect101 and sr_has_nonfinite_f32 live in common/grid.h. */
#include "common/grid.h"

#ifdef __cplusplus
}
#endif
#endif
