# Examples. Built from the kinsweep tree (add_subdirectory(examples)), where the target
# kinsweep::kinsweep exists; each example returns nonzero when its self-check fails.

# A user-defined joint type: docs/custom-joints.md.
add_executable(example_custom_joint
  custom_joint/main.cpp
  custom_joint/screw_joint.cpp)
target_link_libraries(example_custom_joint PRIVATE kinsweep::core)  # the core alone: Eigen, no parser
target_compile_options(example_custom_joint PRIVATE -Wall -Wextra -Wpedantic)
add_test(NAME example_custom_joint COMMAND example_custom_joint)

# Planning with OMPL through certified motions (docs/ompl.md); only when OMPL is found.
if(TARGET kinsweep_ompl)
  add_executable(example_ompl_panda ompl_panda/main.cpp)
  target_link_libraries(example_ompl_panda PRIVATE kinsweep::ompl kinsweep::io)
  target_compile_options(example_ompl_panda PRIVATE -Wall -Wextra)
  target_compile_definitions(example_ompl_panda PRIVATE KINSWEEP_EXAMPLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/ompl_panda")
  add_test(NAME example_ompl_panda COMMAND example_ompl_panda)
  set_tests_properties(example_ompl_panda PROPERTIES TIMEOUT 60)
endif()
