/* eval/hausdorff.h: vertex-to-surface distances between two meshes, as MeshLab's
 * "Hausdorff Distance" filter reports them with vertex sampling.
 *
 * For every vertex of the sampled mesh A, d = the exact distance to the
 * nearest point of the target mesh B's triangles (sr_bvh_closest). Over the
 * n vertices of A: max d, mean d = sum d / n, rms = sqrt(sum d^2 / n), and
 * min d. Every vertex of A counts (MeshLab drops samples beyond its
 * MaxDist parameter; set it to the bounding-box diagonal to compare). */
#ifndef SR_HAUSDORFF_H
#define SR_HAUSDORFF_H

#include <stddef.h>

#include "eval/bvh.h"
#include "io/mesh.h"

typedef struct {
  double max, mean, rms, min;
  size_t n;                    /* vertices sampled */
} SrDistanceStats;

/* A's vertices against the tree of B's triangles. */
void sr_hausdorff_one_sided (const SrMesh * a, const SrBvh * b_tree,
    SrDistanceStats * out);

/* Both directions. B needs triangles for a_to_b, A for b_to_a; SR_OK,
 * SR_ERR_ARG (a mesh without triangles) or SR_ERR_NOMEM. */
SrStatus sr_hausdorff (const SrMesh * a, const SrMesh * b,
    SrDistanceStats * a_to_b, SrDistanceStats * b_to_a, SrError * err);

#endif
