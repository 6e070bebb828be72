/* bench-bilateral.c: sr_bilateral_simd_f32 against cv::bilateralFilter.
 *
 * 640x480 and 1280x720 textured synthetic frames (ridges plus noise in
 * [0, 1]), the chain's parameters (radius 5 = OpenCV's d 11, sigma-space 2,
 * sigma-range 0.15). Each iteration runs, for both sizes: the SIMD filter
 * (one thread, then rows split over two), OpenCV with its default thread count, OpenCV with sr_cv_threads(1); so
 * load from other processes hits all alike. Prints median and p95 of wall
 * time and median process CPU time per frame, and the ratios to OpenCV.
 *
 * Usage: bench-bilateral [-n ITERATIONS] [-r RADIUS] [-s SIGMA_SPACE]
 *                        [-g SIGMA_RANGE] [-i generic|avx2|avx512f] [-c CSV]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "pre/bilateral_simd.h"
#include "common/cvglue.h"
#include "benchutil.h"

enum { M_SIMD, M_SIMD2, M_CV, M_CV1, N_METHODS };
static const char *const method_names[N_METHODS] = {
  "simd", "simd-2thr", "opencv", "opencv-1thr"
};

int
main (int argc, char **argv)
{
  static const int sizes[][2] = { {640, 480}, {1280, 720} };
  enum { N_SIZES = 2 };
  int iters = 40, radius = 5, opt, cv_default;
  double ss = 2.0, sr = 0.15;
  const char *csv = NULL;
  float *src[N_SIZES], *out[N_SIZES][N_METHODS];
  double *wall[N_SIZES][N_METHODS], *cpu[N_SIZES][N_METHODS];
  double med[N_SIZES][N_METHODS], cmed[N_SIZES][N_METHODS];
  FILE *fc = NULL;

  while ((opt = getopt (argc, argv, "n:r:s:g:i:c:h")) != -1) {
    switch (opt) {
      case 'n':
        iters = atoi (optarg);
        break;
      case 'r':
        radius = atoi (optarg);
        break;
      case 's':
        ss = atof (optarg);
        break;
      case 'g':
        sr = atof (optarg);
        break;
      case 'c':
        csv = optarg;
        break;
      case 'i':
        if (sr_bilateral_simd_set_isa (optarg) != 0) {
          fprintf (stderr, "bench-bilateral: code path '%s' is not "
              "available on this CPU\n", optarg);
          return 2;
        }
        break;
      default:
        fprintf (stderr, "usage: %s [-n ITERATIONS] [-r RADIUS] "
            "[-s SIGMA_SPACE] [-g SIGMA_RANGE] [-i ISA] [-c CSV]\n", argv[0]);
        return opt == 'h' ? 0 : 2;
    }
  }
  if (iters < 1 || radius < 0 || !(ss > 0) || !(sr > 0)) {
    fprintf (stderr, "bench-bilateral: iterations >= 1, radius >= 0 and "
        "sigmas > 0 please\n");
    return 2;
  }
  cv_default = sr_cv_threads (-1);

  for (int s = 0; s < N_SIZES; s++) {
    const int w = sizes[s][0], h = sizes[s][1];
    unsigned rng = 12345u;
    src[s] = malloc (sizeof (float) * w * h);
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++) {
        double v = 0.5 + 0.3 * sin (0.21 * x + 0.07 * y) * cos (0.13 * y);
        rng = rng * 1664525u + 1013904223u;
        v += 0.1 * ((rng >> 8) / 16777216.0 - 0.5);
        src[s][y * w + x] = (float) v;
      }
    for (int m = 0; m < N_METHODS; m++) {
      out[s][m] = malloc (sizeof (float) * w * h);
      wall[s][m] = malloc (sizeof (double) * iters);
      cpu[s][m] = malloc (sizeof (double) * iters);
    }
  }

  /* one untimed warm-up round (caches, thread pools), then the runs */
  for (int it = -1; it < iters; it++)
    for (int s = 0; s < N_SIZES; s++)
      for (int m = 0; m < N_METHODS; m++) {
        const int w = sizes[s][0], h = sizes[s][1];
        double t0, c0, t1, c1;
        int rc;
        if (m == M_CV)
          sr_cv_threads (cv_default);
        else if (m == M_CV1)
          sr_cv_threads (1);
        t0 = sr_bench_now_ms ();
        c0 = sr_bench_process_cpu_ms ();
        if (m == M_SIMD)
          rc = sr_bilateral_simd_f32 (src[s], out[s][m], w, h, radius, ss,
              sr);
        else if (m == M_SIMD2)
          rc = sr_bilateral_simd_f32_threads (src[s], out[s][m], w, h,
              radius, ss, sr, 2);
        else
          rc = sr_cv_bilateral_f32 (src[s], sizeof (float) * w, out[s][m],
              sizeof (float) * w, w, h, radius, sr, ss);
        c1 = sr_bench_process_cpu_ms ();
        t1 = sr_bench_now_ms ();
        if (rc != 0) {
          fprintf (stderr, "bench-bilateral: %s failed (%d) at %dx%d\n",
              method_names[m], rc, w, h);
          return 1;
        }
        if (it >= 0) {
          wall[s][m][it] = t1 - t0;
          cpu[s][m][it] = c1 - c0;
        }
      }
  sr_cv_threads (cv_default);

  if (csv && !(fc = fopen (csv, "w"))) {
    fprintf (stderr, "bench-bilateral: cannot write %s\n", csv);
    return 1;
  }
  if (fc)
    fprintf (fc, "width,height,method,median_ms,p95_ms,cpu_median_ms,"
        "ratio_to_opencv,cpu_ratio_to_opencv\n");
  printf ("bilateral r=%d sigma-space %g sigma-range %g, %d iterations, "
      "simd path %s, OpenCV default threads %d\n", radius, ss, sr, iters,
      sr_bilateral_simd_isa (), cv_default);
  printf ("%-10s %-12s %9s %9s %9s %9s %9s\n", "size", "method", "median",
      "p95", "cpu-med", "x opencv", "cpu x cv");
  for (int s = 0; s < N_SIZES; s++) {
    const int w = sizes[s][0], h = sizes[s][1];
    double p95[N_METHODS], dmax = 0;
    for (int m = 0; m < N_METHODS; m++) {
      cmed[s][m] = sr_bench_median (cpu[s][m], (size_t) iters);
      p95[m] = sr_bench_quantile (wall[s][m], (size_t) iters, 0.95);
      med[s][m] = sr_bench_median (wall[s][m], (size_t) iters);
    }
    for (int m = 0; m < N_METHODS; m++) {
      char sz[32];
      snprintf (sz, sizeof sz, "%dx%d", w, h);
      printf ("%-10s %-12s %8.2fms %8.2fms %8.2fms %9.3f %9.3f\n", sz,
          method_names[m], med[s][m], p95[m], cmed[s][m],
          med[s][m] / med[s][M_CV], cmed[s][m] / cmed[s][M_CV]);
      if (fc)
        fprintf (fc, "%d,%d,%s,%.4f,%.4f,%.4f,%.4f,%.4f\n", w, h,
            method_names[m], med[s][m], p95[m], cmed[s][m],
            med[s][m] / med[s][M_CV], cmed[s][m] / cmed[s][M_CV]);
    }
    for (int i = 0; i < w * h; i++)
      dmax = fmax (dmax, fabs (out[s][M_SIMD][i] - out[s][M_CV][i]));
    printf ("%-10s max |simd - opencv| = %.3g\n", "", dmax);
  }
  if (fc)
    fclose (fc);
  for (int s = 0; s < N_SIZES; s++) {
    free (src[s]);
    for (int m = 0; m < N_METHODS; m++) {
      free (out[s][m]);
      free (wall[s][m]);
      free (cpu[s][m]);
    }
  }
  return 0;
}
