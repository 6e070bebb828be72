/* clitest.h: helpers for the command-line tool tests: run a built tool,
 * read NumPy and PLY headers by hand (independently of core/io/npy.c and
 * core/io/ply.c), find numbers in JSON text, clean up. Failures abort the
 * current Check test. */
#ifndef SR_CLITEST_H
#define SR_CLITEST_H

#include <glib.h>
#include <stddef.h>
#include <stdint.h>

/* Runs $SR_BUILD_ROOT/tools/TOOL with the NULL-terminated arguments;
 * returns its exit status (-1 if it died of a signal). out/err, when not
 * NULL, receive standard output / error (g_free them). */
int clitest_run (gchar ** out, gchar ** err, const char *tool, ...)
    G_GNUC_NULL_TERMINATED;
int clitest_runv (gchar ** out, gchar ** err, const char *tool,
    const char *const *args);

gchar *clitest_path (const char *dir, const char *name, const char *suffix);
gint64 clitest_file_size (const char *path);
gchar *clitest_slurp (const char *path);        /* NULL if unreadable */

/* Checks a .npy file is version 1.0 '<f4' C-order of shape (rows, cols)
 * with exactly rows*cols values after the header; returns the values
 * (g_free) when data is wanted, else NULL. */
float *clitest_check_npy (const char *path, size_t rows, size_t cols);

/* clitest_check_npy of DIR/NAME.npy, returning the values (g_free). */
float *clitest_load_npy (const char *dir, const char *name, size_t rows,
    size_t cols);

/* Parses a binary little-endian PLY with float x y z [quality] vertices
 * and uchar/int triangle lists. Counts out; vertices (4 floats each, the
 * 4th NaN without quality) and faces (3 ints each) when not NULL. */
void clitest_ply_counts (const char *path, size_t * n_vertices,
    size_t * n_faces, int *has_quality, float **vertices, int32_t ** faces);

/* The number after "key": in json (first occurrence); NaN if absent. */
double clitest_json_number (const char *json, const char *key);

/* A new temporary folder (template as g_dir_make_tmp) holding the `count`
 * 40x30 mixed-scene images skinsynth writes; returns its path (g_free). */
gchar *clitest_synth_set (const char *tmpl, int count);

/* Reflect-101 (the mirror walk), written here on purpose rather than
 * taken from common/grid.h (sr_reflect101, a modulo formula): the tests'
 * references must not share code with what they check. */
int clitest_reflect101 (int i, int n);

/* Largest |S - B| over a w x h image, B the bilateral filter of I summed
 * directly: the disc of `radius`, spatial weight exp (-d^2 / (2 sigma_s^2)),
 * range weight exp (-(v - c)^2 / (2 sigma_r^2)), reflect-101 borders. */
double clitest_bilateral_error (const float *I, const float *S, int w, int h,
    int radius, double sigma_s, double sigma_r);

/* Fails if dir (recursively) holds a temporary file of a writer. */
void clitest_no_temp_files (const char *dir);
void clitest_rmtree (const char *dir);
/* clitest_rmtree, then g_free (dir). */
void clitest_drop (gchar * dir);

#endif
