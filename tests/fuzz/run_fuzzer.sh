#!/bin/sh
# Runs one libFuzzer target of tests/fuzz, for CTest (label fuzz) and scripts/fuzz.
#
# usage: run_fuzzer.sh EXE NAME DICT WORKDIR SHARED_DIR replay|SECONDS
#   replay   runs every file of tests/data/fuzz-regressions/NAME/ once (each is a bug found
#            and fixed); passes when none crashes.
#   SECONDS  fuzzes for that long from WORKDIR/corpus (kept between runs, so coverage grows)
#            and the seeds made from the shipped scenes (make_seeds.py); a crash, leak, hang
#            (over 30 s for one input) or sanitizer report fails, its input saved in
#            WORKDIR/artifacts/. The last line of libFuzzer's status (executions, cov, ft) and
#            its final statistics are printed. Inputs are at most 80 KB, as the seeds
#            (make_seeds.py).
set -u
exe=$1 name=$2 dict=$3 work=$4 shared=$5 mode=$6
here=$(cd "$(dirname "$0")" && pwd)
source=$(cd "$here/../.." && pwd)
# halt_on_error: a UBSan report is a failure, not a line in a log. Leaks are checked (libFuzzer
# reports them with -detect_leaks, on by default under ASan).
# new_delete_type_mismatch=0: OpenImageIO 2.4's TextureSystem::destroy deletes its object with
# a sized delete of the wrong type, inside the library (docs/robustness.md).
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1:new_delete_type_mismatch=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
common="-rss_limit_mb=3072 -malloc_limit_mb=2048 -timeout=30"

if [ "$mode" = replay ]; then
    dir="$source/tests/data/fuzz-regressions/$name"
    set --
    if [ -d "$dir" ]; then
        for f in "$dir"/*; do [ -f "$f" ] && set -- "$@" "$f"; done
    fi
    if [ $# -eq 0 ]; then
        echo "fuzz $name: no regression inputs in $dir"
        exit 0
    fi
    echo "fuzz $name: replaying $# regression input(s)"
    # shellcheck disable=SC2086
    exec "$exe" $common "$@"
fi

rm -rf "$work/seeds"
mkdir -p "$work/corpus" "$work/seeds" "$work/artifacts" || exit 1
# Absolute: the noise_command target runs in a folder of its own.
work=$(cd "$work" && pwd)
python3 "$here/make_seeds.py" "$name" "$work/seeds" "$source" "$shared" || exit 1
log="$work/last-run.log"
# shellcheck disable=SC2086
"$exe" $common -max_len=81920 -max_total_time="$mode" -dict="$dict" -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" "$work/corpus" "$work/seeds" >"$log" 2>&1
status=$?
grep -E '^#[0-9]+' "$log" | tail -n 1
grep -E '^stat::' "$log"
if [ $status -ne 0 ]; then
    echo "fuzz $name: FAILED (status $status); log $log, input in $work/artifacts/"
    grep -E 'ERROR|runtime error|finding|Assertion|SUMMARY' "$log" | head -n 20
    exit 1
fi
echo "fuzz $name: no finding in $mode s; corpus $work/corpus"
