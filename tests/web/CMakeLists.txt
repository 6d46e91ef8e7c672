# Browser test of `kinsweep serve`: camera labelling by real clicks in Debian's chromium, driven
# by playwright-core from the page's npm packages (web/). Skipped (77) only without chromium.
if(NOT TARGET kinsweep_cli OR NOT KINSWEEP_WEB_NODE_MODULES)
  return()
endif()
add_test(NAME web.label_test COMMAND ${KINSWEEP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/label_test.mjs)
set_tests_properties(web.label_test PROPERTIES
  TIMEOUT 120
  SKIP_RETURN_CODE 77
  ENVIRONMENT "KINSWEEP_CLI=$<TARGET_FILE:kinsweep_cli>;KINSWEEP_NODE_MODULES=${KINSWEEP_WEB_NODE_MODULES};KINSWEEP_MODEL=${PROJECT_SOURCE_DIR}/models/justin_like/justin_like.yaml;KINSWEEP_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME web.cloud_test COMMAND ${KINSWEEP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/cloud_test.mjs)
set_tests_properties(web.cloud_test PROPERTIES
  TIMEOUT 120
  SKIP_RETURN_CODE 77
  ENVIRONMENT "KINSWEEP_CLI=$<TARGET_FILE:kinsweep_cli>;KINSWEEP_NODE_MODULES=${KINSWEEP_WEB_NODE_MODULES};KINSWEEP_MODEL=${PROJECT_SOURCE_DIR}/models/justin_like/justin_like.yaml;KINSWEEP_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}")
