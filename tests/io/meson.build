# tests/io/: file formats (npy, ply, obj), the grid mesh, distances, ICP,
# the skincompare tool, and the short deterministic fuzz runs.
core_tests += [['test_npy', files('test_npy.c'), [sr_io_dep]]]
core_tests += [['test_meshio', files('test_meshio.c'), [sr_io_dep]]]
core_tests += [['test_meshcmp', files('test_meshcmp.c'), [sr_meshcmp_dep]]]
script_tests += [['skincompare_cli', files('skincompare_cli.sh'), [skincompare]]]

# Fuzz targets (tests/fuzz/): with the standalone driver they run in the
# normal suite as short deterministic runs (corpus + 20000 mutated inputs).
fuzz_dir = meson.project_source_root() / 'tests' / 'fuzz'
fuzz_targets = [
  ['ply', files('../fuzz/fuzz_ply.c')],
  ['obj', files('../fuzz/fuzz_obj.c')],
  ['npy', files('../fuzz/fuzz_npy.c')],
]
foreach f : fuzz_targets
  drv = executable('fuzz_' + f[0] + '_driver', [f[1], files('../fuzz/driver.c')],
    dependencies : [sr_io_dep])
  test('fuzz_' + f[0] + '_short', drv,
    args : [fuzz_dir / 'corpus' / f[0], '20000', '1'],
    env : test_env, timeout : 300, suite : 'fuzz')
endforeach

# -Dfuzzing=true (with CC=clang): real libFuzzer binaries, the readers
# compiled into each with the fuzzer, AddressSanitizer and UBSan.
if get_option('fuzzing')
  if cc.get_id() != 'clang'
    error('-Dfuzzing=true needs clang: ' +
      'CC=clang CXX=clang++ meson setup build-fuzz -Dfuzzing=true')
  endif
  fuzz_flags = ['-fsanitize=fuzzer,address,undefined',
    '-fno-sanitize-recover=undefined', '-fno-omit-frame-pointer', '-g']
  foreach f : fuzz_targets
    executable('fuzz_' + f[0], [f[1]] + sr_io_sources,
      include_directories : core_inc, c_args : fuzz_flags,
      link_args : fuzz_flags, dependencies : [m_dep])
  endforeach
endif
script_tests += [['meshlab_crosscheck', files('meshlab_crosscheck.sh'), [skincompare]]]
