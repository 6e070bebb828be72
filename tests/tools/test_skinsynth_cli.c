/* test_skinsynth_cli.c: the skinsynth tool — the files it writes (NumPy
 * and PLY headers read here by hand), determinism, motion frames, lesions
 * rougher than the skin around them in the ground truth, bad command
 * lines. */
#include <check.h>
#include "checkutil.h"
#include <glib.h>
#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clitest.h"

START_TEST (test_writes_files)
{
  gchar *dir = g_dir_make_tmp ("skinsynth-XXXXXX", NULL);
  gchar *out = NULL, *errs = NULL, *json;
  int rc = clitest_run (&out, &errs, "skinsynth", "-o", dir, "--count", "2",
      "--size", "40x30", "--scene", "mixed", NULL);
  const char *names[] = { "sample-0000", "sample-0001" };
  int i;
  ck_assert_msg (rc == 0, "skinsynth failed (%d): %s", rc, errs);
  for (i = 0; i < 2; i++) {
    gchar *p;
    size_t vn = 0, fn = 0;
    p = clitest_path (dir, names[i], ".height.npy");
    g_free (clitest_check_npy (p, 31, 41));
    g_free (p);
    p = clitest_path (dir, names[i], ".curvature.npy");
    g_free (clitest_check_npy (p, 31, 41));
    g_free (p);
    p = clitest_path (dir, names[i], ".roughness.npy");
    g_free (clitest_check_npy (p, 31, 41));
    g_free (p);
    p = clitest_path (dir, names[i], ".ply");
    clitest_ply_counts (p, &vn, &fn, NULL, NULL, NULL);
    ck_assert_uint_eq (vn, 41 * 31);
    ck_assert_uint_eq (fn, 2 * 40 * 30);
    g_free (p);
    p = clitest_path (dir, names[i], ".png");
    ck_assert (clitest_file_size (p) > 100);
    g_free (p);
    p = clitest_path (dir, names[i], ".json");
    json = clitest_slurp (p);
    ck_assert_msg (json != NULL, "no %s", p);
    ck_assert (strstr (json, "\"seed\": ") != NULL);
    ck_assert (strstr (json, "\"lesions\": [") != NULL);
    ck_assert (strstr (json, "\"roi\": [") != NULL);
    ck_assert (strstr (json, "\"ground_truth\": {") != NULL);
    ck_assert_int_eq ((int) clitest_json_number (json, "seed"), 1 + i);
    ck_assert_int_eq ((int) clitest_json_number (json, "width"), 40);
    g_free (json);
    g_free (p);
  }
  json = clitest_path (dir, "index", ".json");
  ck_assert (clitest_file_size (json) > 0);
  g_free (json);
  json = clitest_path (dir, "samples", ".csv");
  {
    gchar *csv = clitest_slurp (json);
    ck_assert (csv != NULL);
    ck_assert (g_str_has_prefix (csv, "name,seed,frame,scene,form,"));
    ck_assert (strstr (csv, "\nsample-0001,2,0,mixed,dome,") != NULL);
    g_free (csv);
  }
  g_free (json);
  clitest_no_temp_files (dir);
  clitest_drop (dir);
  g_free (out);
  g_free (errs);
}
END_TEST

START_TEST (test_deterministic_and_motion)
{
  gchar *a = g_dir_make_tmp ("skinsynth-XXXXXX", NULL);
  gchar *b = g_dir_make_tmp ("skinsynth-XXXXXX", NULL);
  gchar *pa, *pb, *da, *db, *p1, *d1;
  gsize la, lb, l1;
  ck_assert_int_eq (clitest_run (NULL, NULL, "skinsynth", "-o", a, "--seed",
          "5", "--size", "48x32", "--frames", "2", "--motion", "handheld",
          NULL), 0);
  ck_assert_int_eq (clitest_run (NULL, NULL, "skinsynth", "-o", b, "--seed",
          "5", "--size", "48x32", "--frames", "2", "--motion", "handheld",
          NULL), 0);
  pa = clitest_path (a, "sample-0000-frame-000000", ".height.npy");
  pb = clitest_path (b, "sample-0000-frame-000000", ".height.npy");
  p1 = clitest_path (a, "sample-0000-frame-000001", ".height.npy");
  ck_assert (g_file_get_contents (pa, &da, &la, NULL));
  ck_assert (g_file_get_contents (pb, &db, &lb, NULL));
  ck_assert (g_file_get_contents (p1, &d1, &l1, NULL));
  ck_assert (la == lb && memcmp (da, db, la) == 0);
  ck_assert (la == l1 && memcmp (da, d1, la) != 0);
  g_free (da);
  g_free (db);
  g_free (d1);
  g_free (pa);
  g_free (pb);
  g_free (p1);
  clitest_drop (a);
  clitest_drop (b);
}
END_TEST

/* The model's promise: lesions are rougher than skin. Over several seeds
 * the ground-truth roughness mean inside each plaque's rectangle exceeds
 * the whole frame's. */
