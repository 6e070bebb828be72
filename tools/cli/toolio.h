/* toolio.h: small helpers shared by the command-line tools: JSON text
 * building, number and region parsing, folders, atomic PNG, finding the
 * build tree's plugin. */
#ifndef SR_TOOLIO_H
#define SR_TOOLIO_H

#include <glib.h>
#include <stddef.h>
#include <stdint.h>

/* JSON values appended to a GString. Non-finite numbers become null. */
void sr_json_double (GString * s, double v);
void sr_json_string (GString * s, const char *v);
/* ",\n  \"key\": " style helpers: key with the separator before it. */
void sr_json_key (GString * s, int *first, const char *key);

/* Strict parsing: the whole string must be the number. */
int sr_parse_int (const char *s, long lo, long hi, long *out);
int sr_parse_double (const char *s, double *out);
/* "X,Y,W,H" with X, Y >= 0 and W, H > 0. */
int sr_parse_roi (const char *s, int roi[4]);

/* Creates dir and its parents; 0 or -1 with a message. */
int sr_make_dirs (const char *dir, char *err, size_t errlen);

/* Writes an 8-bit RGB (channels 3) or grey (1) image to path atomically
 * (a temporary file in the same folder, renamed on success). */
int sr_png_write_atomic (const char *path, const uint8_t * pixels,
    size_t stride, int width, int height, int channels, char *err,
    size_t errlen);

/* A binary run from the build folder (its own folder is tools_dir) loads
 * the plugin built beside it: plugin_dir goes first on GST_PLUGIN_PATH_1_0.
 * An installed binary leaves the environment alone. */
void sr_use_build_plugin (const char *tools_dir, const char *plugin_dir);

#endif
