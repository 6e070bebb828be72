# tests/pre/: grey conversion, stretch, bilateral (direct, OpenCV, SIMD),
# Sobel in core; the skinstretch, bilateral and sobelgrad elements.
core_tests += [['test_pre_core', files('test_pre_core.c'), [sr_pre_dep]]]
core_tests += [['test_bilateral_simd', files('test_bilateral_simd.c'), [sr_pre_dep]]]
element_tests += [['test_pre_elements', files('test_pre_elements.c'), []]]
element_tests += [['test_pre_pipeline', files('test_pre_pipeline.c'), []]]
script_tests += [['pre_pipeline_png', files('pipeline_png.sh'), []]]
