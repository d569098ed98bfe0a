# groundtruth: Embree device and scene build (static and motion-blurred), primary rays and
# the G-buffer; later the AO and motion-blur integrators and the ground-truth cache.
add_library(fxtruth_groundtruth
  embree_device.cpp
  motion_steps.cpp
  pinhole_camera.cpp
  ray_scene.cpp
  surface.cpp
  gbuffer.cpp
  ao_settings.cpp
  ao_integrator.cpp
  gt_cache.cpp
  heightfield_mesh.cpp
  heightfield_ao.cpp
  ao_truth.cpp
  mb_settings.cpp
  motion_footprint.cpp
  mb_integrator.cpp
  mb_truth.cpp
)
add_library(fxtruth::groundtruth ALIAS fxtruth_groundtruth)
target_link_libraries(fxtruth_groundtruth
  PUBLIC fxtruth::scenes embree
  PRIVATE TBB::tbb fxtruth_warnings)
