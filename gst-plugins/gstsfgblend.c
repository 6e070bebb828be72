/* gstsfgblend.c: sfgblend element, gradient -> height. The solvers are
 * core/sfg/dgp.c (method dgp) and core/sfg/frankot_chellappa.c, core/sfg/poisson_dct.c (the baselines);
 * this file is properties, plan lifetime and glue.
 *
 * Plans depend on the frame size only. They are made in setup() for the
 * current method (and lazily for another method chosen while PLAYING),
 * kept for the size, and dropped on renegotiation and stop. Only the
 * streaming thread touches them. */
#include "gstsfgblend.h"
#include "skinelements.h"
#include "sfg/dgp.h"
#include "sfg/baselines.h"

GST_DEBUG_CATEGORY_STATIC (sr_sfg_blend_debug);
#define GST_CAT_DEFAULT sr_sfg_blend_debug

#define DEFAULT_METHOD SR_SFG_METHOD_DGP
#define DEFAULT_HEIGHT_SCALE 1.0

enum {
  PROP_0,
  PROP_METHOD,
  PROP_HEIGHT_SCALE
};

struct _SrSfgBlend {
  SrFieldFilter parent;
  /* properties, under the object lock */
  SrSfgMethod method;
  gdouble height_scale;
  /* per size, streaming thread only */
  gint width, height;
  SrDgpPlan *dgp;
  SrFcPlan *fc;
  SrPoissonPlan *poisson;
};

G_DEFINE_TYPE (SrSfgBlend, sr_sfg_blend, SR_TYPE_FIELD_FILTER);
GST_ELEMENT_REGISTER_DEFINE (sfgblend, "sfgblend", GST_RANK_NONE,
    SR_TYPE_SFG_BLEND);

GType
sr_sfg_method_get_type (void)
{
  static gsize id = 0;
  static const GEnumValue values[] = {
    {SR_SFG_METHOD_DGP, "Discrete geometry processing (Xie et al. 2014): "
          "the exact minimiser of eq. (16), holes allowed", "dgp"},
    {SR_SFG_METHOD_FC, "Frankot-Chellappa: Fourier least squares, periodic "
          "borders (baseline A1)", "fc"},
    {SR_SFG_METHOD_POISSON, "Poisson equation with Neumann borders, solved "
          "by the DCT (baseline A2)", "poisson"},
    {0, NULL, NULL}
  };
  if (g_once_init_enter (&id)) {
    GType t = g_enum_register_static ("SrSfgMethod", values);
    g_once_init_leave (&id, t);
  }
  return (GType) id;
}

static void
free_plans (SrSfgBlend * self)
{
  g_clear_pointer (&self->dgp, sr_dgp_plan_free);
  g_clear_pointer (&self->fc, sr_fc_plan_free);
  g_clear_pointer (&self->poisson, sr_poisson_plan_free);
}

static const gchar *const method_names[] = { "dgp", "fc", "poisson" };

/* Makes the plan of `method` for the current size if it is missing. */
static gboolean
ensure_plan (SrSfgBlend * self, SrSfgMethod method)
{
  gchar err[256] = "";
  gint w = self->width, h = self->height;
  gboolean ok = TRUE;

  switch (method) {
    case SR_SFG_METHOD_DGP:
      if (!self->dgp)
        ok = (self->dgp = sr_dgp_plan_new (w, h, 0, 1, err, sizeof err)) != NULL;
      break;
    case SR_SFG_METHOD_FC:
      if (!self->fc)
        ok = (self->fc = sr_fc_plan_new (w, h, 0, 1, err, sizeof err)) != NULL;
      break;
    case SR_SFG_METHOD_POISSON:
      if (!self->poisson)
        ok = (self->poisson = sr_poisson_plan_new (w, h, 0, 1, err,
                sizeof err)) != NULL;
      break;
  }
  if (!ok) {
    GST_ELEMENT_ERROR (self, RESOURCE, FAILED,
        ("Cannot prepare the %s surface solver for a %dx%d gradient field: "
            "%s", method_names[method], w, h, err), (NULL));
  }
  return ok;
}

static gboolean
sr_sfg_blend_setup (SrFieldFilter * filter, const SrFieldInfo * in,
    const SrFieldInfo * out)
{
  SrSfgBlend *self = SR_SFG_BLEND (filter);
  SrSfgMethod method;

  GST_OBJECT_LOCK (self);
  method = self->method;
  GST_OBJECT_UNLOCK (self);

  if (in->width != self->width || in->height != self->height) {
    free_plans (self);
    self->width = in->width;
    self->height = in->height;
  }
  return ensure_plan (self, method);
}

