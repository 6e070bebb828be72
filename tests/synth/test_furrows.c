/* test_furrows.c: the polygonal furrow network of core/synth — the valley
 * profile against its formula at isolated furrows (depth and width), the
 * gradient against finite differences, the Voronoi structure (three
 * furrows at a junction, junction density 2 / s^2), the stretch by body
 * site measured from the segments, determinism per seed. */
#include <check.h>
#include "checkutil.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "synth/furrows.h"
#include "synth/synth.h"

static void
default_params (SrFurrowParams * p)
{
  p->spacing = 30;
  p->anisotropy = 1;
  p->orientation = 0.3;
  p->depth = 1.2;
  p->rho = 1.6 * 2.449489742783178;
  p->depth2 = 0.5;
  p->rho2 = 0.7 * p->rho;
  p->jitter = 0.85;
}

/* Distance from (x, y) to segment g, written here. */
static double
seg_dist (const SrFurrowSeg * g, double x, double y)
{
  double vx = g->bx - g->ax, vy = g->by - g->ay;
  double t = ((x - g->ax) * vx + (y - g->ay) * vy) / (vx * vx + vy * vy);
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  return hypot (x - g->ax - t * vx, y - g->ay - t * vy);
}

/* Along the perpendicular through the middle of every furrow that no other
 * furrow comes near, h = -D_max a (1 - d^2 / rho^2)^3 within rho, 0 beyond:
 * depth a D_max at the centre line, width rho. */
START_TEST (test_profile_isolated)
{
  SrFurrowParams fp;
  SrFurrowNet net;
  uint64_t rng = 77;
  int i, j, checked = 0;
  default_params (&fp);
  ck_assert_int_eq (sr_furrow_net_build (&net, &fp, 0, 0, 300, 200, &rng), 0);
  ck_assert_int_gt (net.n_seg, 50);
  for (i = 0; i < net.n_seg; i++) {
    const SrFurrowSeg *g = &net.seg[i];
    double len = sqrt (g->len2), rho = sqrt (g->rho2);
    double mx = 0.5 * (g->ax + g->bx), my = 0.5 * (g->ay + g->by);
    double nx = -(g->by - g->ay) / len, ny = (g->bx - g->ax) / len;
    int isolated = 1, k;
    if (mx < 20 || my < 20 || mx > 280 || my > 180 || len < 3 * rho)
      continue;
    for (j = 0; j < net.n_seg && isolated; j++)
      if (j != i && seg_dist (&net.seg[j], mx, my) < 2.5 * rho)
        isolated = 0;
    if (!isolated)
      continue;
    for (k = -12; k <= 12; k++) {
      double d = k * rho / 10, gx, gy;
      double h = sr_furrow_net_eval (&net, mx + d * nx, my + d * ny, &gx,
          &gy);
      double q = 1 - d * d / (rho * rho);
      double want = fabs (d) < rho ? -net.depth_max * g->a * q * q * q : 0;
      ck_assert_msg (fabs (h - want) < 1e-12, "furrow %d at d=%g: %g, "
          "formula %g", i, d, h, want);
    }
    /* The depth is within the drawn range of its kind. */
    if (g->primary)
      ck_assert (g->a * net.depth_max >= 0.75 * 1.2 - 1e-9
          && g->a * net.depth_max <= 1.25 * 1.2 + 1e-9);
    else
      ck_assert (g->a * net.depth_max >= 0.75 * 0.5 - 1e-9
          && g->a * net.depth_max <= 1.25 * 0.5 + 1e-9);
    checked++;
  }
  ck_assert_int_ge (checked, 10);
  sr_furrow_net_clear (&net);
}
END_TEST

/* Exact gradient against central differences, and never deeper than the
 * deepest furrow (the soft union). */
START_TEST (test_gradient_and_bound)
{
  SrFurrowParams fp;
  SrFurrowNet net;
  uint64_t rng = 5, pick = 99;
  double worst = 0, lowest = 0;
  int i;
  default_params (&fp);
  fp.anisotropy = 1.6;
  ck_assert_int_eq (sr_furrow_net_build (&net, &fp, 0, 0, 200, 150, &rng), 0);
  for (i = 0; i < 20000; i++) {
    const double e = 1e-6;
    double x, y, gx, gy, t, h;
    /* Half the points near a furrow, where the valleys overlap. */
    pick = pick * 6364136223846793005ull + 1442695040888963407ull;
    if (i % 2) {
      const SrFurrowSeg *g = &net.seg[(pick >> 33) % net.n_seg];
      t = ((pick >> 11) & 0xfff) / 4096.0;
      x = g->ax + t * (g->bx - g->ax) + (((pick >> 23) & 0xff) / 64.0 - 2);
      y = g->ay + t * (g->by - g->ay) + (((pick >> 40) & 0xff) / 64.0 - 2);
    } else {
      x = 200 * ((pick >> 11) & 0xffff) / 65536.0;
      y = 150 * ((pick >> 33) & 0xffff) / 65536.0;
    }
    h = sr_furrow_net_eval (&net, x, y, &gx, &gy);
    lowest = fmin (lowest, h);
    {
      double a, b, c, d, dummy1, dummy2;
      a = sr_furrow_net_eval (&net, x + e, y, &dummy1, &dummy2);
      b = sr_furrow_net_eval (&net, x - e, y, &dummy1, &dummy2);
      c = sr_furrow_net_eval (&net, x, y + e, &dummy1, &dummy2);
      d = sr_furrow_net_eval (&net, x, y - e, &dummy1, &dummy2);
      worst = fmax (worst, fmax (fabs ((a - b) / (2 * e) - gx),
              fabs ((c - d) / (2 * e) - gy)));
    }
  }
  ck_assert_msg (worst < 1e-5, "gradient vs central differences: %g", worst);
  ck_assert_msg (lowest >= -net.depth_max - 1e-12 && lowest < -0.5,
      "deepest point %g (bound %g)", lowest, -net.depth_max);
  sr_furrow_net_clear (&net);
}
END_TEST

