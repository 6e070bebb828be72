# tests/eval/: distances, BVH, ICP, and the skincompare tool (against
# MeshLab where it is installed).
core_tests += [['test_meshcmp', files('test_meshcmp.c'), [sr_eval_dep]]]
script_tests += [['skincompare_cli', files('skincompare_cli.sh'), [skincompare]]]
script_tests += [['meshlab_crosscheck', files('meshlab_crosscheck.sh'), [skincompare]]]
