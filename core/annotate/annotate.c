/* annotate/annotate.c: the annotated roughness frame (see annotate.h). */
#include "annotate/annotate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct SrAnnotator {
  int w, h, fw, fh;
  uint8_t *map;                 /* w x h RGB: the colour-mapped R */
  float *clean;                 /* fw x fh: R with NaN replaced (holes) */
  float *bar;                   /* bar_h x 1 gradient of the colour bar */
  int bar_x, bar_y, bar_w, bar_h, label_x;
  double font;
  int line_h;
};

static const uint8_t white[3] = { 255, 255, 255 };
static const uint8_t nan_grey[3] = { 128, 128, 128 };

void
sr_annotate_params_init (SrAnnotateParams * p)
{
  p->cmap = SR_CMAP_VIRIDIS;
  p->alpha = 0.6;
  p->auto_scale = 1;
  p->scale_min = 0.0;
  p->scale_max = 0.005;
  p->draw_bar = p->draw_text = p->draw_roi = 1;
}

void
sr_annotate_background (uint8_t * rgb, size_t stride, int w, int h)
{
  int y;
  for (y = 0; y < h; y++)
    memset (rgb + (size_t) y * stride, 128, (size_t) w * 3);
}

SrAnnotator *
sr_annotator_new (int out_w, int out_h, int fw, int fh)
{
  SrAnnotator *a;
  int label_w;
  if (out_w < 1 || out_h < 1 || fw < 1 || fh < 1)
    return NULL;
  a = calloc (1, sizeof *a);
  if (!a)
    return NULL;
  a->w = out_w;
  a->h = out_h;
  a->fw = fw;
  a->fh = fh;
  /* Sizes follow the frame height so the layout reads alike at any size. */
  a->font = out_h / 800.0;
  if (a->font < 0.3)
    a->font = 0.3;
  if (a->font > 1.0)
    a->font = 1.0;
  a->line_h = (int) (30 * a->font + 6);
  a->bar_w = out_w / 40;
  if (a->bar_w < 6)
    a->bar_w = 6;
  if (a->bar_w > 24)
    a->bar_w = 24;
  a->bar_h = (int) (out_h * 0.6);
  label_w = (int) (20 * a->font * 8);   /* about 8 characters */
  a->bar_x = out_w - 8 - label_w - 6 - a->bar_w;
  a->bar_y = (out_h - a->bar_h) / 2;
  /* Keep the bar's top label clear of the four text lines above it. */
  if (a->bar_y < 8 + 5 * a->line_h) {
    a->bar_y = 8 + 5 * a->line_h;
    if (a->bar_h > out_h - a->bar_y - 12)
      a->bar_h = out_h - a->bar_y - 12;
  }
  a->label_x = a->bar_x + a->bar_w + 6;
  a->map = malloc ((size_t) out_w * out_h * 3);
  a->bar = malloc ((size_t) (a->bar_h > 0 ? a->bar_h : 1) * sizeof (float));
  a->clean = malloc ((size_t) fw * fh * sizeof (float));
  if (!a->map || !a->bar || !a->clean) {
    sr_annotator_free (a);
    return NULL;
  }
  return a;
}

void
sr_annotator_free (SrAnnotator * a)
{
  if (!a)
    return;
  free (a->map);
  free (a->bar);
  free (a->clean);
  free (a);
}

static void
auto_range (const float *R, size_t n, const SrSurfStats * st, double *lo,
    double *hi)
{
  double m, v;
  if (st && !isnan (st->mean)) {
    m = st->mean;
    v = st->variance;
  } else {
    double s = 0.0, ss = 0.0;
    size_t i, c = 0;
    for (i = 0; i < n; i++)
      if (!isnan (R[i])) {
        s += R[i];
        c++;
      }
    m = c ? s / c : 0.0;
    for (i = 0; i < n; i++)
      if (!isnan (R[i]))
        ss += (R[i] - m) * (R[i] - m);
    v = c ? ss / c : 0.0;
  }
  *lo = 0.0;
  *hi = m + 3.0 * sqrt (v);
  if (!(*hi > 0.0))
    *hi = 1e-9;
}

static void
draw_bar (SrAnnotator * a, uint8_t * rgb, size_t stride, double lo,
    double hi, SrColormap cmap)
{
  int i;
  char txt[32];
  if (a->bar_x < 0 || a->bar_h < 16 || a->w < 64)
    return;
  for (i = 0; i < a->bar_h; i++)
    a->bar[i] = 1.0f - (float) i / (a->bar_h - 1);
  sr_cv_colormap_f32 (a->bar, sizeof (float), 1, a->bar_h, 0.0f, 1.0f, cmap,
      nan_grey, rgb + (size_t) a->bar_y * stride + (size_t) a->bar_x * 3,
      stride, a->bar_w, a->bar_h);
  sr_cv_rect_rgb (rgb, stride, a->w, a->h, a->bar_x - 1, a->bar_y - 1,
      a->bar_w + 2, a->bar_h + 2, white, 1);
  for (i = 0; i <= 4; i++) {
    double f = i / 4.0;
    int y = a->bar_y + (int) lround ((1.0 - f) * (a->bar_h - 1));
    sr_cv_rect_rgb (rgb, stride, a->w, a->h, a->bar_x + a->bar_w, y, 5, 1,
        white, -1);
    snprintf (txt, sizeof txt, "%.3g", lo + f * (hi - lo));
    sr_cv_text_rgb (rgb, stride, a->w, a->h, a->label_x,
        y + (int) (5 * a->font + 2), txt, a->font * 0.8, white, NULL, NULL);
  }
}

