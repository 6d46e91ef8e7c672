# Distance baselines of `kinsweep bench`: Bullet and FCL on the same SSCH pairs.
# Benchmark dependencies only, never linked into the kinsweep library. A library that
# is not found (or KINSWEEP_BENCH_BASELINES=OFF) gives a stub whose *_available()
# returns false; `kinsweep bench` then runs the rows and reports the baseline as
# unavailable. (distance_micro.cpp is a stand-alone program, built by hand.)
option(KINSWEEP_BENCH_BASELINES "Build the Bullet and FCL distance baselines of kinsweep bench" ON)

add_library(kinsweep_baselines STATIC baselines/bullet_distance.cpp baselines/fcl_distance.cpp baselines/fcl_octree.cpp)
target_include_directories(kinsweep_baselines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinsweep_baselines PUBLIC kinsweep::kinsweep)
target_compile_options(kinsweep_baselines PRIVATE -Wall -Wextra)

set(KINSWEEP_HAVE_BULLET OFF)
set(KINSWEEP_HAVE_FCL OFF)
set(KINSWEEP_HAVE_FCL_OCTREE OFF)
if(KINSWEEP_BENCH_BASELINES)
  # Bullet's double-precision build: the comparison runs on the same doubles.
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(KINSWEEP_BULLET QUIET IMPORTED_TARGET GLOBAL bullet-float64)
  endif()
  if(KINSWEEP_BULLET_FOUND)
    target_link_libraries(kinsweep_baselines PRIVATE PkgConfig::KINSWEEP_BULLET)
    target_compile_definitions(kinsweep_baselines PRIVATE KINSWEEP_HAVE_BULLET)
    set(KINSWEEP_HAVE_BULLET ON)
  endif()

  find_package(fcl CONFIG QUIET)
  if(TARGET fcl AND TARGET Qhull::qhull_r)
    set_target_properties(fcl PROPERTIES IMPORTED_GLOBAL TRUE)
    target_link_libraries(kinsweep_baselines PRIVATE fcl Qhull::qhull_r)
    target_compile_definitions(kinsweep_baselines PRIVATE KINSWEEP_HAVE_FCL)
    set(KINSWEEP_HAVE_FCL ON)
    # The cloud baseline: FCL's OcTree distance on an octomap::OcTree (fcl_octree.cpp
    # also checks FCL_HAVE_OCTOMAP, how Debian's FCL was built).
    find_package(octomap QUIET)
    if(octomap_FOUND)
      target_include_directories(kinsweep_baselines SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
      target_link_libraries(kinsweep_baselines PRIVATE ${OCTOMAP_LIBRARIES})
      target_compile_definitions(kinsweep_baselines PRIVATE KINSWEEP_HAVE_FCL_OCTREE)
      set(KINSWEEP_HAVE_FCL_OCTREE ON)
    endif()
  endif()
endif()
message(STATUS "kinsweep bench baselines: Bullet ${KINSWEEP_HAVE_BULLET}, FCL ${KINSWEEP_HAVE_FCL}, FCL OcTree ${KINSWEEP_HAVE_FCL_OCTREE}")

# Fitted against hull-vertex models (bench/fit_compare.sh, docs/fitting.md).
add_executable(kinsweep_fit_compare fit_compare.cpp)
target_link_libraries(kinsweep_fit_compare PRIVATE kinsweep::kinsweep)
add_subdirectory(fig6)  # Fig. 6: camera pose error due to labelling

# Cycle cost against bodies and chain depth (bench/scaling.sh, docs/performance.md#scaling).
# Core library only, so valgrind can run it.
add_executable(kinsweep_scaling scaling.cpp)
target_link_libraries(kinsweep_scaling PRIVATE kinsweep::kinsweep)
target_compile_options(kinsweep_scaling PRIVATE -Wall -Wextra)
if(KINSWEEP_BUILD_TESTS)
  enable_testing()
  add_test(NAME scaling_smoke COMMAND kinsweep_scaling --quick)
  set_tests_properties(scaling_smoke PROPERTIES TIMEOUT 60)
endif()

# Speed and separation monitoring (ISO/TS 15066) beside the swept-volume check
# (docs/iso-ts-15066.md).
add_executable(kinsweep_separation separation.cpp)
target_link_libraries(kinsweep_separation PRIVATE kinsweep::kinsweep nlohmann_json::nlohmann_json)
target_compile_options(kinsweep_separation PRIVATE -Wall -Wextra)

# Cost of the speed-scaling query on the Fig. 8 model (docs/speed-scaling.md).
add_executable(kinsweep_speed_scaling speed_scaling.cpp)
target_link_libraries(kinsweep_speed_scaling PRIVATE kinsweep::kinsweep nlohmann_json::nlohmann_json)
target_compile_options(kinsweep_speed_scaling PRIVATE -Wall -Wextra)

# Cost of the static distance Jacobians beside the cycle on the Fig. 8 model (docs/jacobians.md).
add_executable(kinsweep_jacobians jacobians.cpp)
target_link_libraries(kinsweep_jacobians PRIVATE kinsweep::kinsweep)
target_compile_options(kinsweep_jacobians PRIVATE -Wall -Wextra)

# How often STOP is not needed: seeded states of every bundled robot, the verdict per
# operation choice against a search of the motion set (bench/false_stops.sh,
# docs/false-stops.md). The --small run fails on any missed stop.
add_executable(kinsweep_false_stops false_stops.cpp)
target_link_libraries(kinsweep_false_stops PRIVATE kinsweep::kinsweep)
target_compile_options(kinsweep_false_stops PRIVATE -Wall -Wextra)
if(KINSWEEP_BUILD_TESTS)
  add_test(NAME false_stops_small COMMAND kinsweep_false_stops --small WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(false_stops_small PROPERTIES TIMEOUT 60)
endif()

# Certified against sampled motion validation in OMPL planning (bench/ompl_motions.sh,
# docs/ompl.md); only when OMPL is found. The --small run fails on a colliding motion
# kinsweep accepted.
if(TARGET kinsweep_ompl)
  add_executable(kinsweep_ompl_motions ompl_motions.cpp)
  target_link_libraries(kinsweep_ompl_motions PRIVATE kinsweep::ompl kinsweep::io)
  target_compile_options(kinsweep_ompl_motions PRIVATE -Wall -Wextra)
  if(KINSWEEP_BUILD_TESTS)
    add_test(NAME ompl_motions_small COMMAND kinsweep_ompl_motions --small WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(ompl_motions_small PROPERTIES TIMEOUT 120)
  endif()
endif()

# The closed loop in MuJoCo (bench/closed_loop, docs/closed-loop.md); only when MuJoCo
# (libmujoco-dev) is found.
find_package(mujoco CONFIG QUIET)
if(TARGET mujoco::mujoco)
  add_subdirectory(closed_loop)
  message(STATUS "kinsweep bench closed loop: on (MuJoCo ${mujoco_VERSION})")
else()
  message(STATUS "kinsweep bench closed loop: off (MuJoCo not found)")
endif()