START_TEST (test_lesions_rougher)
{
  gchar *dir = g_dir_make_tmp ("skinsynth-XXXXXX", NULL);
  int i, rougher = 0;
  ck_assert_int_eq (clitest_run (NULL, NULL, "skinsynth", "-o", dir,
          "--count", "4", "--size", "128x96", "--scene", "plaque", NULL), 0);
  for (i = 0; i < 4; i++) {
    gchar name[32], *p, *json, *les;
    double whole, roi;
    g_snprintf (name, sizeof name, "sample-%04d", i);
    p = clitest_path (dir, name, ".json");
    json = clitest_slurp (p);
    ck_assert (json != NULL);
    les = strstr (json, "\"lesions\"");
    ck_assert (les != NULL);
    roi = clitest_json_number (les, "roi_mean");
    whole = clitest_json_number (strstr (json, "\"ground_truth\""), "mean");
    ck_assert (isfinite (roi) && isfinite (whole));
    rougher += roi > 1.5 * whole;
    g_free (json);
    g_free (p);
  }
  ck_assert_int_eq (rougher, 4);
  clitest_drop (dir);
}
END_TEST

/* The newer scenes and options: lesion kinds and site in the JSON, and the
 * documented grey/height correlation: high where the method's assumption
 * holds (uniform albedo, strong relief term, flat form), lower with
 * pigmented lesions. */
START_TEST (test_scenes_and_options)
{
  static const struct {
    const char *scene, *kind;
  } cases[] = { {"psoriasis", "\"scaly\""}, {"wrinkled", "\"wrinkled\""},
  {"plaque", "\"plaque\""}, {"papule", "\"papule\""}
  };
  guint i;
  double r_holds = 0, r_pigment = 0;
  for (i = 0; i < G_N_ELEMENTS (cases); i++) {
    gchar *dir = g_dir_make_tmp ("skinsynth-XXXXXX", NULL), *p, *json;
    ck_assert_int_eq (clitest_run (NULL, NULL, "skinsynth", "-o", dir,
            "--size", "160x120", "--seed", "4", "--scene", cases[i].scene,
            "--site", "cheek", "--hairs", "0", "--lesion-pigment", "0",
            "--relief", "0.15", "--form", "flat", NULL), 0);
    p = clitest_path (dir, "sample-0000", ".json");
    json = clitest_slurp (p);
    ck_assert (json != NULL);
    ck_assert_msg (strstr (json, cases[i].kind) != NULL, "%s: no kind %s",
        cases[i].scene, cases[i].kind);
    ck_assert (strstr (json, "\"site\": \"cheek\"") != NULL);
    r_holds = clitest_json_number (json, "grey_height_correlation");
    ck_assert_msg (r_holds > 0.9 && r_holds <= 1, "%s: r = %g",
        cases[i].scene, r_holds);
    g_free (json);
    g_free (p);
    clitest_drop (dir);
  }
  {
    gchar *dir = g_dir_make_tmp ("skinsynth-XXXXXX", NULL), *p, *json;
    ck_assert_int_eq (clitest_run (NULL, NULL, "skinsynth", "-o", dir,
            "--size", "160x120", "--seed", "4", "--scene", "psoriasis", NULL),
        0);
    p = clitest_path (dir, "sample-0000", ".json");
    json = clitest_slurp (p);
    r_pigment = clitest_json_number (json, "grey_height_correlation");
    ck_assert_msg (r_pigment < r_holds - 0.1, "pigmented r = %g, uniform "
        "albedo r = %g", r_pigment, r_holds);
    g_free (json);
    g_free (p);
    clitest_drop (dir);
  }
}
END_TEST

START_TEST (test_bad_command_lines)
{
  gchar *errs = NULL;
  ck_assert_int_eq (clitest_run (NULL, &errs, "skinsynth", "-o", "/tmp/x",
          "--size", "0x5", NULL), 2);
  ck_assert (strstr (errs, "--size") != NULL);
  g_free (errs);
  ck_assert_int_eq (clitest_run (NULL, &errs, "skinsynth", NULL), 2);
  ck_assert (strstr (errs, "-o DIR") != NULL);
  g_free (errs);
  ck_assert_int_eq (clitest_run (NULL, &errs, "skinsynth", "-o", "/tmp/x",
          "--scene", "warts", NULL), 2);
  ck_assert (strstr (errs, "warts") != NULL);
  g_free (errs);
  ck_assert_int_eq (clitest_run (NULL, &errs, "skinsynth", "-o", "/tmp/x",
          "--site", "elbow", NULL), 2);
  ck_assert (strstr (errs, "--site") && strstr (errs, "elbow"));
  g_free (errs);
  ck_assert_int_eq (clitest_run (NULL, &errs, "skinsynth", "-o", "/tmp/x",
          "--lesion-pigment", "2", NULL), 2);
  ck_assert (strstr (errs, "--lesion-pigment") != NULL);
  g_free (errs);
  ck_assert_int_eq (clitest_run (NULL, &errs, "skinsynth", "-o",
          "/proc/no-such/dir", NULL), 1);
  ck_assert (strstr (errs, "/proc/no-such/dir") != NULL);
  g_free (errs);
  {
    gchar *out = NULL;
    ck_assert_int_eq (clitest_run (&out, NULL, "skinsynth", "--help", NULL),
        0);
    ck_assert (strstr (out, "SYNOPSIS") && strstr (out, "EXIT STATUS"));
    g_free (out);
  }
}
END_TEST

SR_CHECK_MAIN ("skinsynth", "cli", 120, test_writes_files,
    test_deterministic_and_motion, test_lesions_rougher,
    test_scenes_and_options, test_bad_command_lines)
