# tests/annotate/: the annotated roughness frame.
core_tests += [['test_annotate', files('test_annotate.c'), [sr_annotate_dep]]]
