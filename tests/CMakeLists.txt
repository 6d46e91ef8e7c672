find_package(GTest REQUIRED)
include(GoogleTest)

# Test support: reference geometry and sampling helpers shared by all suites.
file(GLOB KINSWEEP_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(kinsweep_test_support STATIC ${KINSWEEP_TEST_SUPPORT})
target_link_libraries(kinsweep_test_support PUBLIC kinsweep::kinsweep GTest::gtest)
target_include_directories(kinsweep_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kinsweep_test_support PUBLIC
  KINSWEEP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  KINSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One executable per source module, mirroring src/.
foreach(module core simd geometry joints tree distance monitor sensing sensor_io fitting io viz cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  # The CLI tests run the kinsweep executable: none without it (KINSWEEP_BUILD_CLI=OFF).
  if(sources AND NOT (module STREQUAL "cli" AND NOT TARGET kinsweep_cli))
    add_executable(test_${module} ${sources})
    target_link_libraries(test_${module} PRIVATE kinsweep_test_support GTest::gtest_main
                          nlohmann_json::nlohmann_json)
    gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
    # Sanitizer trees (scripts/hardening) share one precompiled header across the test
    # executables: parsing gtest and Eigen is a third of their compile time there.
    if(KINSWEEP_SANITIZE AND NOT KINSWEEP_TEST_PCH)
      set(KINSWEEP_TEST_PCH test_${module})
      target_precompile_headers(test_${module} PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
                                <algorithm> <cmath> <map> <memory> <random> <string> <vector>)
    elseif(KINSWEEP_SANITIZE)
      target_precompile_headers(test_${module} REUSE_FROM ${KINSWEEP_TEST_PCH})
    endif()
  endif()
endforeach()
if(TARGET test_sensor_io)
  target_link_libraries(test_sensor_io PRIVATE kinsweep::sensor_io)
endif()
if(TARGET test_viz)
  target_link_libraries(test_viz PRIVATE kinsweep::viz assimp::assimp)  # reloads exported meshes
  target_link_libraries(test_viz PRIVATE kinsweep::sensor_io)  # reads depth images and clouds
endif()
if(TARGET test_cli AND TARGET kinsweep_cli)
  target_compile_definitions(test_cli PRIVATE KINSWEEP_CLI="$<TARGET_FILE:kinsweep_cli>")
  add_dependencies(test_cli kinsweep_cli)
  target_link_libraries(test_cli PRIVATE kinsweep::viz)  # reads the images `overlay` and `render` write
endif()
# The OMPL layer (docs/ompl.md): only when OMPL is found.
if(TARGET kinsweep_ompl)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ompl/*.cpp)
  add_executable(test_ompl ${sources})
  target_link_libraries(test_ompl PRIVATE kinsweep_test_support kinsweep::ompl GTest::gtest_main)
  gtest_discover_tests(test_ompl DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
# Layers that only look down: the configure step checks them, and this test again, so a
# header that reaches up fails the test command even in a tree configured before it.
add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DKINSWEEP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
         -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
# The installed package as a user's project sees it: install into a scratch prefix, then
# build and run tests/install/consumer with find_package(kinsweep). Not in the sanitizer
# trees, whose static libraries a plain consumer could not link.
if(NOT KINSWEEP_SANITIZE AND KINSWEEP_BUILD_CLI)
  add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
           -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run.cmake)
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)
endif()
add_subdirectory(web)  # browser test of `kinsweep serve` (node + chromium, not gtest)
