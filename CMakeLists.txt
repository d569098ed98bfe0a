cmake_minimum_required(VERSION 3.25)
project(fxtruth VERSION 0.1.0 LANGUAGES CXX)

# fxtruth: ray-traced ground truth for screen-space effects. One library per top-level folder;
# dependencies point one way: core <- scenes <- groundtruth, core <- effects, core <- metrics, app on top.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FXTRUTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FXTRUTH_BUILD_BENCH "Build the Google Benchmark harness" ON)
# Unity builds for the app and the test executables, whose files each repeat the same heavy
# headers (CLI11, GoogleTest, nlohmann-json): a clean build at -j2 is most of CI's time.
option(FXTRUTH_UNITY_BUILD "Compile the app's and each test executable's files in batches" ON)

find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)

# Warnings for our own targets only (third-party headers come in as SYSTEM through their targets).
add_library(fxtruth_warnings INTERFACE)
target_compile_options(fxtruth_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

# The `tsan` preset: TBB runs one thread in every program (tools/tsan_serial_tbb.cpp), since
# its task hand-offs happen inside a libtbb that is not built with TSan.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  target_sources(fxtruth_warnings INTERFACE ${CMAKE_SOURCE_DIR}/tools/tsan_serial_tbb.cpp)
  target_link_libraries(fxtruth_warnings INTERFACE TBB::tbb)
endif()

# Where the built-in scene library lives; FXTRUTH_SCENE_DIR in the environment overrides it.
set(FXTRUTH_BUILTIN_SCENE_DIR "${CMAKE_SOURCE_DIR}/scenes/library")

add_subdirectory(core)
add_subdirectory(scenes)
foreach(dir groundtruth effects metrics pipeline report app)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(FXTRUTH_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
if(FXTRUTH_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
