/* driver.c: runs a libFuzzer target without libFuzzer, so the normal test
 * suite (gcc, no sanitizer runtime needed) exercises the same targets.
 *
 *   fuzz_X_driver CORPUS_DIR [MUTATIONS] [SEED]
 *
 * Feeds every file of CORPUS_DIR (in name order), then MUTATIONS inputs
 * (default 5000) made from them by a deterministic mutator (seeded by SEED,
 * default 1): bit flips, byte changes, insertions and deletions, block
 * copies, truncation, splices of two files, and tokens that readers find
 * hard (huge counts, negative numbers, NaN, header keywords). Each input is
 * an exactly sized heap block, so an over-read shows under valgrind or a
 * sanitizer build. A crash or abort fails the test; otherwise the driver
 * prints the counts and exits 0. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput (const uint8_t * data, size_t size);

#define FUZZ_MAX_INPUT 65536

typedef struct {
  uint8_t *d;
  size_t n;
} Blob;

static uint64_t rng_state;

static uint64_t
rnd (void)
{
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static size_t
rnd_below (size_t n)
{
  return n ? (size_t) (rnd () % n) : 0;
}

static const char *const tokens[] = {
  "0", "1", "-1", "3", "255", "256", "65535", "2147483647", "-2147483648",
  "4294967295", "18446744073709551615", "99999999999999999999", "nan",
  "inf", "-inf", "1e308", "1e-320", "0x10", " ", "\n", "\r\n", "\t", "/",
  "//", "#", "\0", "ply\n", "end_header\n", "format ascii 1.0\n",
  "format binary_little_endian 1.0\n", "format binary_big_endian 1.0\n",
  "element vertex ", "element face ", "property float x\n",
  "property list uchar int vertex_indices\n", "property list uint int ",
  "property double ", "v ", "f ", "vt ", "vn ", "-0", "'", "\"", "(", ")",
  ",", "{", "}", ":", "'shape': (", "'descr': '<f4'", "True", "False",
  "\x93NUMPY\x01\x00", "\xff\xff\xff\xff", "\x00\x00\x80\x7f",
};

static int
cmp_names (const void *a, const void *b)
{
  return strcmp (*(char *const *) a, *(char *const *) b);
}

static int
load_corpus (const char *dir, Blob ** out, size_t * n_out)
{
  DIR *d = opendir (dir);
  struct dirent *e;
  char **names = NULL;
  size_t n = 0, cap = 0, i;
  Blob *blobs;

  if (!d) {
    fprintf (stderr, "fuzz driver: cannot open corpus folder '%s'\n", dir);
    return -1;
  }
  while ((e = readdir (d)) != NULL) {
    if (e->d_name[0] == '.')
      continue;
    if (n == cap) {
      cap = cap ? cap * 2 : 32;
      names = realloc (names, cap * sizeof (char *));
    }
    names[n++] = strdup (e->d_name);
  }
  closedir (d);
  qsort (names, n, sizeof (char *), cmp_names);
  blobs = calloc (n ? n : 1, sizeof (Blob));
  for (i = 0; i < n; i++) {
    char path[4096];
    FILE *f;
    snprintf (path, sizeof (path), "%s/%s", dir, names[i]);
    f = fopen (path, "rb");
    blobs[i].d = malloc (FUZZ_MAX_INPUT);
    if (f) {
      blobs[i].n = fread (blobs[i].d, 1, FUZZ_MAX_INPUT, f);
      fclose (f);
    }
    free (names[i]);
  }
  free (names);
  *out = blobs;
  *n_out = n;
  return 0;
}

static void
run_one (const uint8_t * d, size_t n)
{
  /* an exactly sized copy, so reading past the end is an invalid read */
  uint8_t *copy = malloc (n ? n : 1);
  if (n)
    memcpy (copy, d, n);
  LLVMFuzzerTestOneInput (copy, n);
  free (copy);
}

