/* pre/bilateral_simd.h: the bilateral filter of eqs. (2)-(6) in SIMD lanes.
 *
 * Same contract as sr_bilateral_direct_f32 (bilateral.h) for finite input:
 * circular window dx^2 + dy^2 <= radius^2, reflect-101 borders repeated as
 * often as needed, G(d) = exp(-d^2 / (2 sigma^2)) in space and range,
 * normalised by the weight sum. Measured within 1e-6 (absolute, frames in
 * [0, 1]) of the direct double sums; see docs/bilateral-simd.md.
 *
 * The frame is copied once into a padded buffer, so src == dst is allowed.
 * The padded buffer and the window table live in a per-thread cache reused
 * across calls: no allocation per frame while size and parameters stay.
 */
#ifndef SR_BILATERAL_SIMD_H
#define SR_BILATERAL_SIMD_H

#include "common/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The statuses it returns besides SR_OK, by what they mean here. The last
 * three mean "use another filter". */
#define SR_BILATERAL_SIMD_EARGS        SR_ERR_ARG /* NULL, size/radius/sigma bad */
#define SR_BILATERAL_SIMD_ENOMEM       SR_ERR_NOMEM /* scratch allocation failed */
#define SR_BILATERAL_SIMD_ENONFINITE   SR_ERR_NONFINITE /* src holds NaN or +-Inf */
#define SR_BILATERAL_SIMD_EUNSUPPORTED SR_ERR_UNSUPPORTED /* outside float's safe range */

/* Planes are float32, row-major, width floats a row. Returns SR_OK or one
 * of the statuses above; dst is untouched on error. Unsupported: radius >
 * 255, |I| > 1e18, 1/(2 sigma_range^2) above 1e30 (sigma_range
 * below 7e-16). */
SrStatus sr_bilateral_simd_f32 (const float *src, float *dst, int width,
    int height, int radius, double sigma_space, double sigma_range);

/* The same, rows split over n_threads threads (started per call, at most
 * 8; 1 or less runs in the caller's thread). Output is identical. */
SrStatus sr_bilateral_simd_f32_threads (const float *src, float *dst, int width,
    int height, int radius, double sigma_space, double sigma_range,
    int n_threads);

/* A sentence for a status it returned, for error messages. */
const char *sr_bilateral_simd_strerror (int code);

/* Name of the code path the dispatcher picks ("avx512f", "avx2",
 * "generic"), for benchmarks and logs. */
const char *sr_bilateral_simd_isa (void);

/* Forces a code path by name (as above) for tests and benchmarks; NULL or
 * "" restores the automatic choice. Returns SR_ERR_ARG for an unknown name,
 * SR_ERR_UNSUPPORTED when the CPU lacks it. */
SrStatus sr_bilateral_simd_set_isa (const char *name);

/* Frees the calling thread's cache now (it is also freed at thread exit). */
void sr_bilateral_simd_release (void);

#ifdef __cplusplus
}
#endif
#endif
