# tests/rough/: curvature, roughness, statistics, annotation (core), the
# roughness element (GstHarness) and the pipelines/ scripts.
core_tests += [['test_rough_curvature', files('test_rough_curvature.c'), [sr_rough_dep]]]
core_tests += [['test_rough_stats', files('test_rough_stats.c'), [sr_rough_dep]]]
core_tests += [['test_rough_annotate', files('test_rough_annotate.c'), [sr_annotate_dep]]]
element_tests += [['test_rough_element', files('test_rough_element.c'), [gstvideo_dep]]]
script_tests += [['pipeline_rough', files('pipeline_rough.sh'), []]]
