/* fieldpool.c: see fieldpool.h. */
#include "fieldpool.h"
#include "skinfield.h"

void
sr_field_pool_add_if_missing (GstQuery * query)
{
  GstCaps *caps = NULL;
  SrFieldInfo fi;
  GstBufferPool *pool;
  GstStructure *config;
  guint size;

  if (gst_query_get_n_allocation_pools (query) > 0)
    return;
  gst_query_parse_allocation (query, &caps, NULL);
  if (!caps || !sr_field_info_from_caps (&fi, caps, NULL))
    return;
  size = (guint) sr_field_info_size (&fi);
  pool = gst_buffer_pool_new ();
  config = gst_buffer_pool_get_config (pool);
  /* No maximum: a downstream queue may hold many frames. */
  gst_buffer_pool_config_set_params (config, caps, size, 2, 0);
  if (gst_buffer_pool_set_config (pool, config))
    gst_query_add_allocation_pool (query, pool, size, 2, 0);
  gst_object_unref (pool);
}

gboolean
sr_field_decide_allocation (GstBaseTransform * trans, GstQuery * query)
{
  GstBaseTransformClass *base = g_type_class_peek (GST_TYPE_BASE_TRANSFORM);
  sr_field_pool_add_if_missing (query);
  return base->decide_allocation (trans, query);
}
