# The viewer's tests, always registered: a missing dependency (node, web/node_modules, Chromium,
# web/dist) skips them on a developer's machine and fails them in CI (CI=true); run_web_test.sh
# decides when the test runs.
# - WebNodeTests: `npm test` (web/test/: LOD selection, tile cache, decoders, URLs, the glTF
#   validator and three.js loading of the golden glb).
# - WebViewerE2E (web/e2e/viewer.e2e.mjs): headless Chromium against this build's planet-server,
#   serving web/dist (scripts/install-deps.sh builds it). Screenshots land in web/test-results/.
# - WebCesiumE2E (web/e2e/cesium.e2e.mjs): the CesiumJS page (web/cesium/, in web/dist/cesium)
#   in headless Chromium, the planet's 3D Tiles tileset from orbit down to the mountains.
# - Web3dTilesWalk (web/e2e/tiles3d-walk.mjs): a second 3D Tiles implementation
#   (3d-tiles-renderer) in node walking the tileset to level >= 8, every glb through the Khronos
#   glTF validator.
set(run_web_test ${CMAKE_CURRENT_SOURCE_DIR}/run_web_test.sh)
add_test(NAME WebNodeTests COMMAND bash ${run_web_test} unit $<TARGET_FILE:planet-server>)
set_tests_properties(WebNodeTests PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME WebViewerE2E COMMAND bash ${run_web_test} e2e $<TARGET_FILE:planet-server>)
# SwiftShader renders on the CPU: run alone, with time to spare.
set_tests_properties(WebViewerE2E PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# - WebGroundE2E (web/e2e/ground.e2e.mjs, issue 11): the ground preset flown from orbit to leaf
#   level >= 26 over the highest mountain, the eye above the surface at every step.
add_test(NAME WebGroundE2E COMMAND bash ${run_web_test} ground $<TARGET_FILE:planet-server>)
set_tests_properties(WebGroundE2E PROPERTIES TIMEOUT 1500 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
add_test(NAME WebCesiumE2E COMMAND bash ${run_web_test} cesium $<TARGET_FILE:planet-server>)
set_tests_properties(WebCesiumE2E PROPERTIES TIMEOUT 1500 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
add_test(NAME Web3dTilesWalk COMMAND bash ${run_web_test} tiles3d $<TARGET_FILE:planet-server>)
set_tests_properties(Web3dTilesWalk PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
