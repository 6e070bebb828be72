/* skinprops.c: see skinprops.h. The field's offset rides on the param
 * spec as qdata (never 0: offset 0 is the parent instance). */
#include "skinprops.h"

G_DEFINE_QUARK (sr-props-field-offset, sr_props_offset);

void
sr_props_install (GObjectClass * oc, guint prop_id, gsize offset,
    GParamSpec * pspec)
{
  g_param_spec_set_qdata (pspec, sr_props_offset_quark (),
      GSIZE_TO_POINTER (offset));
  oc->set_property = sr_props_set;
  oc->get_property = sr_props_get;
  g_object_class_install_property (oc, prop_id, pspec);
}

/* value -> field, for a field of fundamental type t */
static void
put (gpointer f, GType t, const GValue * value)
{
  if (t == G_TYPE_DOUBLE)
    *(gdouble *) f = g_value_get_double (value);
  else if (t == G_TYPE_INT)
    *(gint *) f = g_value_get_int (value);
  else if (t == G_TYPE_BOOLEAN)
    *(gboolean *) f = g_value_get_boolean (value);
  else
    *(gint *) f = g_value_get_enum (value);
}

/* field -> value */
static void
take (gconstpointer f, GType t, GValue * value)
{
  if (t == G_TYPE_DOUBLE)
    g_value_set_double (value, *(const gdouble *) f);
  else if (t == G_TYPE_INT)
    g_value_set_int (value, *(const gint *) f);
  else if (t == G_TYPE_BOOLEAN)
    g_value_set_boolean (value, *(const gboolean *) f);
  else
    g_value_set_enum (value, *(const gint *) f);
}

/* The offset of the field of pspec, or 0 when pspec was not installed by
 * sr_props_install or holds a type it does not keep; *t its fundamental
 * type. */
static gsize
field_offset (GParamSpec * pspec, GType * t)
{
  gsize offset = GPOINTER_TO_SIZE (g_param_spec_get_qdata (pspec,
          sr_props_offset_quark ()));
  *t = G_TYPE_FUNDAMENTAL (G_PARAM_SPEC_VALUE_TYPE (pspec));
  if (*t != G_TYPE_DOUBLE && *t != G_TYPE_INT && *t != G_TYPE_BOOLEAN &&
      *t != G_TYPE_ENUM)
    return 0;
  return offset;
}

/* Copies between value and the field of pspec under the object lock; the
 * warning for a pspec it does not keep. */
static void
transfer (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec, gboolean to_field)
{
  GType t;
  gsize offset = field_offset (pspec, &t);
  guint8 *f = (guint8 *) object + offset;

  if (offset == 0) {
    G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
    return;
  }
  GST_OBJECT_LOCK (object);
  if (to_field)
    put (f, t, value);
  else
    take (f, t, value);
  GST_OBJECT_UNLOCK (object);
}

void
sr_props_set (GObject * object, guint prop_id, const GValue * value,
    GParamSpec * pspec)
{
  transfer (object, prop_id, (GValue *) value, pspec, TRUE);
}

void
sr_props_get (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  transfer (object, prop_id, value, pspec, FALSE);
}

void
sr_props_reset (GObject * object)
{
  guint n;
  GParamSpec **specs =
      g_object_class_list_properties (G_OBJECT_GET_CLASS (object), &n);
  for (guint i = 0; i < n; i++) {
    GType t;
    gsize offset = field_offset (specs[i], &t);
    GValue v = G_VALUE_INIT;
    if (offset == 0)
      continue;
    g_value_init (&v, G_PARAM_SPEC_VALUE_TYPE (specs[i]));
    g_param_value_set_default (specs[i], &v);
    put ((guint8 *) object + offset, t, &v);
    g_value_unset (&v);
  }
  g_free (specs);
}
