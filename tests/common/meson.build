# tests/common/: the OpenCV glue, the status type and the grid helpers.
core_tests += [['test_cvglue', files('test_cvglue.c'), [sr_common_dep]]]
