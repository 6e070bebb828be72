/* skinfield.h: the application/x-skinfield caps that the numeric stages
 * exchange (see docs/contract.md). One definition for every element.
 *
 * A buffer holds float32 planes in host byte order, row-major and tightly
 * packed (row stride width * 4), one plane after another:
 *   intensity 1 plane (I), gradient 2 (gx, gy), height 1 (z),
 *   surface 3 (z, K, R).
 */
#ifndef SR_SKINFIELD_H
#define SR_SKINFIELD_H

#include <gst/gst.h>

G_BEGIN_DECLS

#define SR_FIELD_MEDIA_TYPE "application/x-skinfield"

typedef enum {
  SR_FIELD_INTENSITY = 0,
  SR_FIELD_GRADIENT,
  SR_FIELD_HEIGHT,
  SR_FIELD_SURFACE,
  SR_FIELD_N_KINDS
} SrFieldKind;

/* Caps strings for pad templates. */
#define SR_FIELD_CAPS_RANGES \
  "width = (int) [ 1, 32767 ], height = (int) [ 1, 32767 ], " \
  "framerate = (fraction) [ 0/1, MAX ]"
#define SR_FIELD_CAPS(kind) \
  SR_FIELD_MEDIA_TYPE ", kind = (string) " kind ", " SR_FIELD_CAPS_RANGES

typedef struct {
  SrFieldKind kind;
  gint width;           /* shape of each plane */
  gint height;
  gint fps_n, fps_d;
} SrFieldInfo;

const gchar *sr_field_kind_name (SrFieldKind kind);
/* Returns SR_FIELD_N_KINDS for an unknown name. */
SrFieldKind sr_field_kind_from_name (const gchar * name);
guint sr_field_kind_planes (SrFieldKind kind);

/* Parses fixed caps. On failure returns FALSE and, when why is not NULL,
 * a newly allocated sentence saying what was wrong. */
gboolean sr_field_info_from_caps (SrFieldInfo * info, const GstCaps * caps,
    gchar ** why);
GstCaps *sr_field_info_to_caps (const SrFieldInfo * info);
void sr_field_info_init (SrFieldInfo * info, SrFieldKind kind, gint width,
    gint height, gint fps_n, gint fps_d);
/* Bytes of one plane and of the whole buffer. */
gsize sr_field_info_plane_size (const SrFieldInfo * info);
gsize sr_field_info_size (const SrFieldInfo * info);

/* Bytes of one buffer of fixed caps, field or raw video: what
 * GstBaseTransform's transform_size and get_unit_size ask. FALSE for caps
 * that are neither. */
gboolean sr_caps_buffer_size (const GstCaps * caps, gsize * size);

/* Maps outbuf for writing and checks that it holds need bytes. On failure
 * posts an element error on el saying which, and returns FALSE with
 * nothing mapped. */
gboolean sr_buffer_map_output (GstElement * el, GstBuffer * outbuf,
    gsize need, GstMapInfo * om);

G_END_DECLS
#endif
