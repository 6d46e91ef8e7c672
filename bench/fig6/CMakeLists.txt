# Fig. 6 of the paper: camera pose error due to labelling (docs/ar-validation.md).
add_executable(kinsweep_fig6 main.cpp)
target_link_libraries(kinsweep_fig6 PRIVATE kinsweep::kinsweep kinsweep::viz nlohmann_json::nlohmann_json)
target_compile_options(kinsweep_fig6 PRIVATE -Wall -Wextra)
target_compile_definitions(kinsweep_fig6 PRIVATE KINSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(KINSWEEP_BUILD_TESTS)
  # Smoke run at 5 trials: the program runs end to end and writes its outputs.
  enable_testing()
  add_test(NAME fig6_smoke COMMAND kinsweep_fig6 --trials 5 --out-dir ${CMAKE_CURRENT_BINARY_DIR}/smoke)
  set_tests_properties(fig6_smoke PROPERTIES TIMEOUT 60)
endif()
