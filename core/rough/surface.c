/* rough/surface.c: one frame of the surface field (see surface.h). */
#include "rough/surface.h"

#include <stdlib.h>

struct SrSurface {
  int w, h;
  SrMeshWork *mesh;
  SrFormWork *form;
  double *K, *R;                /* w * h each */
  double mem[];                 /* K and R, allocated with the struct */
};

SrSurface *
sr_surface_new (int width, int height, int form_degree)
{
  SrSurface *s;
  size_t n;
  if (width < 1 || height < 1 || form_degree < 0 ||
      form_degree > SR_FORM_DEGREE_MAX)
    return NULL;
  n = (size_t) width * height;
  s = calloc (1, sizeof *s + 2 * n * sizeof (double));
  if (!s)
    return NULL;
  s->w = width;
  s->h = height;
  s->K = s->mem;
  s->R = s->K + n;
  s->mesh = sr_mesh_work_new (width, height);
  s->form = sr_form_work_new (width, height, form_degree);
  if (!s->mesh || !s->form) {
    sr_surface_free (s);
    return NULL;
  }
  return s;
}

void
sr_surface_free (SrSurface * s)
{
  if (!s)
    return;
  sr_mesh_work_free (s->mesh);
  sr_form_work_free (s->form);
  free (s);                     /* K and R with it */
}

int
sr_surface_width (const SrSurface * s)
{
  return s ? s->w : 0;
}

int
sr_surface_height (const SrSurface * s)
{
  return s ? s->h : 0;
}

int
sr_surface_form_degree (const SrSurface * s)
{
  return s ? sr_form_work_degree (s->form) : -1;
}

const double *
sr_surface_k (const SrSurface * s)
{
  return s ? s->K : NULL;
}

const double *
sr_surface_r (const SrSurface * s)
{
  return s ? s->R : NULL;
}

SrStatus
sr_surface_compute (SrSurface * s, const float *z, size_t zs, double p,
    const SrRoi * roi, float *K_out, float *R_out, SrSurfStats * st)
{
  size_t i, n;
  SrStatus st_k;
  if (!s || !z || !st)
    return SR_ERR_ARG;
  if ((st_k = sr_angle_deficit (s->mesh, z, zs, p, s->K)) != SR_OK)
    return st_k;
  if ((st_k = sr_cotan_roughness (s->mesh, s->K, s->R)) != SR_OK)
    return st_k;
  n = (size_t) s->w * s->h;
  if (K_out)
    for (i = 0; i < n; i++)
      K_out[i] = (float) s->K[i];
  if (R_out)
    for (i = 0; i < n; i++)
      R_out[i] = (float) s->R[i];
  sr_roughness_stats (s->R, s->w, s->h, roi, st);
  return sr_iso_params (s->form, z, zs, NULL, st);
}
