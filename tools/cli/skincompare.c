/* skincompare: distances and roughness between two meshes, as the study's
 * Experiment I measures a reconstruction against ground truth (MeshLab's
 * Hausdorff filter after ICP). Prints one JSON object; see --help. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "rough/curvature.h"
#include "io/fileio.h"
#include "eval/hausdorff.h"
#include "eval/icp.h"
#include "io/mesh.h"
#include "io/obj.h"
#include "io/ply.h"
#include "rough/roughness.h"

static const char help_text[] =
    "NAME\n"
    "    skincompare - compare two surface meshes: vertex-to-surface\n"
    "    distances and roughness\n"
    "\n"
    "SYNOPSIS\n"
    "    skincompare A B [--align none|icp] [--scale] [--help]\n"
    "\n"
    "DESCRIPTION\n"
    "    Reads the meshes A and B (PLY, ascii or binary, or Wavefront OBJ;\n"
    "    the format is told by the content, then by the extension) and\n"
    "    prints one JSON object on standard output.\n"
    "\n"
    "    For every vertex of A the exact distance to the nearest point of\n"
    "    B's triangles is found (through a bounding-volume hierarchy), and\n"
    "    the other way round. These are the numbers MeshLab's \"Hausdorff\n"
    "    Distance\" filter reports with vertex sampling (with its MaxDist\n"
    "    set large enough to keep every sample).\n"
    "\n"
    "    Roughness: the mean and population variance of the PLY vertex\n"
    "    property \"quality\" (skinrough writes the roughness R there), over\n"
    "    the vertices where it is a finite number. A mesh without quality\n"
    "    (an OBJ, or a PLY without it) that is a skinrough height-grid mesh\n"
    "    (vertices on a square lattice, each cell split (x,y)-(x+1,y)-\n"
    "    (x+1,y+1) and (x,y)-(x+1,y+1)-(x,y+1)) gets R computed as skinrough\n"
    "    does: angle-deficit curvature (eq. 17), cotangent Laplacian\n"
    "    (eqs. 18-19). Any other mesh reports null, and rerr is then null.\n"
    "\n"
    "OPTIONS\n"
    "    --align none\n"
    "        Compare the meshes as they are (the default).\n"
    "    --align icp\n"
    "        First move A onto B: centroids matched, then point-to-plane ICP\n"
    "        (A's vertices against the nearest points and normals of B's\n"
    "        triangles). Stops when the point-to-plane RMS changes by less\n"
    "        than 1e-6 of its value, when the step becomes negligible, or\n"
    "        after 100 iterations. Distances are then measured from the\n"
    "        moved A.\n"
    "    --scale\n"
    "        With --align icp, also estimate a uniform scale (the study's\n"
    "        rescaling step): A is moved by x -> s R x + t.\n"
    "    -h, --help\n"
    "        Print this text and exit.\n"
    "\n"
    "OUTPUT\n"
    "    a, b            {file, vertices, triangles, has_quality}\n"
    "    a_to_b, b_to_a  {max, mean, rms, min}: distances from the vertices\n"
    "                    of one mesh to the other's triangles, in the\n"
    "                    meshes' length unit\n"
    "    hausdorff       the larger of the two max values\n"
    "    a_roughness, b_roughness  {mean, variance, source}: source is\n"
    "                    \"quality\", \"computed\" or \"none\"\n"
    "    rerr            |mean roughness of A - mean roughness of B|\n"
    "    align           \"none\" or \"icp\"\n"
    "    With --align icp also:\n"
    "    transform       4x4 row-major matrix taking A onto B\n"
    "    scale           s (1 without --scale)\n"
    "    iterations      ICP iterations run\n"
    "    icp_converged   true if a tolerance stopped it (not the cap)\n"
    "    icp_rms         point-to-plane RMS of the last pairing\n"
    "\n"
    "EXIT STATUS\n"
    "    0 on success; 1 if a file is missing, unreadable, malformed or has\n"
    "    no triangles (the reason is printed on standard error); 2 for a\n"
    "    wrong command line.\n"
    "\n"
    "EXAMPLE\n"
    "    skincompare truth.ply out/mesh.ply --align icp\n";

static void
usage_error (const char *msg)
{
  fprintf (stderr, "skincompare: %s\n"
      "usage: skincompare A B [--align none|icp] [--scale] [--help]\n", msg);
  exit (2);
}

static int
has_ext (const char *path, const char *ext)
{
  size_t n = strlen (path), e = strlen (ext);
  return n >= e && strcasecmp (path + n - e, ext) == 0;
}

static int
load_mesh (const char *path, SrMesh * m, char *err, size_t errlen)
{
  uint8_t *buf;
  size_t len;
  int rc = sr_io_read_file (path, &buf, &len, err, errlen);
  const char *fmt;

  if (rc != SR_IO_OK)
    return rc;
  if (len >= 4 && memcmp (buf, "ply", 3) == 0 && (buf[3] == '\n'
          || buf[3] == '\r')) {
    fmt = "PLY";
    rc = sr_ply_parse (buf, len, m, err, errlen);
  } else if (has_ext (path, ".ply")) {
    fmt = "PLY";
    rc = sr_io_fail (err, errlen, SR_IO_ERR_FORMAT,
        "not a PLY file (the first line is not 'ply')");
  } else {
    fmt = "OBJ";
    rc = sr_obj_parse (buf, len, m, err, errlen);
  }
  free (buf);
  if (rc == SR_IO_OK && m->n_triangles == 0) {
    sr_mesh_clear (m);
    rc = sr_io_fail (err, errlen, SR_IO_ERR_FORMAT,
        "the %s mesh has no triangles (faces)", fmt);
  }
  if (rc != SR_IO_OK) {
    char tmp[600];
    snprintf (tmp, sizeof (tmp), "%s: %s", path, err);
    snprintf (err, errlen, "%s", tmp);
  }
  return rc;
}

static void
print_num (double v)
{
  if (isfinite (v))
    printf ("%.10g", v);
  else
    printf ("null");
}

static void
print_str (const char *s)
{
  putchar ('"');
  for (; *s; s++) {
    unsigned char c = (unsigned char) *s;
    if (c == '"' || c == '\\')
      printf ("\\%c", c);
    else if (c < 0x20)
      printf ("\\u%04x", c);
    else
      putchar (c);
  }
  putchar ('"');
}

static void
print_stats (const char *name, const SrDistanceStats * s)
{
  printf ("  \"%s\": {\"max\": ", name);
  print_num (s->max);
  printf (", \"mean\": ");
  print_num (s->mean);
  printf (", \"rms\": ");
  print_num (s->rms);
  printf (", \"min\": ");
  print_num (s->min);
  printf ("},\n");
}

/* Mean and population variance of the n finite values among v. */
static void
mean_var (const double *v, size_t n, double *mean, double *var)
{
  double s = 0, s2 = 0, mu;
  size_t i, k = 0;
  *mean = *var = NAN;
  for (i = 0; i < n; i++)
    if (isfinite (v[i])) {
      s += v[i];
      k++;
    }
  if (k == 0)
    return;
  mu = s / (double) k;
  for (i = 0; i < n; i++)
    if (isfinite (v[i]))
      s2 += (v[i] - mu) * (v[i] - mu);
  *mean = mu;
  *var = s2 / (double) k;
}

