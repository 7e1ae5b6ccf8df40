include(GoogleTest)
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER test_sources EXCLUDE REGEX "/sanitizer/")
add_executable(pem_tests ${test_sources})
# Files in subfolders (extremes/) include the shared test headers.
target_include_directories(pem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_tests PRIVATE pem_renderer pem_api pem_cli pem_server pem_warnings GTest::gtest pem_oiio)
# The service tests run `pemrender serve` as a process too.
add_dependencies(pem_tests pemrender)
target_compile_definitions(pem_tests PRIVATE PEMRENDER_BINARY="$<TARGET_FILE:pemrender>")
# Tests that read ../shared find it relative to the source tree.
target_compile_definitions(pem_tests PRIVATE PEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(pem_tests PRIVATE ${CMAKE_DL_LIBS})
# bench_quality's pieces are tested through pem_bench, the program itself by running it.
target_link_libraries(pem_tests PRIVATE pem_bench)
target_compile_definitions(pem_tests PRIVATE PEM_BENCH_QUALITY="$<TARGET_FILE:bench_quality>")
add_dependencies(pem_tests bench_quality)
# Instrumented builds run several times slower; the reference-tracer cases need the room.
if(PEM_SANITIZE)
  set(pem_test_timeout 1500)
else()
  set(pem_test_timeout 300)
endif()
# Instrumented runs preload a dlclose that unloads nothing into the tests and every process
# they start (tests/sanitizer/keep_libraries_loaded.cpp says why). Itself uninstrumented,
# so that an uninstrumented program the tests start loads it as well.
set(pem_test_preload "")  # property-value pairs, empty when not instrumented
if(PEM_SANITIZE)
  add_library(pem_keep_libraries_loaded SHARED sanitizer/keep_libraries_loaded.cpp)
  target_compile_options(pem_keep_libraries_loaded PRIVATE -fno-sanitize=all)
  target_link_options(pem_keep_libraries_loaded PRIVATE -fno-sanitize=all)
  add_dependencies(pem_tests pem_keep_libraries_loaded)
  set(pem_test_preload ENVIRONMENT_MODIFICATION "LD_PRELOAD=set:${CMAKE_CURRENT_BINARY_DIR}/libpem_keep_libraries_loaded.so")
endif()
gtest_discover_tests(pem_tests
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES ENVIRONMENT "PEM_VALIDATION=1" ${pem_test_preload} TIMEOUT ${pem_test_timeout}
  DISCOVERY_TIMEOUT 60)

# Debian's python3-matplotlib belongs to Debian's interpreter; a python3 earlier on PATH
# (pyenv, a virtualenv) may lack it, so /usr/bin is looked in first.
find_program(PEM_PYTHON3 python3 HINTS /usr/bin REQUIRED)
foreach(check quality_figure_is_a_png_of_the_documented_size pem_build_figure_is_a_png_of_the_documented_size
        every_docs_figure_is_drawn_from_the_committed_json)
  add_test(NAME plot_figures.${check}
           COMMAND ${PEM_PYTHON3} -m unittest -v test_plot_figures.PlotFigures.test_${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
add_subdirectory(deploy)
add_subdirectory(bad-input)
add_subdirectory(soak)
add_subdirectory(web)
