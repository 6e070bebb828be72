/* eval/bvh.h: nearest point on a triangle mesh through a bounding-volume
 * hierarchy.
 *
 * The hierarchy is a binary tree of axis-aligned boxes over the triangles,
 * split at the median centroid along the longest axis of the centroids'
 * bounds, with at most 4 triangles a leaf. A query walks the tree nearest
 * box first and skips every box farther than the best distance found so
 * far, so a query costs about O(log n) instead of the O(n) of testing every
 * triangle. */
#ifndef SR_BVH_H
#define SR_BVH_H

#include <stddef.h>
#include <stdint.h>

#include "common/status.h"
#include "io/mesh.h"

typedef struct SrBvhNode SrBvhNode;

typedef struct {
  size_t n_triangles;
  double *tv;            /* 9 doubles a triangle, in tree order */
  uint32_t *tri_id;      /* original triangle index of each tree slot */
  SrBvhNode *nodes;
  size_t n_nodes;
} SrBvh;

/* Exact closest point q on triangle (a, b, c) to p; returns the squared
 * distance. Degenerate triangles (zero area) are handled as segments. */
double sr_closest_point_triangle (const double p[3], const double a[3],
    const double b[3], const double c[3], double q[3]);

/* Builds the tree over m's triangles (copied; m may change afterwards).
 * Returns SR_OK, SR_ERR_ARG for a mesh without triangles, or
 * SR_ERR_NOMEM (err, when not NULL, says which). */
SrStatus sr_bvh_build (SrBvh * b, const SrMesh * m, SrError * err);

/* Nearest point of the mesh to p: returns the squared distance and, when
 * not NULL, the point q and the original index of its triangle. */
double sr_bvh_closest (const SrBvh * b, const double p[3], double q[3],
    size_t * tri);

void sr_bvh_clear (SrBvh * b);

#endif
