# The viewer's end-to-end test (web/e2e/viewer.e2e.mjs): headless Chromium against this build's
# planet-server, serving web/dist (scripts/install-deps.sh builds it). Screenshots land in
# web/test-results/.
find_program(PLANET_NODE node)
if(PLANET_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/playwright-core AND EXISTS /usr/bin/chromium)
  add_test(NAME WebViewerE2E
           COMMAND ${PLANET_NODE} e2e/viewer.e2e.mjs $<TARGET_FILE:planet-server>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
  # SwiftShader renders on the CPU: run alone, with time to spare.
  set_tests_properties(WebViewerE2E PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
else()
  message(STATUS "WebViewerE2E: not registered (needs node, web/node_modules and /usr/bin/chromium)")
endif()
