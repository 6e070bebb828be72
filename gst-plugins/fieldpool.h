/* fieldpool.h: output buffer pool for the elements that produce fields.
 * When downstream offers no pool in the allocation query, adds a plain
 * GstBufferPool of buffers the size of the negotiated field, so frames
 * reuse their memory instead of faulting in fresh pages each time. Call
 * from decide_allocation before chaining up to GstBaseTransform's. */
#ifndef SR_FIELD_POOL_H
#define SR_FIELD_POOL_H

#include <gst/gst.h>

G_BEGIN_DECLS

void sr_field_pool_add_if_missing (GstQuery * query);

G_END_DECLS
#endif
