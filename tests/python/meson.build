# tests/python/: the PyGObject example pipelines/palpate.py, run on a photo
# (file source), its printed numbers checked against numpy computations of
# the planes it saved.
script_tests += [['palpate_py', files('palpate_test.sh'),
  [meson.project_source_root() / 'pipelines' / 'palpate.py',
   files('palpate_check.py')]]]
