# A user's project against the installed package (tests/install/run.cmake): a control
# loop on kinsweep::core alone, a program loading a model file through kinsweep::kinsweep,
# and, when the package has it, one on kinsweep::ompl.
cmake_minimum_required(VERSION 3.22)
project(kinsweep_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(kinsweep REQUIRED)

add_executable(consumer_core core.cpp)
target_link_libraries(consumer_core PRIVATE kinsweep::core)

add_executable(consumer_load load.cpp)
target_link_libraries(consumer_load PRIVATE kinsweep::kinsweep)

if(kinsweep_ompl_FOUND)
  add_executable(consumer_ompl ompl.cpp)
  target_link_libraries(consumer_ompl PRIVATE kinsweep::ompl kinsweep::io)
endif()
