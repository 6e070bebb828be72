# tests/sfg/: surface from gradients (core/dgp.c, fc.c, poisson.c; the
# sfgblend element).
core_tests += [['test_dgp', files('test_dgp.c'), [sr_sfg_dep, lapack_dep]]]
element_tests += [['test_sfgblend', files('test_sfgblend.c'), []]]
core_tests += [['test_dgp_alloc', files('test_dgp_alloc.c'), [sr_sfg_dep]]]
