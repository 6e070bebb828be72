/* eval/icp.h: rigid (optionally similarity) alignment of mesh A onto mesh B by
 * point-to-plane ICP.
 *
 * Start: A's vertex centroid moved onto B's. Each iteration: every vertex
 * x_i of the moved A is paired with the nearest point q_i of B's triangles
 * and that triangle's unit normal n_i; the small-angle linearisation of
 *     sum_i ((s R x_i + t - q_i) . n_i)^2
 * about the current pose (rotation w, translation u, and with scale the
 * factor 1 + sigma, all about the centroid c of the moved points), i.e. the
 * rows [ (x_i - c) x n_i, n_i, (x_i - c) . n_i ] of a 6x6 (7x7) normal
 * system, is solved by Cholesky; the rotation is rebuilt exactly from w
 * (Rodrigues) so R stays orthonormal.
 * Stopping rule: stop when the point-to-plane RMS changes by less than
 * rel_tol (1e-6) of its previous value, or the step is below 1e-12 (angle,
 * relative translation and scale), or after max_iterations (100). */
#ifndef SR_ICP_H
#define SR_ICP_H

#include <stddef.h>

#include "io/mesh.h"

typedef struct {
  int max_iterations;      /* default 100 */
  double rel_tol;          /* default 1e-6 */
  int estimate_scale;      /* default 0: rigid */
  int centroid_init;       /* default 1: start with centroids matched */
} SrIcpParams;

typedef struct {
  double R[9];             /* row-major rotation */
  double t[3];
  double s;                /* uniform scale, 1 when not estimated */
  int iterations;
  int converged;           /* 1 if stopped by a tolerance, 0 at the cap */
  double rms_plane;        /* point-to-plane RMS at the last pairing */
  double rms_point;        /* point-to-point RMS at the last pairing */
} SrIcpResult;

void sr_icp_params_init (SrIcpParams * p);

/* Finds x -> s R x + t taking A onto B. B needs triangles. */
int sr_icp_align (const SrMesh * a, const SrMesh * b, const SrIcpParams * p,
    SrIcpResult * res, char *err, size_t errlen);

/* Applies x -> s R x + t to every vertex of m. */
void sr_icp_apply (const SrIcpResult * res, SrMesh * m);

/* Rotation matrix (row-major) of the rotation vector w (axis * angle). */
void sr_rotation_from_vector (const double w[3], double R[9]);

/* Solves the symmetric positive definite n x n system A x = b in place
 * (A row-major, overwritten by its Cholesky factor; b by x). Returns 0, or
 * -1 if A is not positive definite. */
int sr_cholesky_solve (double *A, double *b, int n);

#endif
