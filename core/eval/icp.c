/* eval/icp.c: point-to-plane ICP (see icp.h). */
#include "eval/icp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eval/bvh.h"
#include "io/fileio.h"

void
sr_icp_params_init (SrIcpParams * p)
{
  p->max_iterations = 100;
  p->rel_tol = 1e-6;
  p->estimate_scale = 0;
  p->centroid_init = 1;
}

void
sr_rotation_from_vector (const double w[3], double R[9])
{
  double th = sqrt (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  double k[3] = { 0, 0, 0 }, c, s, v;
  if (th > 0) {
    k[0] = w[0] / th;
    k[1] = w[1] / th;
    k[2] = w[2] / th;
  }
  c = cos (th);
  s = sin (th);
  v = 1 - c;
  /* Rodrigues: R = c I + s [k]x + (1 - c) k k^T */
  R[0] = c + k[0] * k[0] * v;
  R[1] = k[0] * k[1] * v - k[2] * s;
  R[2] = k[0] * k[2] * v + k[1] * s;
  R[3] = k[1] * k[0] * v + k[2] * s;
  R[4] = c + k[1] * k[1] * v;
  R[5] = k[1] * k[2] * v - k[0] * s;
  R[6] = k[2] * k[0] * v - k[1] * s;
  R[7] = k[2] * k[1] * v + k[0] * s;
  R[8] = c + k[2] * k[2] * v;
}

int
sr_cholesky_solve (double *A, double *b, int n)
{
  int i, j, k;
  for (j = 0; j < n; j++) {
    double d = A[j * n + j];
    for (k = 0; k < j; k++)
      d -= A[j * n + k] * A[j * n + k];
    if (!(d > 0))
      return -1;
    d = sqrt (d);
    A[j * n + j] = d;
    for (i = j + 1; i < n; i++) {
      double s = A[i * n + j];
      for (k = 0; k < j; k++)
        s -= A[i * n + k] * A[j * n + k];
      A[i * n + j] = s / d;
    }
  }
  for (i = 0; i < n; i++) {     /* L y = b */
    double s = b[i];
    for (k = 0; k < i; k++)
      s -= A[i * n + k] * b[k];
    b[i] = s / A[i * n + i];
  }
  for (i = n - 1; i >= 0; i--) {        /* L^T x = y */
    double s = b[i];
    for (k = i + 1; k < n; k++)
      s -= A[k * n + i] * b[k];
    b[i] = s / A[i * n + i];
  }
  return 0;
}

static void
mat3_mul (const double A[9], const double B[9], double C[9])
{
  double T[9];
  int i, j;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++)
      T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] +
          A[3 * i + 2] * B[6 + j];
  memcpy (C, T, sizeof (T));
}

static void
transform_point (const double R[9], const double t[3], double s,
    const double p[3], double x[3])
{
  int i;
  for (i = 0; i < 3; i++)
    x[i] = s * (R[3 * i] * p[0] + R[3 * i + 1] * p[1] + R[3 * i + 2] * p[2])
        + t[i];
}

void
sr_icp_apply (const SrIcpResult * res, SrMesh * m)
{
  size_t i;
  for (i = 0; i < m->n_vertices; i++) {
    double x[3];
    transform_point (res->R, res->t, res->s, m->v + 3 * i, x);
    memcpy (m->v + 3 * i, x, sizeof (x));
  }
}

static void
centroid (const SrMesh * m, double c[3])
{
  size_t i;
  c[0] = c[1] = c[2] = 0;
  for (i = 0; i < m->n_vertices; i++) {
    c[0] += m->v[3 * i];
    c[1] += m->v[3 * i + 1];
    c[2] += m->v[3 * i + 2];
  }
  if (m->n_vertices > 0) {
    c[0] /= (double) m->n_vertices;
    c[1] /= (double) m->n_vertices;
    c[2] /= (double) m->n_vertices;
  }
}

