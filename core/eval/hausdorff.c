/* eval/hausdorff.c: see hausdorff.h. */
#include "eval/hausdorff.h"

#include <math.h>
#include <string.h>


void
sr_hausdorff_one_sided (const SrMesh * a, const SrBvh * b_tree,
    SrDistanceStats * out)
{
  double sum = 0, sum2 = 0, mx = 0, mn = INFINITY;
  size_t i;

  memset (out, 0, sizeof (*out));
  for (i = 0; i < a->n_vertices; i++) {
    double d2 = sr_bvh_closest (b_tree, a->v + 3 * i, NULL, NULL);
    double d = sqrt (d2);
    sum += d;
    sum2 += d2;
    if (d > mx)
      mx = d;
    if (d < mn)
      mn = d;
  }
  out->n = a->n_vertices;
  if (out->n > 0) {
    out->max = mx;
    out->min = mn;
    out->mean = sum / (double) out->n;
    out->rms = sqrt (sum2 / (double) out->n);
  }
}

SrStatus
sr_hausdorff (const SrMesh * a, const SrMesh * b,
    SrDistanceStats * a_to_b, SrDistanceStats * b_to_a, SrError * err)
{
  SrBvh tree;
  SrStatus rc;

  if (b->n_triangles == 0)
    return sr_error_set (err, SR_ERR_ARG, "mesh B has no triangles "
        "to measure distances to");
  if (a->n_triangles == 0)
    return sr_error_set (err, SR_ERR_ARG, "mesh A has no triangles "
        "to measure distances to");
  rc = sr_bvh_build (&tree, b, err);
  if (rc != SR_OK)
    return rc;
  sr_hausdorff_one_sided (a, &tree, a_to_b);
  sr_bvh_clear (&tree);
  rc = sr_bvh_build (&tree, a, err);
  if (rc != SR_OK)
    return rc;
  sr_hausdorff_one_sided (b, &tree, b_to_a);
  sr_bvh_clear (&tree);
  return SR_OK;
}
