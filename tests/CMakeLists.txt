file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER test_sources EXCLUDE REGEX "/sanitizer/")
add_executable(pem_tests ${test_sources})
# Files in subfolders (extremes/) include the shared test headers.
target_include_directories(pem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pem_tests PRIVATE pem_renderer pem_api pem_cli pem_server pem_warnings GTest::gtest pem_oiio)
# Parsed once, not per file (1.4 s and 2.5 s a file).
target_precompile_headers(pem_tests PRIVATE <gtest/gtest.h> <nlohmann/json.hpp>)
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
# One CTest test per suite, large suites in parts (cmake/gtest_shards.cmake says why).
set(pem_test_properties ENVIRONMENT "PEM_VALIDATION=1" ${pem_test_preload} TIMEOUT ${pem_test_timeout})
list(JOIN pem_test_properties "|" pem_test_properties)
set(pem_tests_ctest_file ${CMAKE_CURRENT_BINARY_DIR}/pem_tests_shards.cmake)
add_custom_command(TARGET pem_tests POST_BUILD
  COMMAND ${CMAKE_COMMAND}
          -D TEST_EXECUTABLE=$<TARGET_FILE:pem_tests>
          -D CTEST_FILE=${pem_tests_ctest_file}
          -D SHARD_SIZE=12
          -D SLOW_SUITES=ReferenceTracerCases/ReferenceTracerAgainstCycles
          -D WORKING_DIRECTORY=${PROJECT_SOURCE_DIR}
          "-DTEST_PROPERTIES=${pem_test_properties}"
          -P ${PROJECT_SOURCE_DIR}/cmake/gtest_shards.cmake
  VERBATIM)
# A change to how the cases are sharded relinks the binary, which lists them again.
set_property(TARGET pem_tests APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/gtest_shards.cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/pem_tests_include.cmake
  "if(EXISTS [=[${pem_tests_ctest_file}]=])\n"
  "  include([=[${pem_tests_ctest_file}]=])\n"
  "else()\n"
  "  add_test(pem_tests_NOT_BUILT pem_tests_NOT_BUILT)\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/pem_tests_include.cmake)

# Debian's python3-matplotlib belongs to Debian's interpreter; a python3 earlier on PATH
# (pyenv, a virtualenv) may lack it, so /usr/bin is looked in first.
find_program(PEM_PYTHON3 python3 HINTS /usr/bin REQUIRED)
foreach(check quality_figure_is_a_png_of_the_documented_size a_materials_sweep_draws_both_tracer_models
        pem_build_figure_is_a_png_of_the_documented_size every_docs_figure_is_drawn_from_the_committed_json)
  add_test(NAME plot_figures.${check}
           COMMAND ${PEM_PYTHON3} -m unittest -v test_plot_figures.PlotFigures.test_${check}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
add_subdirectory(deploy)
add_subdirectory(bad-input)
add_subdirectory(soak)
add_subdirectory(web)