int
sr_icp_align (const SrMesh * a, const SrMesh * b, const SrIcpParams * p,
    SrIcpResult * res, char *err, size_t errlen)
{
  SrBvh tree;
  double *normals = NULL, ca[3], cb[3], diag, rms_prev = INFINITY;
  int np = p->estimate_scale ? 7 : 6, rc, it;
  size_t i;

  memset (res, 0, sizeof (*res));
  res->R[0] = res->R[4] = res->R[8] = 1;
  res->s = 1;
  if (a->n_vertices == 0)
    return sr_io_fail (err, errlen, SR_IO_ERR_ARG, "mesh A has no vertices");
  if (b->n_triangles == 0)
    return sr_io_fail (err, errlen, SR_IO_ERR_ARG,
        "mesh B has no triangles to align to");
  rc = sr_bvh_build (&tree, b, err, errlen);
  if (rc != SR_IO_OK)
    return rc;
  normals = malloc (b->n_triangles * 3 * sizeof (double));
  if (!normals) {
    sr_bvh_clear (&tree);
    return sr_io_fail (err, errlen, SR_IO_ERR_NOMEM, "out of memory");
  }
  for (i = 0; i < b->n_triangles; i++) {
    const double *v0 = b->v + 3 * (size_t) b->tri[3 * i];
    const double *v1 = b->v + 3 * (size_t) b->tri[3 * i + 1];
    const double *v2 = b->v + 3 * (size_t) b->tri[3 * i + 2];
    double e1[3] = { v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2] };
    double e2[3] = { v2[0] - v0[0], v2[1] - v0[1], v2[2] - v0[2] };
    double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
      e1[0] * e2[1] - e1[1] * e2[0]
    };
    double l = sqrt (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    /* a zero-area triangle has no plane: its pairs carry no weight */
    normals[3 * i] = l > 0 ? n[0] / l : 0;
    normals[3 * i + 1] = l > 0 ? n[1] / l : 0;
    normals[3 * i + 2] = l > 0 ? n[2] / l : 0;
  }
  diag = sr_mesh_bbox_diagonal (b, NULL, NULL);
  if (!(diag > 0))
    diag = 1;
  centroid (a, ca);
  centroid (b, cb);
  if (p->centroid_init)
    for (i = 0; i < 3; i++)
      res->t[i] = cb[i] - ca[i];

  for (it = 1; it <= p->max_iterations; it++) {
    double JtJ[49] = { 0 }, Jtr[7] = { 0 }, c[3], sum_pl = 0, sum_pt = 0;
    double Rw[9], w[3], u[3], sig = 0, maxd = 0, step;
    int r, k;

    transform_point (res->R, res->t, res->s, ca, c);
    for (i = 0; i < a->n_vertices; i++) {
      double x[3], q[3], row[7], d, e[3];
      size_t tri;
      const double *n;
      transform_point (res->R, res->t, res->s, a->v + 3 * i, x);
      sum_pt += sr_bvh_closest (&tree, x, q, &tri);
      n = normals + 3 * tri;
      d = (x[0] - q[0]) * n[0] + (x[1] - q[1]) * n[1] + (x[2] - q[2]) * n[2];
      sum_pl += d * d;
      e[0] = x[0] - c[0];
      e[1] = x[1] - c[1];
      e[2] = x[2] - c[2];
      row[0] = e[1] * n[2] - e[2] * n[1];
      row[1] = e[2] * n[0] - e[0] * n[2];
      row[2] = e[0] * n[1] - e[1] * n[0];
      row[3] = n[0];
      row[4] = n[1];
      row[5] = n[2];
      row[6] = e[0] * n[0] + e[1] * n[1] + e[2] * n[2];
      for (r = 0; r < np; r++) {
        Jtr[r] -= row[r] * d;
        for (k = 0; k <= r; k++)
          JtJ[r * np + k] += row[r] * row[k];
      }
    }
    res->iterations = it;
    res->rms_plane = sqrt (sum_pl / (double) a->n_vertices);
    res->rms_point = sqrt (sum_pt / (double) a->n_vertices);
    if ((isfinite (rms_prev) &&
            fabs (rms_prev - res->rms_plane) <= p->rel_tol * rms_prev) ||
        res->rms_plane <= 1e-12 * diag) {
      res->converged = 1;
      break;
    }
    rms_prev = res->rms_plane;

    for (r = 0; r < np; r++) {
      for (k = r + 1; k < np; k++)
        JtJ[r * np + k] = JtJ[k * np + r];
      if (JtJ[r * np + r] > maxd)
        maxd = JtJ[r * np + r];
    }
    /* A direction the surface does not constrain (sliding along a plane)
     * has a zero pivot: a tiny ridge keeps the solve defined and leaves that
     * direction still. */
    for (r = 0; r < np; r++)
      JtJ[r * np + r] += 1e-12 * maxd + 1e-300;
    if (sr_cholesky_solve (JtJ, Jtr, np) != 0)
      break;
    w[0] = Jtr[0];
    w[1] = Jtr[1];
    w[2] = Jtr[2];
    u[0] = Jtr[3];
    u[1] = Jtr[4];
    u[2] = Jtr[5];
    if (np == 7)
      sig = Jtr[6] < -0.5 ? -0.5 : Jtr[6] > 0.5 ? 0.5 : Jtr[6];
    sr_rotation_from_vector (w, Rw);
    /* x_new = (1 + sig) Rw (x - c) + c + u, composed with x = s R p + t */
    {
      double tc[3] = { res->t[0] - c[0], res->t[1] - c[1], res->t[2] - c[2] };
      double nt[3];
      for (k = 0; k < 3; k++)
        nt[k] = (1 + sig) * (Rw[3 * k] * tc[0] + Rw[3 * k + 1] * tc[1] +
            Rw[3 * k + 2] * tc[2]) + c[k] + u[k];
      memcpy (res->t, nt, sizeof (nt));
      mat3_mul (Rw, res->R, res->R);
      res->s *= 1 + sig;
    }
    step = sqrt (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) +
        sqrt (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) / diag + fabs (sig);
    if (step < 1e-12) {
      res->converged = 1;
      break;
    }
  }
  free (normals);
  sr_bvh_clear (&tree);
  return SR_IO_OK;
}
