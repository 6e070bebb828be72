/* clitest.c: see clitest.h. */
#include "clitest.h"

#include <check.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

int
clitest_runv (gchar ** out, gchar ** err, const char *tool,
    const char *const *args)
{
  const char *root = g_getenv ("SR_BUILD_ROOT");
  GPtrArray *argv = g_ptr_array_new_with_free_func (g_free);
  gchar *o = NULL, *e = NULL;
  GError *error = NULL;
  gint status = 0;
  int i;
  ck_assert_msg (root != NULL, "SR_BUILD_ROOT is not set");
  g_ptr_array_add (argv, g_build_filename (root, "tools", tool, NULL));
  for (i = 0; args[i]; i++)
    g_ptr_array_add (argv, g_strdup (args[i]));
  g_ptr_array_add (argv, NULL);
  ck_assert_msg (g_spawn_sync (NULL, (gchar **) argv->pdata, NULL, 0, NULL,
          NULL, &o, &e, &status, &error), "cannot run %s: %s",
      (char *) argv->pdata[0], error ? error->message : "?");
  g_ptr_array_free (argv, TRUE);
  if (out)
    *out = o;
  else
    g_free (o);
  if (err)
    *err = e;
  else
    g_free (e);
  if (WIFEXITED (status))
    return WEXITSTATUS (status);
  return -1;
}

int
clitest_run (gchar ** out, gchar ** err, const char *tool, ...)
{
  const char *args[64];
  va_list ap;
  int n = 0;
  va_start (ap, tool);
  while (n < 63 && (args[n] = va_arg (ap, const char *)))
    n++;
  va_end (ap);
  args[n] = NULL;
  return clitest_runv (out, err, tool, args);
}

gchar *
clitest_path (const char *dir, const char *name, const char *suffix)
{
  return g_strdup_printf ("%s/%s%s", dir, name, suffix);
}

gint64
clitest_file_size (const char *path)
{
  GStatBuf st;
  if (g_stat (path, &st) != 0)
    return -1;
  return (gint64) st.st_size;
}

gchar *
clitest_slurp (const char *path)
{
  gchar *d = NULL;
  if (!g_file_get_contents (path, &d, NULL, NULL))
    return NULL;
  return d;
}

float *
clitest_check_npy (const char *path, size_t rows, size_t cols)
{
  gchar *d = NULL, *hdr, *want;
  gsize len = 0;
  size_t hlen;
  float *vals;
  ck_assert_msg (g_file_get_contents (path, &d, &len, NULL), "cannot read %s",
      path);
  ck_assert_msg (len >= 10 && memcmp (d, "\x93NUMPY\x01\x00", 8) == 0,
      "%s: not a version 1.0 .npy file", path);
  hlen = (guint8) d[8] | ((size_t) (guint8) d[9] << 8);
  ck_assert_msg (10 + hlen <= len, "%s: header past the end", path);
  ck_assert_msg ((10 + hlen) % 64 == 0, "%s: data not 64-byte aligned", path);
  hdr = g_strndup (d + 10, hlen);
  want = g_strdup_printf ("'shape': (%zu, %zu)", rows, cols);
  ck_assert_msg (strstr (hdr, "'descr': '<f4'") != NULL, "%s: %s", path, hdr);
  ck_assert_msg (strstr (hdr, "'fortran_order': False") != NULL, "%s: %s",
      path, hdr);
  ck_assert_msg (strstr (hdr, want) != NULL, "%s: header %s, wanted %s",
      path, hdr, want);
  ck_assert_msg (hdr[hlen - 1] == '\n', "%s: header does not end in \\n",
      path);
  ck_assert_msg (len == 10 + hlen + rows * cols * 4, "%s: %zu bytes of data "
      "for %zu values", path, (size_t) (len - 10 - hlen), rows * cols);
  vals = g_new (float, rows * cols);
  memcpy (vals, d + 10 + hlen, rows * cols * 4);        /* LE host */
  g_free (hdr);
  g_free (want);
  g_free (d);
  return vals;
}

static float
le_f32 (const guint8 * p)
{
  guint32 u = p[0] | (p[1] << 8) | (p[2] << 16) | ((guint32) p[3] << 24);
  float f;
  memcpy (&f, &u, 4);
  return f;
}

