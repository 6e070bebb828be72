/* eval/bvh.c: bounding-volume hierarchy over triangles (see bvh.h). */
#include "eval/bvh.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct SrBvhNode {
  double lo[3], hi[3];
  uint32_t first;      /* leaf: first tree slot; inner: left child */
  uint32_t count;      /* leaf: triangle count (> 0); inner: 0 */
  uint32_t right;      /* inner: right child */
};

#define LEAF_SIZE 4
#define STACK_DEPTH 128

static inline double
dot3 (const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double
dist2 (const double *a, const double *b)
{
  double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return d0 * d0 + d1 * d1 + d2 * d2;
}

static double
closest_on_segment (const double p[3], const double a[3], const double b[3],
    double q[3])
{
  double ab[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  double ap[3] = { p[0] - a[0], p[1] - a[1], p[2] - a[2] };
  double l2 = dot3 (ab, ab), t = 0;
  int i;
  if (l2 > 0) {
    t = dot3 (ap, ab) / l2;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
  }
  for (i = 0; i < 3; i++)
    q[i] = a[i] + t * ab[i];
  return dist2 (p, q);
}

/* Region by region: the closest point is a vertex, a point on an edge or
 * the projection into the face, decided from the signs of the dot products
 * of p - vertex with the edge vectors (the Voronoi regions of the
 * triangle's features). */
double
sr_closest_point_triangle (const double p[3], const double a[3],
    const double b[3], const double c[3], double q[3])
{
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  double d1, d2, d3, d4, d5, d6, va, vb, vc, denom, v, w;
  int i;

  for (i = 0; i < 3; i++) {
    ab[i] = b[i] - a[i];
    ac[i] = c[i] - a[i];
    ap[i] = p[i] - a[i];
    bp[i] = p[i] - b[i];
    cp[i] = p[i] - c[i];
  }
  d1 = dot3 (ab, ap);
  d2 = dot3 (ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    memcpy (q, a, 3 * sizeof (double));
    return dist2 (p, q);
  }
  d3 = dot3 (ab, bp);
  d4 = dot3 (ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    memcpy (q, b, 3 * sizeof (double));
    return dist2 (p, q);
  }
  vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) {
    v = d1 / (d1 - d3);
    for (i = 0; i < 3; i++)
      q[i] = a[i] + v * ab[i];
    return dist2 (p, q);
  }
  d5 = dot3 (ab, cp);
  d6 = dot3 (ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    memcpy (q, c, 3 * sizeof (double));
    return dist2 (p, q);
  }
  vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) {
    w = d2 / (d2 - d6);
    for (i = 0; i < 3; i++)
      q[i] = a[i] + w * ac[i];
    return dist2 (p, q);
  }
  va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0) {
    w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (i = 0; i < 3; i++)
      q[i] = b[i] + w * (c[i] - b[i]);
    return dist2 (p, q);
  }
  denom = va + vb + vc;
  if (denom > 0 && isfinite (denom)) {
    v = vb / denom;
    w = vc / denom;
    for (i = 0; i < 3; i++)
      q[i] = a[i] + v * ab[i] + w * ac[i];
    return dist2 (p, q);
  }
  /* zero-area triangle: the nearest of its three edges */
  {
    double t[3], best;
    best = closest_on_segment (p, a, b, q);
    if (closest_on_segment (p, b, c, t) < best) {
      best = dist2 (p, t);
      memcpy (q, t, sizeof (t));
    }
    if (closest_on_segment (p, c, a, t) < best) {
      best = dist2 (p, t);
      memcpy (q, t, sizeof (t));
    }
    return best;
  }
}

typedef struct {
  const SrMesh *m;
  double *cen;          /* 3 per triangle */
  uint32_t *idx;
  SrBvhNode *nodes;
  size_t n_nodes;
} Builder;

static void
tri_bounds (const SrMesh * m, uint32_t t, double lo[3], double hi[3])
{
  int k, d;
  for (d = 0; d < 3; d++) {
    lo[d] = DBL_MAX;
    hi[d] = -DBL_MAX;
  }
  for (k = 0; k < 3; k++) {
    const double *v = m->v + 3 * (size_t) m->tri[3 * (size_t) t + k];
    for (d = 0; d < 3; d++) {
      if (v[d] < lo[d])
        lo[d] = v[d];
      if (v[d] > hi[d])
        hi[d] = v[d];
    }
  }
}

/* Partially orders idx[lo..hi) so the element at k has the k-th smallest
 * centroid coordinate along axis (quickselect). */
static void
select_kth (Builder * bd, uint32_t * idx, size_t n, size_t k, int axis)
{
  size_t lo = 0, hi = n;
  while (hi - lo > 1) {
    double pivot = bd->cen[3 * (size_t) idx[lo + (hi - lo) / 2] + axis];
    size_t i = lo, j = hi - 1;
    while (i <= j) {
      while (bd->cen[3 * (size_t) idx[i] + axis] < pivot)
        i++;
      while (bd->cen[3 * (size_t) idx[j] + axis] > pivot)
        j--;
      if (i <= j) {
        uint32_t t = idx[i];
        idx[i] = idx[j];
        idx[j] = t;
        i++;
        if (j == 0)
          break;
        j--;
      }
    }
    /* now [lo, j] <= pivot <= [i, hi) */
    if (k <= j)
      hi = j + 1;
    else if (k >= i)
      lo = i;
    else
      return;
  }
}

