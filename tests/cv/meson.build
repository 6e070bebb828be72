sr_cv_dep = declare_dependency(link_with : sr_cv_lib, include_directories : core_inc)
core_tests += [['test_cvglue', files('test_cvglue.c'), [sr_cv_dep, opencv_dep]]]
