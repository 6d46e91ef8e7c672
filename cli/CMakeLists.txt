find_package(CLI11 REQUIRED)
file(GLOB KINSWEEP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(kinsweep_cli ${KINSWEEP_CLI_SOURCES})
set_target_properties(kinsweep_cli PROPERTIES OUTPUT_NAME kinsweep RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(kinsweep_cli PRIVATE kinsweep::kinsweep kinsweep::viz CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(kinsweep_cli PRIVATE kinsweep_baselines)  # `kinsweep bench` (bench/)
target_compile_definitions(kinsweep_cli PRIVATE KINSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# check and sweep take sensed clouds (cloud_options.cpp, reading files through sensor_io).
target_link_libraries(kinsweep_cli PRIVATE kinsweep::sensor_io)
target_compile_definitions(kinsweep_cli PRIVATE KINSWEEP_CLI_CLOUD)
target_link_libraries(kinsweep_cli PRIVATE kinsweep::sensor_io)
target_compile_definitions(kinsweep_cli PRIVATE KINSWEEP_BENCH_CLOUD)  # bench_cloud.cpp: `kinsweep bench --cloud`
install(TARGETS kinsweep_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The real-time commands alone (demo, check, sweep, bench, fit), without the camera and
# web tools: no OpenCV, so valgrind can profile it (bench/callgrind.sh).
set(KINSWEEP_RT_CLI_SOURCES main.cpp common.cpp cmd_demo.cpp cmd_check.cpp cmd_bench.cpp cmd_fit.cpp)
add_executable(kinsweep_rt_cli ${KINSWEEP_RT_CLI_SOURCES})
set_target_properties(kinsweep_rt_cli PROPERTIES OUTPUT_NAME kinsweep-rt RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(kinsweep_rt_cli PRIVATE kinsweep::kinsweep CLI11::CLI11 nlohmann_json::nlohmann_json kinsweep_baselines)
target_compile_definitions(kinsweep_rt_cli PRIVATE KINSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