static size_t
mutate (uint8_t * b, size_t n, const Blob * corpus, size_t nc)
{
  int steps = 1 + (int) rnd_below (4), s;
  for (s = 0; s < steps; s++) {
    size_t pos = rnd_below (n + 1), len;
    switch (rnd_below (9)) {
      case 0:                  /* flip a bit */
        if (n)
          b[rnd_below (n)] ^= (uint8_t) (1u << rnd_below (8));
        break;
      case 1:                  /* set a byte */
        if (n)
          b[rnd_below (n)] = (uint8_t) rnd ();
        break;
      case 2:                  /* insert random bytes */
        len = 1 + rnd_below (8);
        if (n + len <= FUZZ_MAX_INPUT) {
          memmove (b + pos + len, b + pos, n - pos);
          for (size_t i = 0; i < len; i++)
            b[pos + i] = (uint8_t) rnd ();
          n += len;
        }
        break;
      case 3:                  /* delete a range */
        if (pos < n) {
          len = 1 + rnd_below (n - pos < 64 ? n - pos : 64);
          memmove (b + pos, b + pos + len, n - pos - len);
          n -= len;
        }
        break;
      case 4:                  /* copy a block over another place */
        if (n > 1) {
          size_t from = rnd_below (n), to = rnd_below (n);
          len = 1 + rnd_below (32);
          if (from + len > n)
            len = n - from;
          if (to + len > n)
            len = n - to;
          memmove (b + to, b + from, len);
        }
        break;
      case 5:                  /* truncate */
        n = rnd_below (n + 1);
        break;
      case 6:                  /* splice the tail of another corpus file */
        if (nc) {
          const Blob *o = &corpus[rnd_below (nc)];
          size_t from = rnd_below (o->n + 1);
          len = o->n - from;
          if (pos + len > FUZZ_MAX_INPUT)
            len = FUZZ_MAX_INPUT - pos;
          memcpy (b + pos, o->d + from, len);
          n = pos + len;
        }
        break;
      default:{                /* insert or overwrite with a token */
        const char *t = tokens[rnd_below (sizeof (tokens) /
                sizeof (tokens[0]))];
        len = t[0] ? strlen (t) : 1;
        if (n + len > FUZZ_MAX_INPUT)
          break;
        if (rnd () & 1) {
          memmove (b + pos + len, b + pos, n - pos);
          n += len;
        } else if (pos + len > n) {
          n = pos + len;
        }
        memcpy (b + pos, t, len);
        break;
      }
    }
  }
  return n;
}

int
main (int argc, char **argv)
{
  Blob *corpus = NULL;
  size_t nc = 0, i;
  long mutations = argc > 2 ? atol (argv[2]) : 5000, k;
  uint8_t *buf;

  if (argc < 2) {
    fprintf (stderr, "usage: %s CORPUS_DIR [MUTATIONS] [SEED]\n", argv[0]);
    return 2;
  }
  rng_state = argc > 3 ? strtoull (argv[3], NULL, 10) : 1;
  if (load_corpus (argv[1], &corpus, &nc) != 0)
    return 2;
  if (nc == 0) {
    fprintf (stderr, "fuzz driver: corpus folder '%s' is empty\n", argv[1]);
    return 2;
  }
  for (i = 0; i < nc; i++)
    run_one (corpus[i].d, corpus[i].n);
  buf = malloc (FUZZ_MAX_INPUT);
  for (k = 0; k < mutations; k++) {
    const Blob *base = &corpus[rnd_below (nc)];
    size_t n;
    memcpy (buf, base->d, base->n);
    n = mutate (buf, base->n, corpus, nc);
    run_one (buf, n);
  }
  printf ("fuzz driver: %zu corpus files and %ld mutated inputs ran clean\n",
      nc, mutations);
  free (buf);
  for (i = 0; i < nc; i++)
    free (corpus[i].d);
  free (corpus);
  return 0;
}