/* Roughness statistics of a mesh: from its vertex quality when it has one,
 * else computed when it is a grid mesh; the source is returned. */
static const char *
roughness_stats (const SrMesh * m, double *mean, double *var)
{
  float *z = NULL;
  int w, h;
  double p;
  *mean = *var = NAN;
  if (m->quality) {
    double *q = malloc ((m->n_vertices ? m->n_vertices : 1) * sizeof (double));
    size_t i;
    if (!q)
      return "none";
    for (i = 0; i < m->n_vertices; i++)
      q[i] = m->quality[i];
    mean_var (q, m->n_vertices, mean, var);
    free (q);
    return "quality";
  }
  if (sr_mesh_to_grid (m, &z, &w, &h, &p, NULL) == 0) {
    size_t n = (size_t) w * (size_t) h;
    SrMeshWork *mw = sr_mesh_work_new (w, h);
    double *K = malloc (n * sizeof (double)), *R = malloc (n * sizeof (double));
    const char *src = "none";
    if (mw && K && R && sr_angle_deficit (mw, z, (size_t) w, p, K) == 0 &&
        sr_cotan_roughness (mw, K, R) == 0) {
      mean_var (R, n, mean, var);
      src = "computed";
    }
    if (mw)
      sr_mesh_work_free (mw);
    free (K);
    free (R);
    free (z);
    return src;
  }
  return "none";
}

static void
print_mesh_info (const char *name, const char *path, const SrMesh * m)
{
  printf ("  \"%s\": {\"file\": ", name);
  print_str (path);
  printf (", \"vertices\": %zu, \"triangles\": %zu, \"has_quality\": %s},\n",
      m->n_vertices, m->n_triangles, m->quality ? "true" : "false");
}