static uint32_t
build_node (Builder * bd, size_t first, size_t count)
{
  uint32_t self = (uint32_t) bd->n_nodes++;
  SrBvhNode *nd = &bd->nodes[self];
  double clo[3] = { DBL_MAX, DBL_MAX, DBL_MAX };
  double chi[3] = { -DBL_MAX, -DBL_MAX, -DBL_MAX };
  size_t i;
  int d, axis = 0;

  for (d = 0; d < 3; d++) {
    nd->lo[d] = DBL_MAX;
    nd->hi[d] = -DBL_MAX;
  }
  for (i = first; i < first + count; i++) {
    double lo[3], hi[3];
    const double *c = bd->cen + 3 * (size_t) bd->idx[i];
    tri_bounds (bd->m, bd->idx[i], lo, hi);
    for (d = 0; d < 3; d++) {
      if (lo[d] < nd->lo[d])
        nd->lo[d] = lo[d];
      if (hi[d] > nd->hi[d])
        nd->hi[d] = hi[d];
      if (c[d] < clo[d])
        clo[d] = c[d];
      if (c[d] > chi[d])
        chi[d] = c[d];
    }
  }
  if (count <= LEAF_SIZE) {
    nd->first = (uint32_t) first;
    nd->count = (uint32_t) count;
    return self;
  }
  for (d = 1; d < 3; d++)
    if (chi[d] - clo[d] > chi[axis] - clo[axis])
      axis = d;
  select_kth (bd, bd->idx + first, count, count / 2, axis);
  {
    uint32_t left, right;
    nd->count = 0;
    left = build_node (bd, first, count / 2);
    right = build_node (bd, first + count / 2, count - count / 2);
    bd->nodes[self].first = left;
    bd->nodes[self].right = right;
  }
  return self;
}

SrStatus
sr_bvh_build (SrBvh * b, const SrMesh * m, SrError * err)
{
  Builder bd;
  size_t n = m->n_triangles, i;
  int k;

  memset (b, 0, sizeof (*b));
  if (n == 0)
    return sr_error_set (err, SR_ERR_ARG, "the mesh has no triangles");
  if (n > UINT32_MAX / 2)
    return sr_error_set (err, SR_ERR_ARG, "too many triangles (%zu)", n);
  memset (&bd, 0, sizeof (bd));
  bd.m = m;
  bd.cen = malloc (n * 3 * sizeof (double));
  bd.idx = malloc (n * sizeof (uint32_t));
  bd.nodes = malloc (2 * n * sizeof (SrBvhNode));
  b->tv = malloc (n * 9 * sizeof (double));
  if (!bd.cen || !bd.idx || !bd.nodes || !b->tv) {
    free (bd.cen);
    free (bd.idx);
    free (bd.nodes);
    free (b->tv);
    b->tv = NULL;
    return sr_error_set (err, SR_ERR_NOMEM,
        "out of memory for the search tree of %zu triangles", n);
  }
  for (i = 0; i < n; i++) {
    int d;
    bd.idx[i] = (uint32_t) i;
    for (d = 0; d < 3; d++) {
      double s = 0;
      for (k = 0; k < 3; k++)
        s += m->v[3 * (size_t) m->tri[3 * i + k] + d];
      bd.cen[3 * i + d] = s / 3;
    }
  }
  build_node (&bd, 0, n);
  for (i = 0; i < n; i++)
    for (k = 0; k < 3; k++)
      memcpy (b->tv + 9 * i + 3 * k,
          m->v + 3 * (size_t) m->tri[3 * (size_t) bd.idx[i] + k],
          3 * sizeof (double));
  free (bd.cen);
  b->tri_id = bd.idx;
  b->nodes = bd.nodes;
  b->n_nodes = bd.n_nodes;
  b->n_triangles = n;
  return SR_OK;
}

static inline double
box_dist2 (const SrBvhNode * nd, const double p[3])
{
  double s = 0;
  int d;
  for (d = 0; d < 3; d++) {
    double e = 0;
    if (p[d] < nd->lo[d])
      e = nd->lo[d] - p[d];
    else if (p[d] > nd->hi[d])
      e = p[d] - nd->hi[d];
    s += e * e;
  }
  return s;
}

double
sr_bvh_closest (const SrBvh * b, const double p[3], double q[3], size_t * tri)
{
  uint32_t stack[STACK_DEPTH];
  int sp = 0;
  double best = INFINITY, bq[3] = { 0, 0, 0 }, t[3];
  size_t bt = 0;

  if (!b->nodes)
    return INFINITY;
  stack[sp++] = 0;
  while (sp > 0) {
    const SrBvhNode *nd = &b->nodes[stack[--sp]];
    if (box_dist2 (nd, p) >= best)
      continue;
    if (nd->count > 0) {
      uint32_t i;
      for (i = nd->first; i < nd->first + nd->count; i++) {
        const double *tv = b->tv + 9 * (size_t) i;
        double d2 = sr_closest_point_triangle (p, tv, tv + 3, tv + 6, t);
        if (d2 < best) {
          best = d2;
          memcpy (bq, t, sizeof (t));
          bt = i;
        }
      }
    } else {
      uint32_t l = nd->first, r = nd->right;
      double dl = box_dist2 (&b->nodes[l], p), dr = box_dist2 (&b->nodes[r], p);
      if (sp + 2 > STACK_DEPTH)
        continue;               /* cannot happen: median splits are balanced */
      /* push the farther child first so the nearer one is searched first */
      if (dl <= dr) {
        if (dr < best)
          stack[sp++] = r;
        if (dl < best)
          stack[sp++] = l;
      } else {
        if (dl < best)
          stack[sp++] = l;
        if (dr < best)
          stack[sp++] = r;
      }
    }
  }
  if (q)
    memcpy (q, bq, sizeof (bq));
  if (tri)
    *tri = b->tri_id ? b->tri_id[bt] : bt;
  return best;
}

void
sr_bvh_clear (SrBvh * b)
{
  free (b->tv);
  free (b->tri_id);
  free (b->nodes);
  memset (b, 0, sizeof (*b));
}
