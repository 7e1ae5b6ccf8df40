# The page (server/web/) in a real browser: Debian's chromium, headless, driven by
# playwright-core (scripts/install-test-tools.sh) against `pemrender serve` on a free
# loopback port.
find_program(PEM_WEB_NODE node REQUIRED)
add_test(NAME WebPage.UploadsRendersComparesAndShowsErrorsInABrowser
         COMMAND ${PEM_WEB_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/page.test.mjs
                 $<TARGET_FILE:pemrender> ${PROJECT_SOURCE_DIR}/.tools/node_modules
                 ${PROJECT_SOURCE_DIR}/../shared/assets ${CMAKE_CURRENT_BINARY_DIR})
# 77: ../shared or chromium is absent, said so on stderr.
set_tests_properties(WebPage.UploadsRendersComparesAndShowsErrorsInABrowser
                     PROPERTIES TIMEOUT 240 COST 30 SKIP_RETURN_CODE 77 ENVIRONMENT "PEM_VALIDATION=1")
