# annotate/: the annotated roughness frame (colour map, bar, text, ROI box).
sr_annotate_lib = static_library('sr_annotate', files('annotate.c'),
  include_directories : core_inc, dependencies : [sr_common_dep], pic : true)
sr_annotate_dep = declare_dependency(link_with : sr_annotate_lib,
  include_directories : core_inc, dependencies : [sr_common_dep])
