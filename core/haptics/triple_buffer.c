/* haptics/triple_buffer.c: see triple_buffer.h. */
#include "haptics/triple_buffer.h"

#include <stdint.h>
#include <stdlib.h>

#define SR_TB_NEW 4u
#define SR_TB_SLOT 3u

SrSurfaceExchange *
sr_surface_exchange_new (int width, int height)
{
  SrSurfaceExchange *ex;
  size_t n;
  if (width < 1 || height < 1)
    return NULL;
  n = (size_t) width * (size_t) height;
  ex = calloc (1, sizeof *ex);
  if (!ex)
    return NULL;
  ex->store = calloc (6 * n, sizeof (float));
  if (!ex->store) {
    free (ex);
    return NULL;
  }
  ex->width = width;
  ex->height = height;
  for (int s = 0; s < 3; s++) {
    ex->view[s].width = width;
    ex->view[s].height = height;
    ex->view[s].z = ex->store + (size_t) (2 * s) * n;
    ex->view[s].R = ex->store + (size_t) (2 * s + 1) * n;
  }
  ex->back = 0;
  atomic_init (&ex->middle, 1u);
  ex->front = 2;
  ex->reader_has = false;
  return ex;
}

void
sr_surface_exchange_free (SrSurfaceExchange * ex)
{
  if (!ex)
    return;
  free (ex->store);
  free (ex);
}

float *
sr_surface_exchange_back_z (SrSurfaceExchange * ex)
{
  return (float *) ex->view[ex->back].z;
}

float *
sr_surface_exchange_back_R (SrSurfaceExchange * ex)
{
  return (float *) ex->view[ex->back].R;
}

void
sr_surface_exchange_publish (SrSurfaceExchange * ex)
{
  sr_surface_exchange_publish_stamped (ex, 0);
}

void
sr_surface_exchange_publish_stamped (SrSurfaceExchange * ex, int64_t stamp)
{
  ex->stamp[ex->back] = stamp;
  ex->serial[ex->back] = ex->published + 1;
  /* release: the slot's contents are visible before the index */
  unsigned old = atomic_exchange_explicit (&ex->middle, ex->back | SR_TB_NEW,
      memory_order_acq_rel);
  ex->back = old & SR_TB_SLOT;
  ex->published++;
}

const SrHapticSurface *
sr_surface_exchange_acquire (SrSurfaceExchange * ex)
{
  if (atomic_load_explicit (&ex->middle, memory_order_acquire) & SR_TB_NEW) {
    unsigned old = atomic_exchange_explicit (&ex->middle, ex->front,
        memory_order_acq_rel);
    ex->front = old & SR_TB_SLOT;
    ex->reader_has = true;
  }
  return ex->reader_has ? &ex->view[ex->front] : NULL;
}

void
sr_surface_exchange_front_info (const SrSurfaceExchange * ex, int64_t * stamp,
    uint64_t * serial)
{
  *stamp = ex->reader_has ? ex->stamp[ex->front] : 0;
  *serial = ex->reader_has ? ex->serial[ex->front] : 0;
}
