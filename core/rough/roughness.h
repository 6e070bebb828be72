/* rough/roughness.h: roughness as the cotangent Laplacian of the curvature
 * (eqs. 18-19): R_i = | sum_j w_ij (K_i - K_j) | over the mesh neighbours j,
 * w_ij = (cot a_ij + cot b_ij) / 2 (one term on a border edge or an edge
 * next to a hole). The absolute value is the contract's: the signed sum
 * cancels over the mesh.
 */
#ifndef SR_ROUGHNESS_H
#define SR_ROUGHNESS_H

#include "rough/curvature.h"

#ifdef __cplusplus
extern "C" {
#endif

/* K: W x H doubles from sr_angle_deficit on the same mw; R: W x H doubles
 * out (NaN where K is NaN). Returns SR_OK, or SR_ERR_ARG on bad arguments. */
SrStatus sr_cotan_roughness (const SrMeshWork * mw, const double *K, double *R);

#ifdef __cplusplus
}
#endif
#endif
