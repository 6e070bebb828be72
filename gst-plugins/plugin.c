/* plugin.c: registers every skinrough element. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif
#include "skinelements.h"

#define SR_REGISTER_ELEMENT(name) ok = GST_ELEMENT_REGISTER (name, plugin) && ok;

static gboolean
plugin_init (GstPlugin * plugin)
{
  gboolean ok = TRUE;
  SR_FOREACH_ELEMENT (SR_REGISTER_ELEMENT)
  return ok;
}

GST_PLUGIN_DEFINE (GST_VERSION_MAJOR, GST_VERSION_MINOR, skinrough,
    "Skin surface, roughness and haptic palpation from images and video",
    plugin_init, PACKAGE_VERSION, "LGPL", PACKAGE, PACKAGE_ORIGIN)
