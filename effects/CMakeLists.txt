# effects: host side of the screen-space effects: a headless Vulkan 1.3 compute runner
# (vulkan/), and each effect's passes, knobs, tiers and C++ twin (motionblur/, ao/). Depends on core
# only; groundtruth and effects meet through images.
find_package(Vulkan REQUIRED)
find_package(Threads REQUIRED)  # before glslang: its exported targets name Threads::Threads
find_package(glslang CONFIG REQUIRED)
find_program(FXTRUTH_GLSLANG_VALIDATOR glslangValidator REQUIRED)  # Debian: glslang-tools

add_library(fxtruth_effects
  vulkan/vk_result.cpp
  vulkan/shader_timeout.cpp
  vulkan/output_check.cpp
  vulkan/device_selection.cpp
  vulkan/pipeline_cache.cpp
  vulkan/vulkan_context.cpp
  vulkan/gpu_buffer.cpp
  vulkan/buffer_pool.cpp
  vulkan/gpu_image.cpp
  vulkan/pipeline_memo.cpp
  vulkan/compute_pipeline.cpp
  vulkan/command_recorder.cpp
  vulkan/timestamp_pool.cpp
  vulkan/glsl_compiler.cpp
  motionblur/motion_blur_settings.cpp
  motionblur/motion_blur_knob_table.cpp
  motionblur/motion_blur_params.cpp
  motionblur/motion_blur_inputs.cpp
  motionblur/motion_blur_twin.cpp
  motionblur/motion_blur_pipeline.cpp
  motionblur/velocity_pass.cpp
  motionblur/tile_max_pass.cpp
  motionblur/neighbor_max_pass.cpp
  motionblur/reconstruction_pass.cpp
  motionblur/motion_blur_effect.cpp
  ao/ao_settings.cpp
  ao/ao_knob_table.cpp
  ao/ao_camera.cpp
  ao/ao_kernel.cpp
  ao/depth_mip_atlas.cpp
  ao/ao_params.cpp
  ao/production_formats.cpp
  ao/ao_inputs.cpp
  ao/ao_twin.cpp
  ao/ao_pipeline.cpp
  ao/camera_space_z_pass.cpp
  ao/normal_pass.cpp
  ao/depth_mip_pass.cpp
  ao/ao_gather_pass.cpp
  ao/bilateral_blur_pass.cpp
  ao/ao_effect.cpp
)
add_library(fxtruth::effects ALIAS fxtruth_effects)
target_link_libraries(fxtruth_effects
  PUBLIC fxtruth::core Vulkan::Vulkan
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits TBB::tbb
          fxtruth_warnings)
# The twin rounds after every operation, like the shaders' `precise` arithmetic: no FMA contraction.
set_source_files_properties(motionblur/motion_blur_twin.cpp ao/ao_twin.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The runtime compiler's default shader folder; `--shaders DIR` overrides it.
target_compile_definitions(fxtruth_effects PRIVATE FXTRUTH_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
# The Khronos validation layer watches debug builds by default; release runs go without it
# unless $FXTRUTH_VULKAN_VALIDATION=1 (the release test preset sets it, so the tests keep it).
target_compile_definitions(fxtruth_effects PRIVATE FXTRUTH_VALIDATION_BY_DEFAULT=$<IF:$<CONFIG:Debug>,1,0>)

# Build-time check: glslangValidator compiles every shader, so a broken shader fails the build
# (the SPIR-V it writes is only evidence: the run compiles from source, see GlslCompiler).
set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
file(GLOB_RECURSE shader_sources CONFIGURE_DEPENDS ${shader_dir}/*.comp)
file(GLOB_RECURSE shader_includes CONFIGURE_DEPENDS ${shader_dir}/*.h ${shader_dir}/*.glsl)
set(shader_outputs)
foreach(source ${shader_sources})
  file(RELATIVE_PATH rel ${shader_dir} ${source})
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/shaders/${rel}.spv)
  get_filename_component(spv_dir ${spv} DIRECTORY)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${spv_dir}
    COMMAND ${FXTRUTH_GLSLANG_VALIDATOR} --quiet -V --target-env vulkan1.3 -I${shader_dir}
            -o ${spv} ${source}
    DEPENDS ${source} ${shader_includes}
    COMMENT "glslangValidator shaders/${rel}"
    VERBATIM)
  list(APPEND shader_outputs ${spv})
endforeach()
add_custom_target(fxtruth_shaders ALL DEPENDS ${shader_outputs})
add_dependencies(fxtruth_effects fxtruth_shaders)
