#!/usr/bin/env bash
# Refreshes tests/ctest_costs.txt, the start order of `ctest -j` on a fresh build directory,
# from the test times ctest recorded in a build directory (default: build).
#
# ctest starts the most expensive tests first when it knows their cost; a fresh clone knows
# none, so the longest end-to-end tests could start last and run alone on one core while the
# other idles (measured: ctest -j2 479 s wall for 822 s of tests, against 411 s if both cores
# stay busy). tests/CMakeLists.txt copies this file into a new build directory's
# Testing/Temporary/CTestCostData.txt; ctest then keeps it up to date there. A stale entry only
# changes the order in which tests start, never which tests run or what they check.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
src="$build/Testing/Temporary/CTestCostData.txt"
[ -f "$src" ] || { echo "update_test_costs: no $src (run ctest in $build first)" >&2; exit 1; }
# ctest's own format (name, runs, mean seconds; no comment lines: ctest reads every line).
{
  # Only the cost lines (ctest's failed-test list after '---' is dropped), tests of 1 s or more
  # (the order of the short ones does not matter), the runs reset to 1.
  awk '$0 == "---" { exit } NF >= 3 && $NF + 0 >= 1.0 { $(NF - 1) = 1; print }' "$src" | sort
} > tests/ctest_costs.txt.tmp
mv tests/ctest_costs.txt.tmp tests/ctest_costs.txt
echo "update_test_costs: $(wc -l < tests/ctest_costs.txt) tests in tests/ctest_costs.txt"
