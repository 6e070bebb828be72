/* hapticstats.h: the 'haptic-stats' message structure of hapticsink. */
#ifndef SR_HAPTIC_STATS_H
#define SR_HAPTIC_STATS_H

#include <gst/gst.h>
#include "haptics/servo.h"

G_BEGIN_DECLS

/* A new "haptic-stats" structure holding every field of st. */
GstStructure *sr_haptic_stats_structure (const SrServoStats * st);

G_END_DECLS
#endif
