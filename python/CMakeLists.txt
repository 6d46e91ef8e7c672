# Python bindings: the `kinsweep` package (pybind11 + numpy), see docs/python.md.
# The package is assembled in <build>/python/kinsweep (__init__.py, stubs and the
# compiled _kinsweep module), so `PYTHONPATH=<build>/python` imports it.

# Build against the system interpreter unless one is given: an interpreter earlier on
# PATH (pyenv, a venv) may lack the distribution's numpy and headers.
if(NOT PYTHON_EXECUTABLE AND Python_EXECUTABLE)
  set(PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE FILEPATH "Python interpreter of the kinsweep bindings")
elseif(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the kinsweep bindings")
endif()
if(PYTHON_EXECUTABLE AND NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE ${PYTHON_EXECUTABLE} CACHE FILEPATH "Python interpreter of the kinsweep bindings")
endif()

find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "kinsweep: pybind11 not found, Python bindings skipped (Debian: apt-get install pybind11-dev python3-dev python3-numpy)")
  return()
endif()
message(STATUS "kinsweep: Python bindings for ${PYTHON_EXECUTABLE}")

set(KINSWEEP_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/kinsweep)
file(GLOB KINSWEEP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(kinsweep_python MODULE ${KINSWEEP_PYTHON_SOURCES})
target_link_libraries(kinsweep_python PRIVATE kinsweep::kinsweep nlohmann_json::nlohmann_json)
target_compile_options(kinsweep_python PRIVATE -Wall -Wextra)
set_target_properties(kinsweep_python PROPERTIES
  OUTPUT_NAME _kinsweep
  LIBRARY_OUTPUT_DIRECTORY ${KINSWEEP_PYTHON_PACKAGE_DIR})

# The pure-Python part of the package, copied beside the module (re-copied on change),
# and _version.py with the project's version.
set(KINSWEEP_PYTHON_FILES __init__.py _kinsweep.pyi py.typed)
foreach(file ${KINSWEEP_PYTHON_FILES})
  configure_file(kinsweep/${file} ${KINSWEEP_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()
configure_file(kinsweep/_version.py.in ${KINSWEEP_PYTHON_PACKAGE_DIR}/_version.py @ONLY)

# `cmake --install`: into KINSWEEP_PYTHON_INSTALL_DIR (relative to the prefix), by
# default lib/pythonX.Y/site-packages (dist-packages for Debian's interpreter).
if(NOT KINSWEEP_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${PYTHON_EXECUTABLE} -c "import sys, sysconfig; print('lib/python%d.%d/%s' % (sys.version_info[0], sys.version_info[1], 'dist-packages' if 'dist-packages' in sysconfig.get_path('platlib') else 'site-packages'))"
    OUTPUT_VARIABLE KINSWEEP_PYTHON_DEFAULT_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(KINSWEEP_PYTHON_INSTALL_DIR ${KINSWEEP_PYTHON_DEFAULT_INSTALL_DIR} CACHE STRING
      "Where `cmake --install` puts the kinsweep Python package, relative to CMAKE_INSTALL_PREFIX")
endif()
install(TARGETS kinsweep_python LIBRARY DESTINATION ${KINSWEEP_PYTHON_INSTALL_DIR}/kinsweep)
foreach(file ${KINSWEEP_PYTHON_FILES})
  install(FILES kinsweep/${file} DESTINATION ${KINSWEEP_PYTHON_INSTALL_DIR}/kinsweep)
endforeach()
install(FILES ${KINSWEEP_PYTHON_PACKAGE_DIR}/_version.py DESTINATION ${KINSWEEP_PYTHON_INSTALL_DIR}/kinsweep)

# The wheel (target kinsweep_wheel, not built by default): the assembled package with
# its compiled module, packed by the interpreter's pip and setuptools offline
# (packaging/make_wheel.py), into <build>/python/dist. A platform wheel
# cpXY-cpXY-<platform>: it runs with this Python version on systems with the shared
# libraries the module links (Debian 12 with the runtime packages of the build).
execute_process(
  COMMAND ${PYTHON_EXECUTABLE} -c "import sys, sysconfig; v = '%d%d' % sys.version_info[:2]; print('%d.%d;cp%s-cp%s%s-%s' % (sys.version_info[0], sys.version_info[1], v, v, sys.abiflags, sysconfig.get_platform().replace('-', '_').replace('.', '_')))"
  OUTPUT_VARIABLE KINSWEEP_PYTHON_TAGS OUTPUT_STRIP_TRAILING_WHITESPACE)
list(GET KINSWEEP_PYTHON_TAGS 0 KINSWEEP_PYTHON_MAJOR_MINOR)
list(GET KINSWEEP_PYTHON_TAGS 1 KINSWEEP_WHEEL_TAG)
set(KINSWEEP_WHEEL_PROJECT_DIR ${CMAKE_CURRENT_BINARY_DIR}/wheel)
configure_file(packaging/pyproject.toml.in ${KINSWEEP_WHEEL_PROJECT_DIR}/pyproject.toml @ONLY)
configure_file(packaging/setup.py ${KINSWEEP_WHEEL_PROJECT_DIR}/setup.py COPYONLY)
set(KINSWEEP_WHEEL_NAME kinsweep-${PROJECT_VERSION}-${KINSWEEP_WHEEL_TAG}.whl)
set(KINSWEEP_WHEEL ${CMAKE_CURRENT_BINARY_DIR}/dist/${KINSWEEP_WHEEL_NAME})
set(KINSWEEP_WHEEL_ARGS
  --project ${KINSWEEP_WHEEL_PROJECT_DIR} --package ${KINSWEEP_PYTHON_PACKAGE_DIR} --expect ${KINSWEEP_WHEEL_NAME})
add_custom_command(OUTPUT ${KINSWEEP_WHEEL}
  COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/packaging/make_wheel.py ${KINSWEEP_WHEEL_ARGS}
          --wheel-dir ${CMAKE_CURRENT_BINARY_DIR}/dist
  DEPENDS kinsweep_python packaging/make_wheel.py
          ${KINSWEEP_WHEEL_PROJECT_DIR}/pyproject.toml ${KINSWEEP_WHEEL_PROJECT_DIR}/setup.py
          ${KINSWEEP_PYTHON_PACKAGE_DIR}/_version.py kinsweep/__init__.py kinsweep/_kinsweep.pyi kinsweep/py.typed
  COMMENT "Building the Python wheel python/dist/${KINSWEEP_WHEEL_NAME}"
  VERBATIM)
add_custom_target(kinsweep_wheel DEPENDS ${KINSWEEP_WHEEL})

# The pytest suite and the example, run by ctest against the package in the build tree.
if(KINSWEEP_BUILD_TESTS)
  set(KINSWEEP_PYTHON_TEST_ENV
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
    "PYTHONDONTWRITEBYTECODE=1"
    "MPLBACKEND=Agg"
    "MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/matplotlib")
  if(TARGET kinsweep_cli)
    list(APPEND KINSWEEP_PYTHON_TEST_ENV "KINSWEEP_CLI=$<TARGET_FILE:kinsweep_cli>")
  endif()
  add_test(NAME python_tests
    COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME python_example_sweep_panda
    COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/sweep_panda.py
            ${CMAKE_CURRENT_BINARY_DIR}/sweep_panda.png
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # The wheel's offline install (docs/python.md "Install"): built from the package in
  # the build tree, installed into a temporary venv, imported from outside both trees.
  add_test(NAME python_wheel_install
    COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/packaging/check_wheel_install.py
            ${KINSWEEP_WHEEL_ARGS} --version ${PROJECT_VERSION} --data ${PROJECT_SOURCE_DIR}/tests/data/panda
            --forbid ${PROJECT_SOURCE_DIR} --forbid ${PROJECT_BINARY_DIR})
  set_tests_properties(python_tests python_example_sweep_panda PROPERTIES
    ENVIRONMENT "${KINSWEEP_PYTHON_TEST_ENV}" TIMEOUT 300)
  set_tests_properties(python_wheel_install PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  set_tests_properties(python_tests python_example_sweep_panda python_wheel_install PROPERTIES LABELS python)
endif()
