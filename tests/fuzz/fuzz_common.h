/* fuzz_common.h: what every reader's fuzz target checks on success. A
 * violated invariant aborts, so the fuzzer reports it like a crash. */
#ifndef SR_FUZZ_COMMON_H
#define SR_FUZZ_COMMON_H

#include <math.h>
#include <stdlib.h>

#include "io/mesh.h"

int LLVMFuzzerTestOneInput (const uint8_t * data, size_t size);

static inline void
fuzz_check_mesh (const SrMesh * m)
{
  size_t i;
  for (i = 0; i < 3 * m->n_triangles; i++)
    if (m->tri[i] < 0 || (size_t) m->tri[i] >= m->n_vertices)
      abort ();
  for (i = 0; i < 3 * m->n_vertices; i++)
    if (!isfinite (m->v[i]))
      abort ();
}

/* The grid recogniser skincompare runs on every mesh it reads. */
static inline void
fuzz_grid (const SrMesh * m)
{
  float *z;
  int w, h;
  double p;
  int64_t *cell;
  if (sr_mesh_to_grid (m, &z, &w, &h, &p, &cell) == 0) {
    size_t i;
    if (w < 2 || h < 2 || !(p > 0))
      abort ();
    for (i = 0; i < m->n_vertices; i++)
      if (cell[i] < 0 || cell[i] >= (int64_t) w * h ||
          z[cell[i]] != (float) m->v[3 * i + 2])
        abort ();
    free (z);
    free (cell);
  }
}

#endif