static GstFlowReturn
sr_sfg_blend_process (SrFieldFilter * filter, const gfloat * in,
    gfloat * out, GstBuffer * inbuf, GstBuffer * outbuf)
{
  SrSfgBlend *self = SR_SFG_BLEND (filter);
  gsize n = (gsize) self->width * self->height;
  SrSfgMethod method;
  gdouble scale;

  GST_OBJECT_LOCK (self);
  method = self->method;
  scale = self->height_scale;
  GST_OBJECT_UNLOCK (self);

  /* a method chosen while PLAYING gets its plan here, once per size */
  if (!ensure_plan (self, method))
    return GST_FLOW_ERROR;

  switch (method) {
    case SR_SFG_METHOD_DGP:{
      SrDgpStats st;
      if (sr_dgp_solve (self->dgp, in, in + n, scale, out) != 0) {
        GST_ELEMENT_ERROR (self, CORE, FAILED,
            ("Surface from gradients failed on a %dx%d field: %s",
                self->width, self->height, sr_dgp_plan_error (self->dgp)),
            (NULL));
        return GST_FLOW_ERROR;
      }
      sr_dgp_plan_get_stats (self->dgp, &st);
      GST_LOG_OBJECT (self, "%s path, %d missing facets, %d parts, "
          "%d isolated vertices, refactorised %d, %d updown columns, "
          "residual %.3g", st.masked ? "CHOLMOD" : "DCT", st.missing,
          st.components, st.isolated, st.refactorised, st.updown_columns,
          st.residual);
      break;
    }
    case SR_SFG_METHOD_FC:
      sr_fc_solve (self->fc, in, in + n, scale, out);
      break;
    case SR_SFG_METHOD_POISSON:
      sr_poisson_solve (self->poisson, in, in + n, scale, out);
      break;
  }
  return GST_FLOW_OK;
}

static gboolean
sr_sfg_blend_stop (GstBaseTransform * trans)
{
  SrSfgBlend *self = SR_SFG_BLEND (trans);
  free_plans (self);
  self->width = self->height = 0;
  return GST_BASE_TRANSFORM_CLASS (sr_sfg_blend_parent_class)->stop (trans);
}

static void
sr_sfg_blend_finalize (GObject * object)
{
  free_plans (SR_SFG_BLEND (object));
  G_OBJECT_CLASS (sr_sfg_blend_parent_class)->finalize (object);
}

static void
sr_sfg_blend_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  SrSfgBlend *self = SR_SFG_BLEND (object);
  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_METHOD:
      self->method = g_value_get_enum (value);
      break;
    case PROP_HEIGHT_SCALE:
      self->height_scale = g_value_get_double (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
sr_sfg_blend_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  SrSfgBlend *self = SR_SFG_BLEND (object);
  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_METHOD:
      g_value_set_enum (value, self->method);
      break;
    case PROP_HEIGHT_SCALE:
      g_value_set_double (value, self->height_scale);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

static void
sr_sfg_blend_class_init (SrSfgBlendClass * klass)
{
  GObjectClass *oc = G_OBJECT_CLASS (klass);
  GstElementClass *ec = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *bt = GST_BASE_TRANSFORM_CLASS (klass);
  SrFieldFilterClass *fc = SR_FIELD_FILTER_CLASS (klass);
  const GParamFlags flags = G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_PLAYING;

  GST_DEBUG_CATEGORY_INIT (sr_sfg_blend_debug, "sfgblend", 0,
      "skinrough surface from gradients");
  oc->set_property = sr_sfg_blend_set_property;
  oc->get_property = sr_sfg_blend_get_property;
  oc->finalize = sr_sfg_blend_finalize;

  g_object_class_install_property (oc, PROP_METHOD,
      g_param_spec_enum ("method", "Method",
          "Integrator: dgp (the exact DGP minimiser of eq. 16, holes "
          "allowed), fc (Frankot-Chellappa) or poisson (DCT Poisson, Neumann "
          "borders). May change while PLAYING; the first frame after a "
          "change prepares the new solver. Default dgp",
          SR_TYPE_SFG_METHOD, DEFAULT_METHOD, flags));
  g_object_class_install_property (oc, PROP_HEIGHT_SCALE,
      g_param_spec_double ("height-scale", "Height scale",
          "Factor on the output heights (heights are in gradient units "
          "times pixels), -1e9 to 1e9. Default 1", -1e9, 1e9,
          DEFAULT_HEIGHT_SCALE, flags));

  sr_field_filter_class_set_kinds (fc, SR_FIELD_GRADIENT, SR_FIELD_HEIGHT, 1);
  fc->setup = sr_sfg_blend_setup;
  fc->process = sr_sfg_blend_process;
  bt->stop = sr_sfg_blend_stop;
  gst_element_class_set_static_metadata (ec, "Surface from gradients",
      "Filter/Analyzer",
      "Height of the facet corners, (W+1)x(H+1), from a W x H gradient field "
      "by discrete geometry processing (local shaping, then the exact global "
      "blending of eq. 16; facets with a NaN or infinite gradient are left "
      "out, each connected part is zero mean, vertices of no facet are NaN) "
      "or by the Frankot-Chellappa or DCT Poisson baselines.", "skinrough");

  gst_type_mark_as_plugin_api (SR_TYPE_SFG_METHOD, 0);
}

static void
sr_sfg_blend_init (SrSfgBlend * self)
{
  self->method = DEFAULT_METHOD;
  self->height_scale = DEFAULT_HEIGHT_SCALE;
}