static void
draw_text (SrAnnotator * a, uint8_t * rgb, size_t stride,
    const SrSurfStats * st)
{
  char txt[128];
  int y = 8 + a->line_h;
  if (a->h < 24 || a->w < 64)
    return;
  snprintf (txt, sizeof txt, "R mean %.4g  var %.4g", st->mean, st->variance);
  sr_cv_text_rgb (rgb, stride, a->w, a->h, 8, y, txt, a->font, white, NULL,
      NULL);
  y += a->line_h;
  snprintf (txt, sizeof txt, "Sa %.3g  Sq %.3g  Sz %.3g", st->sa, st->sq,
      st->sz);
  sr_cv_text_rgb (rgb, stride, a->w, a->h, 8, y, txt, a->font, white, NULL,
      NULL);
  y += a->line_h;
  snprintf (txt, sizeof txt, "Ssk %.3f  Sku %.3f", st->ssk, st->sku);
  sr_cv_text_rgb (rgb, stride, a->w, a->h, 8, y, txt, a->font, white, NULL,
      NULL);
  if (st->has_roi) {
    y += a->line_h;
    snprintf (txt, sizeof txt, "ROI %d,%d %dx%d mean %.4g  var %.4g",
        st->roi.x, st->roi.y, st->roi.width, st->roi.height, st->roi_mean,
        st->roi_variance);
    sr_cv_text_rgb (rgb, stride, a->w, a->h, 8, y, txt, a->font, white,
        NULL, NULL);
  }
}

void
sr_annotate_range (const float *R, size_t n, const SrSurfStats * st,
    const SrAnnotateParams * p, double *lo, double *hi)
{
  if (p->auto_scale) {
    auto_range (R, n, st, lo, hi);
  } else {
    *lo = p->scale_min;
    *hi = p->scale_max;
  }
}

void
sr_annotate_decorate (SrAnnotator * a, uint8_t * rgb, size_t stride,
    const SrSurfStats * st, const SrAnnotateParams * p, double lo, double hi)
{
  if (p->draw_bar)
    draw_bar (a, rgb, stride, lo, hi, p->cmap);
  if (p->draw_text && st)
    draw_text (a, rgb, stride, st);
}

void
sr_annotator_free_rect (const SrAnnotator * a, int rect[4])
{
  int top = 8 + 4 * a->line_h + 8;
  int right = a->bar_x - 8;
  rect[0] = 0;
  rect[1] = 0;
  rect[2] = a->w;
  rect[3] = a->h;
  if (a->h >= 24 && a->w >= 64 && a->h - top >= a->h / 2) {
    rect[1] = top;
    rect[3] = a->h - top - 4;
  }
  if (a->bar_x >= 0 && a->bar_h >= 16 && a->w >= 64 && right > a->w / 2)
    rect[2] = right;
}

SrStatus
sr_annotate (SrAnnotator * a, uint8_t * rgb, size_t stride, const float *R,
    const SrSurfStats * st, const SrAnnotateParams * p, double *lo_out,
    double *hi_out)
{
  double lo, hi, alpha;
  SrStatus rc;
  if (!a || !rgb || !R || !p || stride < (size_t) a->w * 3)
    return SR_ERR_ARG;
  sr_annotate_range (R, (size_t) a->fw * a->fh, st, p, &lo, &hi);
  if (lo_out)
    *lo_out = lo;
  if (hi_out)
    *hi_out = hi;
  /* Holes: the colour map gets R with NaN replaced by lo (NaN would spread
   * through the bilinear resize), then the pixels whose nearest vertex is
   * missing are painted grey. */
  {
    size_t i, n = (size_t) a->fw * a->fh, nnan = 0;
    const float *src = R;
    for (i = 0; i < n; i++)
      nnan += isnan (R[i]);
    if (nnan) {
      for (i = 0; i < n; i++)
        a->clean[i] = isnan (R[i]) ? (float) lo : R[i];
      src = a->clean;
    }
    rc = sr_cv_colormap_f32 (src, (size_t) a->fw * sizeof (float), a->fw,
        a->fh, (float) lo, (float) hi, p->cmap, nan_grey, a->map,
        (size_t) a->w * 3, a->w, a->h);
    if (rc != SR_OK)
      return rc;
    if (nnan) {
      int x, y;
      for (y = 0; y < a->h; y++) {
        int sy = (int) ((long) y * a->fh / a->h);
        for (x = 0; x < a->w; x++) {
          int sx = (int) ((long) x * a->fw / a->w);
          if (isnan (R[(size_t) sy * a->fw + sx]))
            memcpy (a->map + ((size_t) y * a->w + x) * 3, nan_grey, 3);
        }
      }
    }
  }
  alpha = p->alpha < 0.0 ? 0.0 : p->alpha > 1.0 ? 1.0 : p->alpha;
  rc = sr_cv_blend_rgb (rgb, stride, a->map, (size_t) a->w * 3, a->w, a->h,
      alpha);
  if (rc != SR_OK)
    return rc;
  if (p->draw_roi && st && st->has_roi) {
    int t = a->h >= 480 ? 2 : 1;
    sr_cv_rect_rgb (rgb, stride, a->w, a->h, st->roi.x, st->roi.y,
        st->roi.width, st->roi.height, white, t);
  }
  sr_annotate_decorate (a, rgb, stride, st, p, lo, hi);
  return SR_OK;
}
