#!/usr/bin/env bash
# The io tests (config, mesh_io, atomic_file, input_limits) under gcc ASan + UBSan, built from
# the io, core and mesh_check sources alone (minutes, where `make sanitize` builds every layer).
#   scripts/sanitize_io.sh [BUILD_DIR]      default build-sanitize-io; used by `make sanitize-io`
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build-sanitize-io}
mkdir -p "$out"
flags=(-std=c++20 -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer
       -fno-sanitize-recover=undefined -I"$root/src" -I/usr/include/eigen3
       "-DSKINBOT_SOURCE_DIR=\"$root\"" "-DSKINBOT_TEST_DATA_DIR=\"$root/tests/data\"")
cc=(g++)
command -v ccache > /dev/null && cc=(ccache g++)
objs=()
for s in src/io/config src/io/mesh_io src/io/atomic_file src/io/input_limits src/mesh/mesh_check \
         src/mesh/signed_volume src/mesh/union_find tests/io/config_test tests/io/mesh_io_test \
         tests/io/atomic_file_test tests/io/input_limits_test; do
  o="$out/$(echo "$s" | tr / _).o"
  "${cc[@]}" "${flags[@]}" -c "$root/$s.cpp" -o "$o"
  objs+=("$o")
done
g++ -fsanitize=address,undefined "${objs[@]}" -ltomlplusplus -lgtest -lgtest_main -lpthread \
  -o "$out/test_io_sanitized"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$out/test_io_sanitized"
