/* gstskinstretch.h: skinstretch, camera video to the intensity field
 * (BT.601 grey conversion and the contrast stretch of eq. 1). */
#ifndef SR_SKIN_STRETCH_H
#define SR_SKIN_STRETCH_H

#include <gst/gst.h>
#include <gst/base/gstbasetransform.h>
#include <gst/video/video.h>

G_BEGIN_DECLS

#define SR_TYPE_SKIN_STRETCH (sr_skin_stretch_get_type ())
G_DECLARE_FINAL_TYPE (SrSkinStretch, sr_skin_stretch, SR, SKIN_STRETCH,
    GstBaseTransform)

G_END_DECLS
#endif