/* Voronoi structure: an interior junction ends exactly three primary
 * furrows, and junctions number about 2 per cell area s^2 (each cell has
 * six corners on average, each shared by three cells). */
START_TEST (test_voronoi_structure)
{
  SrFurrowParams fp;
  SrFurrowNet net;
  uint64_t rng = 11;
  int i, j, interior = 0, three = 0;
  double density;
  default_params (&fp);
  fp.depth2 = 0;                /* primary furrows only */
  ck_assert_int_eq (sr_furrow_net_build (&net, &fp, 0, 0, 600, 450, &rng), 0);
  for (i = 0; i < net.n_junction; i++) {
    double x = net.junction[2 * i], y = net.junction[2 * i + 1];
    int ends = 0;
    if (x < 60 || y < 60 || x > 540 || y > 390)
      continue;
    for (j = 0; j < net.n_seg; j++) {
      const SrFurrowSeg *g = &net.seg[j];
      if (hypot (g->ax - x, g->ay - y) < 1e-6
          || hypot (g->bx - x, g->by - y) < 1e-6)
        ends++;
    }
    interior++;
    three += ends == 3;
  }
  ck_assert_int_gt (interior, 100);
  ck_assert_msg (three >= 0.97 * interior, "%d of %d junctions end three "
      "furrows", three, interior);
  density = (double) interior / (480.0 * 330.0);
  ck_assert_msg (fabs (density * 30 * 30 / 2 - 1) < 0.15, "junction density "
      "%g per s^2 / 2, expected 1", density * 30 * 30 / 2);
  sr_furrow_net_clear (&net);
}
END_TEST

/* Stretch: the structure tensor of the primary segments, sum of
 * len * (e e^T) over segment directions e, has its long axis along the
 * orientation and an eigenvalue ratio well above 1 when stretched, near 1
 * when not. */
static double
stretch_ratio (double anisotropy, double orientation, double *axis)
{
  SrFurrowParams fp;
  SrFurrowNet net;
  uint64_t rng = 21;
  double sxx = 0, sxy = 0, syy = 0, tr, det, l1, l2;
  int i;
  default_params (&fp);
  fp.depth2 = 0;
  fp.anisotropy = anisotropy;
  fp.orientation = orientation;
  ck_assert_int_eq (sr_furrow_net_build (&net, &fp, 0, 0, 600, 450, &rng), 0);
  for (i = 0; i < net.n_seg; i++) {
    const SrFurrowSeg *g = &net.seg[i];
    double len = sqrt (g->len2), ex = g->ux / len, ey = g->uy / len;
    sxx += len * ex * ex;
    sxy += len * ex * ey;
    syy += len * ey * ey;
  }
  tr = sxx + syy;
  det = sxx * syy - sxy * sxy;
  l1 = tr / 2 + sqrt (tr * tr / 4 - det);
  l2 = tr / 2 - sqrt (tr * tr / 4 - det);
  *axis = 0.5 * atan2 (2 * sxy, sxx - syy);
  sr_furrow_net_clear (&net);
  return l1 / l2;
}

START_TEST (test_stretch_by_site)
{
  double axis, r1 = stretch_ratio (1.0, 0.5, &axis);
  double r2 = stretch_ratio (1.6, 0.5, &axis), d;
  ck_assert_msg (r1 < 1.1, "isotropic network: ratio %g", r1);
  ck_assert_msg (r2 > 1.3, "stretched network: ratio %g", r2);
  d = fmod (fabs (axis - 0.5), M_PI);
  ck_assert_msg (d < 0.1 || d > M_PI - 0.1, "long axis %g, orientation 0.5",
      axis);
}
END_TEST

/* Same seed, same network; another seed, another one. Through the scene:
 * the same parameters give the same heights. */
START_TEST (test_deterministic_per_seed)
{
  SrFurrowParams fp;
  SrFurrowNet a, b, c;
  uint64_t r1 = 3, r2 = 3, r3 = 4;
  default_params (&fp);
  ck_assert_int_eq (sr_furrow_net_build (&a, &fp, 0, 0, 100, 80, &r1), 0);
  ck_assert_int_eq (sr_furrow_net_build (&b, &fp, 0, 0, 100, 80, &r2), 0);
  ck_assert_int_eq (sr_furrow_net_build (&c, &fp, 0, 0, 100, 80, &r3), 0);
  ck_assert_int_eq (a.n_seg, b.n_seg);
  ck_assert (memcmp (a.seg, b.seg, sizeof (SrFurrowSeg) * a.n_seg) == 0);
  ck_assert (a.n_seg != c.n_seg
      || memcmp (a.seg, c.seg, sizeof (SrFurrowSeg) * a.n_seg) != 0);
  sr_furrow_net_clear (&a);
  sr_furrow_net_clear (&b);
  sr_furrow_net_clear (&c);
}
END_TEST

SR_CHECK_MAIN ("furrows", "core", 60, test_profile_isolated,
    test_gradient_and_bound, test_voronoi_structure, test_stretch_by_site,
    test_deterministic_per_seed)
