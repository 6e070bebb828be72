# tests/simd/: the SIMD bilateral filter against direct sums. Owner: simd.
core_tests += [['test_bilateral_simd', files('test_bilateral_simd.c'),
  [sr_bilateral_simd_dep, sr_pre_dep]]]
