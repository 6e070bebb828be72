/* gstsfgblend.h: sfgblend, gradient field -> height field on the
 * (W+1)x(H+1) vertex grid: the DGP surface from gradients (local shaping
 * and global blending, eq. 16) or one of two baseline integrators. */
#ifndef SR_SFG_BLEND_H
#define SR_SFG_BLEND_H

#include "gstfieldfilter.h"
#include "sfg/sfg.h"           /* SrSfgMethod */

G_BEGIN_DECLS

#define SR_TYPE_SFG_METHOD (sr_sfg_method_get_type ())
GType sr_sfg_method_get_type (void);

#define SR_TYPE_SFG_BLEND (sr_sfg_blend_get_type ())
G_DECLARE_FINAL_TYPE (SrSfgBlend, sr_sfg_blend, SR, SFG_BLEND, SrFieldFilter)

G_END_DECLS
#endif
