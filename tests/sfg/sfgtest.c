/* sfgtest.c: see sfgtest.h. */
#include "sfgtest.h"

#include <math.h>
#include <stdlib.h>

int
sfgtest_vertex_parts (int w, int h, const float *gx, const float *gy,
    int *vcomp)
{
  int nf = w * h, nx = w + 1, nc = 0;
  int *fc = malloc (sizeof (int) * nf), *stack = malloc (sizeof (int) * nf);
  unsigned char *ok = malloc (nf);
  for (int f = 0; f < nf; f++) {
    fc[f] = -1;
    ok[f] = isfinite (gx[f]) && isfinite (gy[f]);
  }
  for (int f0 = 0; f0 < nf; f0++) {
    int top = 0;
    if (fc[f0] >= 0 || !ok[f0])
      continue;
    fc[f0] = nc;
    stack[top++] = f0;
    while (top) {
      int f = stack[--top], i = f % w, j = f / w;
      for (int dj = -1; dj <= 1; dj++)
        for (int di = -1; di <= 1; di++) {
          int ii = i + di, jj = j + dj, g = jj * w + ii;
          if (ii >= 0 && jj >= 0 && ii < w && jj < h && fc[g] < 0 && ok[g]) {
            fc[g] = nc;
            stack[top++] = g;
          }
        }
    }
    nc++;
  }
  for (int v = 0; v < nx * (h + 1); v++)
    vcomp[v] = -1;
  for (int f = 0; f < nf; f++)
    if (fc[f] >= 0) {
      int a = (f / w) * nx + f % w;
      vcomp[a] = vcomp[a + 1] = vcomp[a + nx] = vcomp[a + nx + 1] = fc[f];
    }
  free (fc);
  free (stack);
  free (ok);
  return nc;
}
