#!/usr/bin/env bash
# Runs each libFuzzer target of tests/fuzz for SECONDS, one after the other, from its seed
# corpus (scripts/fuzz_seeds.py). Used by `make fuzz FUZZ_SECONDS=N`.
#   scripts/run_fuzz.sh FUZZ_BUILD_DIR SECONDS TARGET...
# A finding (crash, sanitizer report, > 10 s per input, > 2 GB RSS) stops that target; its
# input is in FUZZ_BUILD_DIR/findings/<target>/ and the script exits 1 after all targets ran.
# Per target: FUZZ_BUILD_DIR/logs/<target>.log; the summary (runs, exec/s, findings) is
# printed and written to FUZZ_BUILD_DIR/fuzz_summary.txt.
set -uo pipefail
dir=$1
seconds=$2
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$dir/logs" "$dir/corpus" "$dir/findings"
rm -rf "$dir/seeds"
python3 "$root/scripts/fuzz_seeds.py" "$dir/seeds"
summary="$dir/fuzz_summary.txt"
: > "$summary"
failed=0
for t in "$@"; do
  mkdir -p "$dir/corpus/$t" "$dir/findings/$t"
  log="$dir/logs/$t.log"
  # Scratch files of the harnesses go to a private temporary directory per target.
  tmp=$(mktemp -d)
  TMPDIR=$tmp "$dir/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$dir/findings/$t/" \
    "$dir/corpus/$t" "$dir/seeds/$t" > "$log" 2>&1
  rc=$?
  rm -rf "$tmp"
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  eps=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  if [ $rc -eq 0 ]; then verdict="no finding"; else verdict="FINDING (exit $rc, see $log)"; failed=1; fi
  line=$(printf '%-12s %6ss %9s runs %7s exec/s  %-10s %s' "$t" "$seconds" "${runs:-?}" "${eps:-?}" "${cov:-}" "$verdict")
  echo "$line" | tee -a "$summary"
done
exit $failed
