/* roughmsg.h: reading the per-frame 'roughness' element message of the
 * roughness element (gst-plugins/gstroughness.c) in the tools that run it
 * (skinrough, skinlaunch). */
#ifndef SR_ROUGHMSG_H
#define SR_ROUGHMSG_H

#include <gst/gst.h>

/* The statistics of the whole surface: mean, variance, Sa, Sq, Ssk, Sku,
 * Sz. A value the message lacks is left as it was. */
void sr_roughmsg_surface (const GstStructure * s, double *mean,
    double *variance, double *sa, double *sq, double *ssk, double *sku,
    double *sz);

/* The region of interest, x, y, width, height: TRUE when the message has
 * one (the element posts the four together); FALSE, the rest of roi left
 * as it was, from the first one missing. */
gboolean sr_roughmsg_roi (const GstStructure * s, int roi[4]);

#endif
