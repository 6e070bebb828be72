/* haptics/triple_buffer.h: hands the newest surface from the streaming thread to
 * the servo thread without either waiting for the other.
 *
 * Three preallocated slots (z and R planes of one size): the writer fills
 * its back slot and swaps it with the middle one; the reader swaps the
 * middle one with its front slot when it is marked new. One atomic
 * exchange each side, no lock, no allocation after creation. Exactly one
 * writer thread and one reader thread.
 */
#ifndef SR_TRIPLE_BUFFER_H
#define SR_TRIPLE_BUFFER_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "haptics/render.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int width, height;
  float *store;                 /* 3 slots x (z, R) x W x H */
  SrHapticSurface view[3];
  atomic_uint middle;           /* slot index, | SR_TB_NEW when unread */
  unsigned back;                /* writer's slot */
  unsigned front;               /* reader's slot */
  bool reader_has;              /* front holds a published surface */
  uint64_t published;           /* writer side count */
  int64_t stamp[3];             /* per slot: the caller's time stamp */
  uint64_t serial[3];           /* per slot: publish count when filled */
} SrSurfaceExchange;

/* NULL when out of memory. */
SrSurfaceExchange *sr_surface_exchange_new (int width, int height);
void sr_surface_exchange_free (SrSurfaceExchange * ex);

/* Writer: the planes to fill (W x H floats each), then publish. */
float *sr_surface_exchange_back_z (SrSurfaceExchange * ex);
float *sr_surface_exchange_back_R (SrSurfaceExchange * ex);
void sr_surface_exchange_publish (SrSurfaceExchange * ex);
/* The same, with a time stamp that travels with the slot (e.g. the
 * frame's capture time). */
void sr_surface_exchange_publish_stamped (SrSurfaceExchange * ex,
    int64_t stamp);

/* Reader: the newest published surface (valid until the next acquire), or
 * NULL before the first publish. */
const SrHapticSurface *sr_surface_exchange_acquire (SrSurfaceExchange * ex);
/* Reader: the stamp and serial (1, 2, ... in publish order) of the surface
 * the last acquire returned; 0 and 0 before the first. */
void sr_surface_exchange_front_info (const SrSurfaceExchange * ex,
    int64_t * stamp, uint64_t * serial);

#ifdef __cplusplus
}
#endif
#endif
