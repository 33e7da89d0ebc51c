# The geometry and mechanics library: no HTTP, no JSON. One folder and one target per
# subsystem, in pipeline order; a folder includes only the folders before it
# (scripts/check-layering.sh enforces it, and so do the targets' link lists):
#   common        mesh, errors, deadline, thread pool
#   import        bytes -> canonical Mesh and its id (the assimp worker itself lives in
#                 server/import_worker)
#   geometry      quadric moments and fits, canonical forms, BVH, ray surfaces
#   segmentation  face clustering into quadric patches, levels
#   mechanics     soft-pad pressing, closed forms, stability scores
#   grasp         gripper, candidates, constriction, local refit, contact of a pose
#   planning      scene, collision filter, grasp figures, ranking, planner
#   shapes        test-only mesh generators and writers (tests, examples, benchmarks)
foreach(dir common import geometry segmentation mechanics grasp planning shapes)
  add_subdirectory(${dir})
endforeach()

# What a program that plans links: the product subsystems, not the test shapes.
add_library(quadgrasp_core INTERFACE)
target_link_libraries(quadgrasp_core INTERFACE quadgrasp_import quadgrasp_planning)
