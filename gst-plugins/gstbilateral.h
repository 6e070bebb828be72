/* gstbilateral.h: bilateral, edge-preserving smoothing of the intensity
 * field (eqs. 2-6). */
#ifndef SR_BILATERAL_ELEMENT_H
#define SR_BILATERAL_ELEMENT_H

#include "gstfieldfilter.h"

G_BEGIN_DECLS

#define SR_TYPE_BILATERAL (sr_bilateral_get_type ())
G_DECLARE_FINAL_TYPE (SrBilateral, sr_bilateral, SR, BILATERAL, SrFieldFilter)

G_END_DECLS
#endif