void
clitest_ply_counts (const char *path, size_t * n_vertices, size_t * n_faces,
    int *has_quality, float **vertices, int32_t ** faces)
{
  gchar *d = NULL, *end, *hdr;
  gsize len = 0;
  size_t nv = 0, nf = 0, i, vs, off;
  int q;
  const char *e;
  ck_assert_msg (g_file_get_contents (path, &d, &len, NULL), "cannot read %s",
      path);
  end = g_strstr_len (d, len, "end_header\n");
  ck_assert_msg (end != NULL, "%s: no end_header", path);
  hdr = g_strndup (d, end - d);
  ck_assert_msg (g_str_has_prefix (hdr, "ply\nformat binary_little_endian "
          "1.0\n"), "%s: not binary little-endian PLY", path);
  e = strstr (hdr, "element vertex ");
  ck_assert (e && sscanf (e, "element vertex %zu", &nv) == 1);
  ck_assert (strstr (e, "property float x\nproperty float y\n"
          "property float z\n") != NULL);
  q = strstr (e, "property float quality\n") != NULL;
  e = strstr (hdr, "element face ");
  ck_assert (e && sscanf (e, "element face %zu", &nf) == 1);
  ck_assert (strstr (e, "property list uchar int vertex_indices") != NULL);
  vs = q ? 16 : 12;
  off = (size_t) (end - d) + strlen ("end_header\n");
  ck_assert_msg (len == off + nv * vs + nf * 13, "%s: %zu bytes after the "
      "header for %zu vertices and %zu faces", path, (size_t) (len - off), nv,
      nf);
  if (vertices) {
    *vertices = g_new (float, 4 * nv);
    for (i = 0; i < nv; i++) {
      const guint8 *p = (const guint8 *) d + off + i * vs;
      (*vertices)[4 * i] = le_f32 (p);
      (*vertices)[4 * i + 1] = le_f32 (p + 4);
      (*vertices)[4 * i + 2] = le_f32 (p + 8);
      (*vertices)[4 * i + 3] = q ? le_f32 (p + 12) : NAN;
    }
  }
  for (i = 0; i < nf; i++) {
    const guint8 *p = (const guint8 *) d + off + nv * vs + i * 13;
    ck_assert_msg (p[0] == 3, "%s: face %zu is not a triangle", path, i);
    if (faces) {
      if (i == 0)
        *faces = g_new (int32_t, 3 * nf);
      memcpy (*faces + 3 * i, p + 1, 12);
    }
  }
  if (n_vertices)
    *n_vertices = nv;
  if (n_faces)
    *n_faces = nf;
  if (has_quality)
    *has_quality = q;
  g_free (hdr);
  g_free (d);
}

double
clitest_json_number (const char *json, const char *key)
{
  gchar *pat = g_strdup_printf ("\"%s\": ", key);
  const char *p = json ? strstr (json, pat) : NULL;
  char *end;
  double v = NAN;
  if (p) {
    p += strlen (pat);
    v = strtod (p, &end);
    if (end == p)
      v = NAN;
  }
  g_free (pat);
  return v;
}

void
clitest_no_temp_files (const char *dir)
{
  GDir *d = g_dir_open (dir, 0, NULL);
  const gchar *name;
  ck_assert (d != NULL);
  while ((name = g_dir_read_name (d))) {
    gchar *p = g_build_filename (dir, name, NULL);
    ck_assert_msg (!strstr (name, ".tmp"), "temporary file left: %s", p);
    if (g_file_test (p, G_FILE_TEST_IS_DIR))
      clitest_no_temp_files (p);
    g_free (p);
  }
  g_dir_close (d);
}

void
clitest_rmtree (const char *dir)
{
  GDir *d = g_dir_open (dir, 0, NULL);
  const gchar *name;
  if (!d)
    return;
  while ((name = g_dir_read_name (d))) {
    gchar *p = g_build_filename (dir, name, NULL);
    if (g_file_test (p, G_FILE_TEST_IS_DIR) && !g_file_test (p,
            G_FILE_TEST_IS_SYMLINK))
      clitest_rmtree (p);
    else
      g_unlink (p);
    g_free (p);
  }
  g_dir_close (d);
  g_rmdir (dir);
}

int
clitest_reflect101 (int i, int n)
{
  if (n == 1)
    return 0;
  while (i < 0 || i >= n)
    i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

double
clitest_bilateral_error (const float *I, const float *S, int w, int h,
    int radius, double sigma_s, double sigma_r)
{
  double worst = 0;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      double num = 0, den = 0, c = I[y * w + x];
      for (int dy = -radius; dy <= radius; dy++)
        for (int dx = -radius; dx <= radius; dx++) {
          double v, wgt;
          if (dx * dx + dy * dy > radius * radius)
            continue;
          v = I[clitest_reflect101 (y + dy, h) * w
              + clitest_reflect101 (x + dx, w)];
          wgt = exp (-(dx * dx + dy * dy) / (2.0 * sigma_s * sigma_s))
              * exp (-(v - c) * (v - c) / (2.0 * sigma_r * sigma_r));
          num += wgt * v;
          den += wgt;
        }
      worst = fmax (worst, fabs (num / den - S[y * w + x]));
    }
  return worst;
}

float *
clitest_load_npy (const char *dir, const char *name, size_t rows, size_t cols)
{
  gchar *p = clitest_path (dir, name, ".npy");
  float *v = clitest_check_npy (p, rows, cols);
  g_free (p);
  return v;
}

gchar *
clitest_synth_set (const char *tmpl, int count)
{
  gchar *dir = g_dir_make_tmp (tmpl, NULL), *errs = NULL;
  gchar *n = g_strdup_printf ("%d", count);
  int rc;
  ck_assert_msg (dir != NULL, "no temporary folder %s", tmpl);
  rc = clitest_run (NULL, &errs, "skinsynth", "-o", dir, "--size", "40x30",
      "--count", n, "--scene", "mixed", NULL);
  ck_assert_msg (rc == 0, "skinsynth failed: %s", errs);
  g_free (errs);
  g_free (n);
  return dir;
}

void
clitest_drop (gchar * dir)
{
  clitest_rmtree (dir);
  g_free (dir);
}