int
main (int argc, char **argv)
{
  const char *paths[2] = { NULL, NULL };
  int npaths = 0, icp = 0, scale = 0, i;
  SrMesh a, b;
  SrDistanceStats ab, ba;
  SrIcpParams ip;
  SrIcpResult ir;
  char err[1024];
  double ma, va, mb, vb;
  const char *src_a, *src_b;

  for (i = 1; i < argc; i++) {
    const char *s = argv[i];
    if (strcmp (s, "-h") == 0 || strcmp (s, "--help") == 0) {
      fputs (help_text, stdout);
      return 0;
    } else if (strcmp (s, "--align") == 0 || strncmp (s, "--align=", 8) == 0) {
      const char *v = s[7] == '=' ? s + 8 : (i + 1 < argc ? argv[++i] : NULL);
      if (!v)
        usage_error ("--align needs a value: none or icp");
      if (strcmp (v, "none") == 0)
        icp = 0;
      else if (strcmp (v, "icp") == 0)
        icp = 1;
      else
        usage_error ("--align must be none or icp");
    } else if (strcmp (s, "--scale") == 0) {
      scale = 1;
    } else if (s[0] == '-' && s[1] != 0) {
      char msg[256];
      snprintf (msg, sizeof (msg), "unknown option '%s'", s);
      usage_error (msg);
    } else {
      if (npaths >= 2)
        usage_error ("give exactly two mesh files");
      paths[npaths++] = s;
    }
  }
  if (npaths != 2)
    usage_error ("give exactly two mesh files");
  if (scale && !icp)
    usage_error ("--scale applies only with --align icp");

  if (load_mesh (paths[0], &a, err, sizeof (err)) != SR_IO_OK) {
    fprintf (stderr, "skincompare: %s\n", err);
    return 1;
  }
  if (load_mesh (paths[1], &b, err, sizeof (err)) != SR_IO_OK) {
    fprintf (stderr, "skincompare: %s\n", err);
    sr_mesh_clear (&a);
    return 1;
  }
  src_a = roughness_stats (&a, &ma, &va);
  src_b = roughness_stats (&b, &mb, &vb);
  if (icp) {
    sr_icp_params_init (&ip);
    ip.estimate_scale = scale;
    if (sr_icp_align (&a, &b, &ip, &ir, err, sizeof (err)) != SR_IO_OK) {
      fprintf (stderr, "skincompare: ICP failed: %s\n", err);
      sr_mesh_clear (&a);
      sr_mesh_clear (&b);
      return 1;
    }
    sr_icp_apply (&ir, &a);
  }
  if (sr_hausdorff (&a, &b, &ab, &ba, err, sizeof (err)) != SR_IO_OK) {
    fprintf (stderr, "skincompare: %s\n", err);
    sr_mesh_clear (&a);
    sr_mesh_clear (&b);
    return 1;
  }

  printf ("{\n");
  print_mesh_info ("a", paths[0], &a);
  print_mesh_info ("b", paths[1], &b);
  printf ("  \"align\": \"%s\",\n", icp ? "icp" : "none");
  print_stats ("a_to_b", &ab);
  print_stats ("b_to_a", &ba);
  printf ("  \"hausdorff\": ");
  print_num (ab.max > ba.max ? ab.max : ba.max);
  printf (",\n  \"a_roughness\": {\"mean\": ");
  print_num (ma);
  printf (", \"variance\": ");
  print_num (va);
  printf (", \"source\": \"%s\"},\n  \"b_roughness\": {\"mean\": ", src_a);
  print_num (mb);
  printf (", \"variance\": ");
  print_num (vb);
  printf (", \"source\": \"%s\"},\n  \"rerr\": ", src_b);
  print_num (fabs (ma - mb));
  if (icp) {
    int r;
    printf (",\n  \"transform\": [");
    for (r = 0; r < 3; r++) {
      printf ("[");
      print_num (ir.s * ir.R[3 * r]);
      printf (", ");
      print_num (ir.s * ir.R[3 * r + 1]);
      printf (", ");
      print_num (ir.s * ir.R[3 * r + 2]);
      printf (", ");
      print_num (ir.t[r]);
      printf ("], ");
    }
    printf ("[0, 0, 0, 1]],\n  \"scale\": ");
    print_num (ir.s);
    printf (",\n  \"iterations\": %d,\n  \"icp_converged\": %s,\n"
        "  \"icp_rms\": ", ir.iterations, ir.converged ? "true" : "false");
    print_num (ir.rms_plane);
  }
  printf ("\n}\n");
  sr_mesh_clear (&a);
  sr_mesh_clear (&b);
  if (fflush (stdout) != 0 || ferror (stdout)) {
    fprintf (stderr, "skincompare: cannot write the result\n");
    return 1;
  }
  return 0;
}
