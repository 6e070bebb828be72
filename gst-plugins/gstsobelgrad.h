/* gstsobelgrad.h: sobelgrad, intensity field -> gradient field (gx, gy)
 * by the 3x3 Sobel operator (eqs. 7-11). */
#ifndef SR_SOBEL_GRAD_H
#define SR_SOBEL_GRAD_H

#include "gstfieldfilter.h"

G_BEGIN_DECLS

#define SR_TYPE_SOBEL_GRAD (sr_sobel_grad_get_type ())
G_DECLARE_FINAL_TYPE (SrSobelGrad, sr_sobel_grad, SR, SOBEL_GRAD,
    SrFieldFilter)

G_END_DECLS
#endif
