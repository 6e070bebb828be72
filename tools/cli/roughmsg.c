/* roughmsg.c: see roughmsg.h. */
#include "roughmsg.h"

void
sr_roughmsg_surface (const GstStructure * s, double *mean, double *variance,
    double *sa, double *sq, double *ssk, double *sku, double *sz)
{
  static const char *const names[] = {
    "mean", "variance", "sa", "sq", "ssk", "sku", "sz"
  };
  double *const out[] = { mean, variance, sa, sq, ssk, sku, sz };
  for (guint i = 0; i < G_N_ELEMENTS (names); i++)
    gst_structure_get_double (s, names[i], out[i]);
}

gboolean
sr_roughmsg_roi (const GstStructure * s, int roi[4])
{
  return gst_structure_get_int (s, "roi-x", &roi[0]) &&
      gst_structure_get_int (s, "roi-y", &roi[1]) &&
      gst_structure_get_int (s, "roi-width", &roi[2]) &&
      gst_structure_get_int (s, "roi-height", &roi[3]);
}
