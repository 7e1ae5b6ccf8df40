# Registers a GoogleTest binary's cases with CTest in shards: one CTest test per suite, a
# large suite split into parts of at most SHARD_SIZE cases. Each process pays the program's
# start (hundreds of shared libraries) and, for GPU cases, a Vulkan instance and device;
# one process per case spent most of an instrumented run on that.
#
# Script mode, run after each link of the binary:
#   cmake -D TEST_EXECUTABLE=... -D CTEST_FILE=... -D SHARD_SIZE=... -D WORKING_DIRECTORY=...
#         -D TEST_PROPERTIES=<|-separated property/value pairs>
#         -D SLOW_SUITES=<|-separated suites> -P gtest_shards.cmake
# A slow suite's cases run one per test, started first: CTest has no costs to order by on
# a fresh build, and a long case started last is the run's tail.
cmake_minimum_required(VERSION 3.25)

execute_process(
  COMMAND "${TEST_EXECUTABLE}" --gtest_list_tests
  WORKING_DIRECTORY "${WORKING_DIRECTORY}"
  OUTPUT_VARIABLE listing
  RESULT_VARIABLE listed
  TIMEOUT 60)
if(NOT listed EQUAL 0)
  message(FATAL_ERROR "listing the cases of ${TEST_EXECUTABLE} failed (${listed}):\n${listing}")
endif()

# The pairs come "|"-separated: a list would not survive the custom command's arguments.
string(REPLACE "|" ";" properties "${TEST_PROPERTIES}")
string(REPLACE "|" ";" slow_suites "${SLOW_SUITES}")

set(suites "")
string(REPLACE "\n" ";" lines "${listing}")
foreach(line IN LISTS lines)
  # "Suite.  # TypeParam = ..." and "  Case  # GetParam() = ..." carry comments.
  string(REGEX REPLACE " +#.*$" "" line "${line}")
  if(line MATCHES "^([^ ].*)\\.$")
    set(suite "${CMAKE_MATCH_1}")
    list(APPEND suites "${suite}")
    string(MAKE_C_IDENTIFIER "${suite}" key)
    set(cases_${key} "")
  elseif(line MATCHES "^  ([^ ]+)$")
    list(APPEND cases_${key} "${CMAKE_MATCH_1}")
  endif()
endforeach()

set(script "")
foreach(suite IN LISTS suites)
  string(MAKE_C_IDENTIFIER "${suite}" key)
  list(LENGTH cases_${key} count)
  if(count EQUAL 0)
    continue()
  endif()
  set(size ${SHARD_SIZE})
  set(cost "")
  if(suite IN_LIST slow_suites)
    set(size 1)
    set(cost "COST;1000")
  endif()
  math(EXPR parts "(${count} + ${size} - 1) / ${size}")
  math(EXPR last_part "${parts} - 1")
  foreach(part RANGE ${last_part})
    if(parts EQUAL 1)
      set(name "${suite}")
      set(filter "${suite}.*")
    elseif(size EQUAL 1)
      list(GET cases_${key} ${part} case)
      set(name "${suite}.${case}")
      set(filter "${suite}.${case}")
    else()
      math(EXPR number "${part} + 1")
      set(name "${suite}.part${number}of${parts}")
      set(filter "")
      # Cases are dealt round-robin so each part gets a share of a suite's slow ones.
      set(index 0)
      foreach(case IN LISTS cases_${key})
        math(EXPR owner "${index} % ${parts}")
        if(owner EQUAL part)
          string(APPEND filter "${suite}.${case}:")
        endif()
        math(EXPR index "${index} + 1")
      endforeach()
      string(REGEX REPLACE ":$" "" filter "${filter}")
    endif()
    string(APPEND script "add_test([=[${name}]=] [=[${TEST_EXECUTABLE}]=] [=[--gtest_filter=${filter}]=])\n")
    string(APPEND script "set_tests_properties([=[${name}]=] PROPERTIES WORKING_DIRECTORY [=[${WORKING_DIRECTORY}]=]")
    foreach(item IN LISTS properties cost)
      string(APPEND script " [=[${item}]=]")
    endforeach()
    string(APPEND script ")\n")
  endforeach()
endforeach()
file(WRITE "${CTEST_FILE}" "${script}")
