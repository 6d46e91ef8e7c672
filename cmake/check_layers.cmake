# Layers that only look down (docs/architecture.md#layers). Every header and source of a
# module may include kinsweep headers of the modules listed for it, and, in the core,
# no third-party header but Eigen's (and Highway's in the sources of src/simd). Run at configure time by the top-level CMakeLists
# and as the `layers` test:
#   cmake -DKINSWEEP_SOURCE_DIR=<tree> -P cmake/check_layers.cmake
if(NOT KINSWEEP_SOURCE_DIR)
  set(KINSWEEP_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/..)
endif()

# The core, bottom up: each module may include those before it.
set(core_order core simd geometry distance joints tree sensing monitor)
set(allowed_core core)
set(below "")
foreach(module IN LISTS core_order)
  list(APPEND below ${module})
  set(allowed_${module} ${below})
endforeach()
# Above the core. fitting is part of kinsweep::io (its Qhull and assimp).
set(allowed_fitting ${core_order} fitting)
set(allowed_io ${core_order} fitting io)
set(allowed_viz ${core_order} fitting io viz)
set(allowed_sensor_io ${core_order} sensor_io)
set(allowed_ompl ${core_order} ompl)

set(violations "")
foreach(module IN LISTS core_order ITEMS fitting io viz sensor_io ompl)
  file(GLOB_RECURSE files
    ${KINSWEEP_SOURCE_DIR}/include/kinsweep/${module}/*.hpp
    ${KINSWEEP_SOURCE_DIR}/src/${module}/*.hpp ${KINSWEEP_SOURCE_DIR}/src/${module}/*.cpp)
  list(FIND core_order ${module} in_core)
  foreach(file IN LISTS files)
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    file(RELATIVE_PATH rel ${KINSWEEP_SOURCE_DIR} ${file})
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"]*)[>\"].*$" "\\1;\\2" parsed "${line}")
      list(GET parsed 0 delimiter)
      list(GET parsed 1 header)
      if(header MATCHES "^kinsweep/([a-z_]+)/")
        set(target ${CMAKE_MATCH_1})
        list(FIND allowed_${module} ${target} ok)
        if(ok EQUAL -1)
          list(APPEND violations "${rel}: ${module} includes ${header} (${target} is not below it)")
        endif()
      elseif(in_core GREATER -1 AND delimiter STREQUAL "<")
        # Standard headers have no directory and no extension; Eigen's are the one
        # third-party library the core may use.
        # Highway is private to the SIMD kernels' sources: no header of the core shows it.
        set(hwy_ok FALSE)
        if(module STREQUAL "simd" AND header MATCHES "^hwy/" AND rel MATCHES "^src/")
          set(hwy_ok TRUE)
        endif()
        if(NOT hwy_ok AND NOT header MATCHES "^Eigen/" AND (header MATCHES "/" OR header MATCHES "\\.h(pp)?$"))
          list(APPEND violations "${rel}: the core includes <${header}>, which is not Eigen or the standard library")
        endif()
      endif()
    endforeach()
  endforeach()
endforeach()

if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "kinsweep layers (docs/architecture.md#layers):\n  ${text}")
endif()
