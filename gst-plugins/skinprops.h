/* skinprops.h: element properties that are plain fields of the instance.
 *
 * Each property is installed with the offset of its field in the instance
 * struct: a gdouble, a gint, a gboolean or an enum (int-sized). The
 * element's set_property and get_property are then the two below, which
 * copy the value between the GValue and the field under the object lock;
 * the streaming thread reads the fields under the same lock. */
#ifndef SR_SKINPROPS_H
#define SR_SKINPROPS_H

#include <gst/gst.h>

G_BEGIN_DECLS

/* The flags of the properties that may change while PLAYING. */
#define SR_PROP_MUTABLE_FLAGS \
  (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_PLAYING)

/* Installs pspec as property prop_id of oc, kept in the field at offset
 * (G_STRUCT_OFFSET of the instance struct), and makes sr_props_set and
 * sr_props_get the class's set_property and get_property. */
void sr_props_install (GObjectClass * oc, guint prop_id, gsize offset,
    GParamSpec * pspec);

/* Sets every such field of object to its property's default: call from
 * instance_init, so that the defaults are stated once, in the param specs. */
void sr_props_reset (GObject * object);

void sr_props_set (GObject * object, guint prop_id, const GValue * value,
    GParamSpec * pspec);
void sr_props_get (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec);

G_END_DECLS
#endif
