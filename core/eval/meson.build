# eval/: comparing a reconstruction with its ground truth: the nearest-
# triangle BVH, Hausdorff distances as MeshLab reports them, ICP.
sr_eval_lib = static_library('sr_eval', files('bvh.c', 'hausdorff.c', 'icp.c'),
  include_directories : core_inc, dependencies : [sr_io_dep], pic : true)
sr_eval_dep = declare_dependency(link_with : sr_eval_lib,
  include_directories : core_inc, dependencies : [sr_io_dep])
sr_meshcmp_dep = sr_eval_dep
