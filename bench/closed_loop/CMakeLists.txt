# The closed loop in MuJoCo (docs/closed-loop.md): bench/closed_loop/run.sh for the tables
# and plots; the --small runs (ctest), one per robot, fail on a contact with the monitor.
add_executable(kinsweep_closed_loop closed_loop.cpp)
target_link_libraries(kinsweep_closed_loop PRIVATE kinsweep::kinsweep mujoco::mujoco)
target_compile_options(kinsweep_closed_loop PRIVATE -Wall -Wextra)
if(KINSWEEP_BUILD_TESTS)
  add_test(NAME closed_loop_small COMMAND kinsweep_closed_loop --small WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop_small PROPERTIES TIMEOUT 60)
  add_test(NAME closed_loop_small_justin COMMAND kinsweep_closed_loop --robot justin_like --small
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop_small_justin PROPERTIES TIMEOUT 120)
  # Measurement noise at the declared uncertainty: still no contact.
  add_test(NAME closed_loop_small_noise COMMAND kinsweep_closed_loop --robot justin_like --small --noise 1
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop_small_noise PROPERTIES TIMEOUT 120)
  # Only the base drives, its wheels slipping at the declared 0.05 m/s: still no contact.
  add_test(NAME closed_loop_small_base_slip COMMAND kinsweep_closed_loop --robot justin_like --small --base-only
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop_small_base_slip PROPERTIES TIMEOUT 120)
  # The Panda's encoders: errors at the bound every cycle, then quantised readings.
  add_test(NAME closed_loop_small_panda_noise_bound
           COMMAND kinsweep_closed_loop --small --noise 1 --noise-kind bound WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME closed_loop_small_panda_quantised
           COMMAND kinsweep_closed_loop --small --noise 1 --noise-kind quantised WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop_small_panda_noise_bound closed_loop_small_panda_quantised PROPERTIES TIMEOUT 60)
endif()
