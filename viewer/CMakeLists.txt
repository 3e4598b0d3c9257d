# The viewer's browser tests (label "browser"): node's test runner drives Debian's Chromium through
# puppeteer-core on pages that the irk command writes; the Python module is their kinematics
# reference. Where the viewer, Node.js, the npm packages or the browser is missing, the test fails
# and says which (it never passes quietly).
find_program(IRK_CHROMIUM_EXECUTABLE NAMES chromium chromium-browser)
if(NOT IRK_VIEWER_AVAILABLE)
  set(why "the viewer is not built: it needs node and viewer/node_modules (npm ci in viewer/)")
elseif(NOT IRK_PYTHON_BUILT)
  set(why "the Python module (the tests' kinematics reference) is not built")
elseif(NOT IRK_CHROMIUM_EXECUTABLE)
  set(why "no chromium on this machine (apt-get install chromium)")
endif()
if(why)
  add_test(NAME viewer.browser COMMAND ${CMAKE_COMMAND} -E echo "viewer.browser: ${why}")
  set_tests_properties(viewer.browser PROPERTIES LABELS browser WILL_FAIL ON)
  return()
endif()
add_test(NAME viewer.browser
         COMMAND ${IRK_NODE_EXECUTABLE} --test ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer.test.mjs)
set_tests_properties(viewer.browser PROPERTIES LABELS browser TIMEOUT 600 ENVIRONMENT
  "IRK_CLI=$<TARGET_FILE:irk_cli>;IRK_CAMERA_PAGE=$<TARGET_FILE:camera_view_page>;IRK_PROJECT_DIR=${PROJECT_SOURCE_DIR};IRK_CHROMIUM=${IRK_CHROMIUM_EXECUTABLE};IRK_PYTHON=${IRK_PYTHON_EXECUTABLE};PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;IRK_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR};IRK_SCREENSHOT_OUT=${CMAKE_CURRENT_BINARY_DIR}/screenshot.png")
