/* preref.h: independent reference evaluations of the pre-processing
 * formulas, written for the tests from the paper's equations (never from
 * the code under test): BT.601 luma, eq. (1), the double sums of eqs.
 * (2)-(6) over the circular window, the 3x3 Sobel stencil sums.
 * Border handling is written out as the mirror walk of reflect-101. */
#ifndef SR_PREREF_H
#define SR_PREREF_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The real photograph the tests use (shipped by Debian's opencv-doc,
 * installed by tools/ci/install-deps.sh); SR_PRE_PHOTO overrides it. */
#define REF_PHOTO_DEFAULT "/usr/share/doc/opencv-doc/examples/data/baboon.jpg"

static inline const char *
ref_photo_path (void)
{
  const char *p = getenv ("SR_PRE_PHOTO");
  return p && *p ? p : REF_PHOTO_DEFAULT;
}

/* Reflect-101 by walking: bounce off either edge until inside. Kept apart
 * from sr_reflect101 (common/grid.h) on purpose: the reference must not
 * share code with what it checks. */
static inline int
ref_mirror (int i, int n)
{
  if (n == 1)
    return 0;
  while (i < 0 || i >= n) {
    if (i < 0)
      i = -i;                   /* -1 -> 1, -2 -> 2: edge not repeated */
    if (i >= n)
      i = 2 * (n - 1) - i;      /* n -> n-2 */
  }
  return i;
}

static inline double
ref_luma (double r, double g, double b)
{
  return 0.299 * r + 0.587 * g + 0.114 * b;
}

/* Eq. (1) in double, in place; constant -> zeros. */
static inline void
ref_stretch (double *g, size_t n)
{
  double c = g[0], d = g[0];
  for (size_t i = 1; i < n; i++) {
    c = g[i] < c ? g[i] : c;
    d = g[i] > d ? g[i] : d;
  }
  for (size_t i = 0; i < n; i++)
    g[i] = d > c ? (g[i] - c) / (d - c) : 0.0;
}

/* Eqs. (2)-(6): the bilateral value at every pixel by the direct double
 * sums over q with dx^2 + dy^2 <= r^2. Non-finite neighbours are skipped;
 * a non-finite centre gives NaN (the documented rule). */
static inline void
ref_bilateral (const double *in, double *out, int w, int h, int r,
    double ss, double sr)
{
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      double ip = in[y * w + x], num = 0, wp = 0;
      if (!isfinite (ip)) {
        out[y * w + x] = NAN;
        continue;
      }
      for (int dy = -r; dy <= r; dy++)
        for (int dx = -r; dx <= r; dx++) {
          double iq, gs, gr;
          if (dx * dx + dy * dy > r * r)
            continue;
          iq = in[ref_mirror (y + dy, h) * w + ref_mirror (x + dx, w)];
          if (!isfinite (iq))
            continue;
          gs = exp (-(double) (dx * dx + dy * dy) / (2 * ss * ss));
          gr = exp (-(ip - iq) * (ip - iq) / (2 * sr * sr));
          num += gs * gr * iq;
          wp += gs * gr;
        }
      out[y * w + x] = num / wp;
    }
}

/* 3x3 Sobel by the full stencil sum (all nine taps, reflect-101). */
static inline void
ref_sobel (const double *in, double *gx, double *gy, int w, int h,
    double scale)
{
  static const int kx[3][3] = { {-1, 0, 1}, {-2, 0, 2}, {-1, 0, 1} };
  static const int ky[3][3] = { {-1, -2, -1}, {0, 0, 0}, {1, 2, 1} };
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      double sx = 0, sy = 0;
      for (int j = -1; j <= 1; j++)
        for (int i = -1; i <= 1; i++) {
          double v = in[ref_mirror (y + j, h) * w + ref_mirror (x + i, w)];
          if (kx[j + 1][i + 1])
            sx += kx[j + 1][i + 1] * v;
          if (ky[j + 1][i + 1])
            sy += ky[j + 1][i + 1] * v;
        }
      gx[y * w + x] = scale * sx;
      gy[y * w + x] = scale * sy;
    }
}

static inline double
ref_max_diff_fd (const float *a, const double *b, size_t n)
{
  double m = 0;
  for (size_t i = 0; i < n; i++) {
    int na = isnan (a[i]), nb = isnan (b[i]);
    if (na && nb)
      continue;
    if (na || nb)
      return INFINITY;
    if (fabs (a[i] - b[i]) > m)
      m = fabs (a[i] - b[i]);
  }
  return m;
}

#endif
