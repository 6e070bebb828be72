/* common/grid.h: index and scan helpers for row-major grids, shared by the
 * stages (pre-processing borders, the non-finite scans before a solve,
 * boxes clipped to the grid). */
#ifndef SR_COMMON_GRID_H
#define SR_COMMON_GRID_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Reflect-101 index into [0, n): ..., 2, 1, | 0, 1, ..., n-1, | n-2, ...
 * repeated as often as needed for indices far outside; n <= 1 gives 0. */
int sr_reflect101 (int i, int n);

/* One step of reflect-101, enough for a 3x3 stencil: -1 -> 1, n -> n-2;
 * n = 1 maps everything onto the pixel itself. */
static inline int
sr_reflect101_1 (int i, int n)
{
  if (n == 1)
    return 0;
  if (i < 0)
    return 1;
  if (i >= n)
    return n - 2;
  return i;
}

/* Clips the box of inclusive corners (x0, y0), (x1, y1) to the w x h grid;
 * nonzero when some of it is left. The corners are 64-bit so that a box
 * given as start plus size cannot overflow. */
static inline int
sr_grid_clip_box (int64_t * x0, int64_t * y0, int64_t * x1, int64_t * y1,
    int w, int h)
{
  if (*x0 < 0)
    *x0 = 0;
  if (*y0 < 0)
    *y0 = 0;
  if (*x1 > w - 1)
    *x1 = w - 1;
  if (*y1 > h - 1)
    *y1 = h - 1;
  return *x0 <= *x1 && *y0 <= *y1;
}

/* Nonzero when some value of the n is NaN or +-Inf. */
int sr_has_nonfinite_f32 (const float *data, size_t n);

#ifdef __cplusplus
}
#endif
#endif
