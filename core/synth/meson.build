# synth/: synthetic skin height fields with ground truth, and their rendering
# under the documented light model (docs/synthetic-skin.md).
sr_synth_lib = static_library('sr_synth', files('synth.c'),
  include_directories : core_inc, dependencies : [sr_common_dep], pic : true)
sr_synth_dep = declare_dependency(link_with : sr_synth_lib,
  include_directories : core_inc, dependencies : [sr_common_dep])
