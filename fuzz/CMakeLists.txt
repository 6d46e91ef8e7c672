# libFuzzer targets (docs/hardening.md). The whole tree is built with coverage
# instrumentation and ASan + UBSan (or the KINSWEEP_SANITIZE list: scripts/fuzz-long uses
# UBSan alone) when KINSWEEP_BUILD_FUZZ is on (top-level CMakeLists.txt); only these
# executables link the fuzzer's main.
find_package(console_bridge REQUIRED)

foreach(target urdf srdf model_file state labels pcd ply depth octomap)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE kinsweep::kinsweep ${console_bridge_LIBRARIES})
  target_include_directories(fuzz_${target} PRIVATE ${console_bridge_INCLUDE_DIRS})
  target_compile_definitions(fuzz_${target} PRIVATE KINSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_labels PRIVATE kinsweep::viz nlohmann_json::nlohmann_json)
target_link_libraries(fuzz_pcd PRIVATE kinsweep::sensor_io)
target_link_libraries(fuzz_ply PRIVATE kinsweep::sensor_io)
target_link_libraries(fuzz_depth PRIVATE kinsweep::sensor_io)
target_link_libraries(fuzz_octomap PRIVATE kinsweep::sensor_io)
