# Writes the ctest entries of one GoogleTest executable, one per test suite (run after each
# build of the executable, in CMake's script mode):
#   cmake -D EXE=<executable> -D NAME=<entry prefix> -D OUT=<file> -D WORKDIR=<dir>
#         -D LABELS=<label,label> -P discover_suites.cmake
# Every test of a suite runs in one process: a suite's fixtures (a designed robot, a loaded
# model, usually a function-local static) are built once instead of once per test, and a
# process starts once per suite instead of once per test (measured in README, "CI time").
# ctest names the entries <NAME>/<suite> (e.g. pipeline/PlanCommand); `ctest -R Suite` and
# `ctest -L label` select them as before, and a failing entry prints the suite's whole output,
# which names the failing test.
cmake_minimum_required(VERSION 3.20)
foreach(v EXE NAME OUT WORKDIR LABELS)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "discover_suites.cmake: -D ${v}=... is required")
  endif()
endforeach()
execute_process(COMMAND ${EXE} --gtest_list_tests
                OUTPUT_VARIABLE listing ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 60)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "discover_suites.cmake: ${EXE} --gtest_list_tests failed (${rc}): ${err}")
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(suites)
foreach(line IN LISTS lines)
  # A suite line starts in column 1 and ends its name with '.', e.g. "SkinShell." or
  # "BuiltInRobots/SpacetimeDerivatives.  # TypeParam = ..."; test lines are indented.
  if(line MATCHES "^([A-Za-z_][A-Za-z0-9_/]*)\\.")
    list(APPEND suites ${CMAKE_MATCH_1})
  endif()
endforeach()
list(REMOVE_DUPLICATES suites)
string(REPLACE "," ";" LABELS "${LABELS}")
set(text "")
foreach(s IN LISTS suites)
  set(entry "${NAME}/${s}")
  string(APPEND text
    "add_test([=[${entry}]=] [==[${EXE}]==] [==[--gtest_filter=${s}.*]==])\n"
    "set_tests_properties([=[${entry}]=] PROPERTIES WORKING_DIRECTORY [==[${WORKDIR}]==]"
    " LABELS [==[${LABELS}]==])\n")
endforeach()
file(WRITE "${OUT}.tmp" "${text}")
file(RENAME "${OUT}.tmp" "${OUT}")
