/* rough/surface.h: the surface field of one frame, z -> (z, K, R) and the frame's
 * statistics: curvature.h (eq. 17), roughness.h (eqs. 18-19), surfstats.h.
 * All work memory is allocated once for a size (and form degree); a frame
 * allocates nothing.
 */
#ifndef SR_SURFACE_H
#define SR_SURFACE_H

#include <stddef.h>

#include "rough/curvature.h"
#include "rough/roughness.h"
#include "rough/surfstats.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct SrSurface SrSurface;

/* W x H vertex grid, form degree 0..SR_FORM_DEGREE_MAX. NULL on bad sizes. */
SrSurface *sr_surface_new (int width, int height, int form_degree);
void sr_surface_free (SrSurface * s);
int sr_surface_width (const SrSurface * s);
int sr_surface_height (const SrSurface * s);
int sr_surface_form_degree (const SrSurface * s);

/* One frame: z (W x H float32, zs floats a row), mesh spacing p > 0,
 * optional region of interest. Writes K and R as float32 (W x H, tightly
 * packed) when the pointers are not NULL, and the statistics. The double
 * K and R of the last frame stay readable through sr_surface_k/_r.
 * Returns SR_OK, or SR_ERR_ARG on bad arguments. */
SrStatus sr_surface_compute (SrSurface * s, const float *z, size_t zs, double p,
    const SrRoi * roi, float *K_out, float *R_out, SrSurfStats * st);
const double *sr_surface_k (const SrSurface * s);
const double *sr_surface_r (const SrSurface * s);

#ifdef __cplusplus
}
#endif
#endif
