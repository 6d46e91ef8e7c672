# Examples. Built from the kinsweep tree (add_subdirectory(examples)), where the target
# kinsweep::kinsweep exists; each example returns nonzero when its self-check fails.

# A user-defined joint type: docs/custom-joints.md.
add_executable(example_custom_joint
  custom_joint/main.cpp
  custom_joint/screw_joint.cpp)
target_link_libraries(example_custom_joint PRIVATE kinsweep::kinsweep)
target_compile_options(example_custom_joint PRIVATE -Wall -Wextra -Wpedantic)
add_test(NAME example_custom_joint COMMAND example_custom_joint)
