/* sfgtest.h: what the surface-from-gradients tests (test_dgp.c,
 * test_sfgblend.c) share for their references. */
#ifndef SR_TESTS_SFGTEST_H
#define SR_TESTS_SFGTEST_H

/* The connected parts of a w x h facet grid whose valid facets (finite gx
 * and gy) touch when they share a vertex (8-connected), by flood fill:
 * vcomp[v], for each of the (w + 1) (h + 1) vertices, is the part of the
 * valid facets at v (-1 where there is none). Returns the number of
 * parts. */
int sfgtest_vertex_parts (int w, int h, const float *gx, const float *gy,
    int *vcomp);

#endif
