cmake_minimum_required(VERSION 3.22)
project(kinsweep VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(KINSWEEP_BUILD_TESTS "Build the test suite" ON)
option(KINSWEEP_BUILD_CLI "Build the kinsweep command-line tool" ON)
option(KINSWEEP_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; docs/hardening.md)" OFF)
# Sanitizers for every target of the tree, e.g. "address,undefined" or "thread"
# (scripts/hardening). The fuzz build adds coverage instrumentation on top.
set(KINSWEEP_SANITIZE "" CACHE STRING "Sanitizers for the whole tree (-fsanitize=...)")
if(KINSWEEP_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "KINSWEEP_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT KINSWEEP_SANITIZE)
    set(KINSWEEP_SANITIZE "address,undefined")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(KINSWEEP_SANITIZE)
  add_compile_options(-fsanitize=${KINSWEEP_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${KINSWEEP_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND KINSWEEP_SANITIZE MATCHES "undefined")
    # object-size repeats what ASan checks; Eigen's headers skip UBSan (see the file).
    add_compile_options(-fno-sanitize=object-size
                        -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/ubsan-ignorelist.txt)
  endif()
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Qhull REQUIRED)
find_package(assimp REQUIRED)

# Three layers (docs/architecture.md), each linking only the ones below it:
# - kinsweep::core: geometry, distance, joints, tree, sensing, monitor. Eigen only: what a
#   control loop links.
# - kinsweep::io: model, state and SRDF files (urdfdom, yaml-cpp, tinyxml2, nlohmann-json)
#   and fitting bodies to meshes (assimp, Qhull).
# - kinsweep::viz: camera pose, overlays and exports (OpenCV).
# kinsweep::kinsweep is core + io. cmake/check_layers.cmake fails the build when a core
# file includes a header of a layer above, or core links anything but Eigen (and Highway,
# privately, for the SIMD kernels of src/simd).
set(KINSWEEP_CORE_MODULES core simd geometry distance joints tree sensing monitor)
set(KINSWEEP_CORE_SOURCES "")
foreach(module IN LISTS KINSWEEP_CORE_MODULES)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${module}/*.cpp)
  list(APPEND KINSWEEP_CORE_SOURCES ${sources})
endforeach()
add_library(kinsweep_core ${KINSWEEP_CORE_SOURCES})
add_library(kinsweep::core ALIAS kinsweep_core)
target_include_directories(kinsweep_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(kinsweep_core PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(kinsweep_core PUBLIC Eigen3::Eigen)
# The SIMD kernels (docs/performance.md#simd): Highway's run-time dispatch when found, the
# scalar path otherwise. Both give the same bits.
option(KINSWEEP_SIMD "Build the point kernels for SIMD instruction sets (Highway)" ON)
if(KINSWEEP_SIMD)
  find_package(hwy 1.0 CONFIG QUIET)
endif()
set(KINSWEEP_CORE_HWY OFF)
if(hwy_FOUND)
  set(KINSWEEP_CORE_HWY ON)
  target_link_libraries(kinsweep_core PRIVATE hwy::hwy)
  target_compile_definitions(kinsweep_core PRIVATE KINSWEEP_HAVE_HWY=1)
  # src/simd/point_kernels.cpp includes itself once per target, by this path.
  target_include_directories(kinsweep_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
  message(STATUS "kinsweep SIMD kernels: Highway ${hwy_VERSION}, dispatched at run time")
else()
  target_compile_definitions(kinsweep_core PRIVATE KINSWEEP_HAVE_HWY=0)
  message(STATUS "kinsweep SIMD kernels: off (scalar path; KINSWEEP_SIMD=${KINSWEEP_SIMD}, Highway found: ${hwy_FOUND})")
endif()
# The kernels' bits must not depend on the target: no a·b + c contracted into an FMA,
# which GCC does by default in C++ (and its AVX2 target has FMA).
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/simd/point_kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
set_target_properties(kinsweep_core PROPERTIES EXPORT_NAME core)

file(GLOB_RECURSE KINSWEEP_IO_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/io/*.cpp ${PROJECT_SOURCE_DIR}/src/fitting/*.cpp)
add_library(kinsweep_io ${KINSWEEP_IO_SOURCES})
add_library(kinsweep::io ALIAS kinsweep_io)
target_compile_options(kinsweep_io PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(kinsweep_io
  PUBLIC kinsweep_core
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 yaml-cpp nlohmann_json::nlohmann_json
          Qhull::qhull_r assimp::assimp)
set_target_properties(kinsweep_io PROPERTIES EXPORT_NAME io)

add_library(kinsweep INTERFACE)
add_library(kinsweep::kinsweep ALIAS kinsweep)
target_link_libraries(kinsweep INTERFACE kinsweep_core kinsweep_io)
set_target_properties(kinsweep PROPERTIES EXPORT_NAME kinsweep)

# Visualisation and camera tools: meshes of volumes, exports, camera pose, overlays.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
file(GLOB_RECURSE KINSWEEP_VIZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/viz/*.cpp)
add_library(kinsweep_viz ${KINSWEEP_VIZ_SOURCES})
add_library(kinsweep::viz ALIAS kinsweep_viz)
target_compile_options(kinsweep_viz PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(kinsweep_viz PUBLIC kinsweep_io ${OpenCV_LIBS}
  PRIVATE nlohmann_json::nlohmann_json Qhull::qhull_r)
target_include_directories(kinsweep_viz SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Sensor readers: point-cloud files (PCD through liblzf, PLY), OctoMaps and depth images.
# Apart from the core, which takes points as arrays and links none of the readers.
find_package(liblzf REQUIRED)
find_package(octomap REQUIRED)
file(GLOB_RECURSE KINSWEEP_SENSOR_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sensor_io/*.cpp)
add_library(kinsweep_sensor_io ${KINSWEEP_SENSOR_IO_SOURCES} ${PROJECT_SOURCE_DIR}/include/kinsweep/sensor_io/point_cloud.hpp)
set_target_properties(kinsweep_sensor_io PROPERTIES LINKER_LANGUAGE CXX)
add_library(kinsweep::sensor_io ALIAS kinsweep_sensor_io)
target_compile_options(kinsweep_sensor_io PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(kinsweep_sensor_io PUBLIC kinsweep_core
  PRIVATE liblzf::liblzf ${OCTOMAP_LIBRARIES} opencv_core opencv_imgcodecs opencv_calib3d)
target_include_directories(kinsweep_sensor_io SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# Certified motion validation for OMPL planners (docs/ompl.md): only when OMPL is found;
# the core never depends on it. The sanitizer trees (scripts/hardening) leave it out:
# OMPL and Boost are not instrumented, and its tests and example plan for seconds.
find_package(ompl QUIET)
if(OMPL_FOUND AND NOT KINSWEEP_SANITIZE)
  file(GLOB_RECURSE KINSWEEP_OMPL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ompl/*.cpp)
  add_library(kinsweep_ompl ${KINSWEEP_OMPL_SOURCES})
  add_library(kinsweep::ompl ALIAS kinsweep_ompl)
  target_compile_options(kinsweep_ompl PRIVATE -Wall -Wextra -Wpedantic)
  target_include_directories(kinsweep_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
  # Debian's omplConfig lists the Boost development libraries, which libompl-dev does not
  # install; libompl.so names its Boost runtime libraries itself, so missing ones are left out.
  set(KINSWEEP_OMPL_LIBRARIES "")
  foreach(lib IN LISTS OMPL_LIBRARIES)
    if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
      list(APPEND KINSWEEP_OMPL_LIBRARIES "${lib}")
    endif()
  endforeach()
  target_link_libraries(kinsweep_ompl PUBLIC kinsweep_core ${KINSWEEP_OMPL_LIBRARIES})
endif()
if(TARGET kinsweep_ompl)
  message(STATUS "kinsweep OMPL integration: on (OMPL ${OMPL_VERSION})")
else()
  message(STATUS "kinsweep OMPL integration: off (OMPL found: ${OMPL_FOUND}; sanitizers: '${KINSWEEP_SANITIZE}')")
endif()

if(KINSWEEP_BUILD_CLI)
  add_subdirectory(bench)
  add_subdirectory(cli)
  add_subdirectory(web)  # the page of `kinsweep serve`, embedded in the binary
endif()

if(KINSWEEP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()

option(KINSWEEP_BUILD_PYTHON "Build the Python bindings (skipped when pybind11 is not found)" ON)
if(KINSWEEP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(KINSWEEP_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# The layers: core includes nothing of the layers above it and links Eigen alone, with
# Highway privately for its SIMD kernels.
set(KINSWEEP_SOURCE_DIR ${PROJECT_SOURCE_DIR})
include(cmake/check_layers.cmake)
get_target_property(KINSWEEP_CORE_LINKS kinsweep_core LINK_LIBRARIES)
if(NOT KINSWEEP_CORE_LINKS STREQUAL "Eigen3::Eigen" AND NOT KINSWEEP_CORE_LINKS STREQUAL "Eigen3::Eigen;hwy::hwy")
  message(FATAL_ERROR "kinsweep::core must link Eigen3::Eigen alone (and hwy::hwy), links: ${KINSWEEP_CORE_LINKS}")
endif()

# Which optional parts this tree builds: scripts/hardening (CI) fails when one is missing,
# so that no stage of CI passes by skipping its tests.
set(KINSWEEP_OPTIONAL_PARTS "")
macro(kinsweep_optional_part name)  # the rest: the condition, as if() takes it
  if(${ARGN})
    string(APPEND KINSWEEP_OPTIONAL_PARTS "${name}=ON\n")
  else()
    string(APPEND KINSWEEP_OPTIONAL_PARTS "${name}=OFF\n")
  endif()
endmacro()
if(TARGET kinsweep_baselines)
  get_target_property(KINSWEEP_BASELINE_DEFS kinsweep_baselines COMPILE_DEFINITIONS)
else()
  set(KINSWEEP_BASELINE_DEFS "")
endif()
set(KINSWEEP_CHROMIUM "$ENV{CHROMIUM}")
if(NOT KINSWEEP_CHROMIUM)
  set(KINSWEEP_CHROMIUM /usr/bin/chromium)
endif()
kinsweep_optional_part(python TARGET kinsweep_python)
kinsweep_optional_part(bullet KINSWEEP_HAVE_BULLET IN_LIST KINSWEEP_BASELINE_DEFS)
kinsweep_optional_part(fcl KINSWEEP_HAVE_FCL IN_LIST KINSWEEP_BASELINE_DEFS)
kinsweep_optional_part(ompl TARGET kinsweep_ompl)
kinsweep_optional_part(mujoco TARGET kinsweep_closed_loop)
kinsweep_optional_part(chromium EXISTS ${KINSWEEP_CHROMIUM})
file(WRITE ${PROJECT_BINARY_DIR}/kinsweep-optional-parts.txt "${KINSWEEP_OPTIONAL_PARTS}")

# Installed CMake package: find_package(kinsweep) gives kinsweep::core, kinsweep::io,
# kinsweep::kinsweep (the two), kinsweep::viz, kinsweep::sensor_io and, when OMPL was
# found, kinsweep::ompl (tests/install builds a program against each).
include(CMakePackageConfigHelpers)
set_target_properties(kinsweep_sensor_io PROPERTIES EXPORT_NAME sensor_io)
set_target_properties(kinsweep_viz PROPERTIES EXPORT_NAME viz)
set(KINSWEEP_INSTALLED kinsweep kinsweep_core kinsweep_io kinsweep_viz kinsweep_sensor_io)
set(KINSWEEP_EXPORTS_OMPL OFF)
if(TARGET kinsweep_ompl)
  set_target_properties(kinsweep_ompl PROPERTIES EXPORT_NAME ompl)
  list(APPEND KINSWEEP_INSTALLED kinsweep_ompl)
  set(KINSWEEP_EXPORTS_OMPL ON)
endif()
install(TARGETS ${KINSWEEP_INSTALLED} EXPORT kinsweepTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/kinsweep DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kinsweep/models)
install(EXPORT kinsweepTargets NAMESPACE kinsweep:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinsweep)
configure_package_config_file(cmake/kinsweepConfig.cmake.in
  ${PROJECT_BINARY_DIR}/kinsweepConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinsweep)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/kinsweepConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/kinsweepConfig.cmake ${PROJECT_BINARY_DIR}/kinsweepConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinsweep)
