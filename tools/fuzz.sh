#!/usr/bin/env bash
# Coverage-guided fuzzing of every parser of outside input (fuzz/*_fuzz.cpp, docs/hardening.md):
# builds the libFuzzer targets with clang, ASan and UBSan in build-fuzz/, runs each for a
# while on a scratch copy of its seed corpus (fuzz/corpus/NAME) and its regression inputs
# (fuzz/regressions/NAME), and prints per target: executions, executions per second,
# coverage (libFuzzer's cov and ft) and findings. Exits 1 when any target crashed, leaked,
# hung or reported a sanitizer error; the inputs that did it stay in the run's folder.
#
# usage: tools/fuzz.sh [--seconds N] [--only NAME] [--merge] [--build-dir DIR]
#   --seconds N  per target (default 60)
#   --only NAME  one target (world, model_card, network, robot_config, rawlog, lcm)
#   --merge      add the inputs that found new coverage to fuzz/corpus/NAME (minimised by
#                libFuzzer's -merge=1); without it the committed corpus is left as it is
#   --build-dir DIR  (default build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."

SECONDS_PER_TARGET=60
ONLY=""
MERGE=0
B=build-fuzz
while (($#)); do
  case $1 in
    --seconds) SECONDS_PER_TARGET=$2; shift 2 ;;
    --only) ONLY=$2; shift 2 ;;
    --merge) MERGE=1; shift ;;
    --build-dir) B=$2; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $SECONDS_PER_TARGET =~ ^[0-9]+$ ]] && ((SECONDS_PER_TARGET > 0)) ||
  { echo "fuzz.sh: --seconds takes a whole number > 0, got '$SECONDS_PER_TARGET'" >&2; exit 2; }

TARGETS=(world model_card network robot_config rawlog lcm kobuki rplidar bag)
if [ -n "$ONLY" ]; then
  [[ " ${TARGETS[*]} " == *" $ONLY "* ]] ||
    { echo "fuzz.sh: no target '$ONLY' (known: ${TARGETS[*]})" >&2; exit 2; }
  TARGETS=("$ONLY")
fi

command -v clang++-14 >/dev/null ||
  { echo "fuzz.sh: clang++-14 is missing; install it with: bash tools/setup.sh" >&2; exit 2; }

# Only the fuzz targets and the libraries they link are built; the rest of the project
# (tests, benchmark, Python binding, executables) is left out of this tree.
if [ ! -f "$B/build.ninja" ]; then
  nice cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++-14 -DACTIVESLAM_BUILD_FUZZ=ON -DACTIVESLAM_BUILD_TESTS=OFF \
    -DACTIVESLAM_BUILD_BENCH=OFF -DACTIVESLAM_BUILD_PYTHON=OFF >/dev/null
fi
build_targets=()
for t in "${TARGETS[@]}"; do build_targets+=("activeslam_fuzz_$t"); done
nice cmake --build "$B" -j "${JOBS:-2}" --target "${build_targets[@]}"

RUN=$B/runs/$(date -u +%Y%m%dT%H%M%SZ)
mkdir -p "$RUN"
# Leaks and UBSan reports are findings like crashes: libFuzzer stops at the first of them.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# MRPT's deserializers (not instrumented, not ours) trust the file: they size arrays from its
# counts before reading the elements (a few corrupt bytes of a rawlog claim gigabytes, which
# the malloc or RSS limit stops as an out-of-memory), and some dereference a null object
# read where another type was expected (SIGSEGV). read_rawlog cannot check a count or a type
# before MRPT reads it without a parser of every MRPT class of its own (docs/hardening.md),
# so for the rawlog target libFuzzer runs in fork mode, going on past such inputs; each is
# replayed and counted as upstream only when MRPT made the allocation or the faulting
# access (classify). Anything else is a finding as in every other target.
UPSTREAM_TARGETS=" rawlog "

# Prints "upstream" when input $2 of target binary $1 fails inside MRPT, else "ours":
#   out of memory: the first stack of the report (the allocation that broke the malloc
#     limit, or the largest live allocation site when the RSS limit was hit) reaches a
#     frame in libmrpt-*.so before any frame of this project;
#   an AddressSanitizer report (SEGV, overflow, ...): the faulting frame, past the
#     sanitizer's interceptors, is in libmrpt-*.so.
# An abort (an exception escaping, UBSan) and a leak are always ours.
classify() {
  "$1" -rss_limit_mb=2048 -malloc_limit_mb=1024 "$2" 2>&1 | awk '
    /ERROR: libFuzzer: out-of-memory \(/ { mode = "oom"; next }
    /ERROR: AddressSanitizer: / && !/leak/ { mode = "asan"; next }
    mode != "" && /^ *#[0-9]+ 0x/ {
      if ($2 == "#0" && seen) { print "ours"; exit }  # a second stack: none of the first was MRPT
      seen = 1
      if (mode == "asan" && / in (__asan_|__interceptor_|mem(cpy|move|set|cmp)|str[a-z]*) /) next
      if ($0 ~ / in (activeslam::|LLVMFuzzerTestOneInput)/) { print "ours"; exit }
      if ($0 ~ /\(\/[^ ]*libmrpt-[a-z]+\.so/) { print "upstream"; exit }
      if (mode == "asan") { print "ours"; exit }
    }
    END { print "ours" }' | head -1
}

failed=()
printf '%-13s %10s %8s %6s %7s %6s %9s  %s\n' target execs exec/s cov ft corpus peak_MiB result
for t in "${TARGETS[@]}"; do
  dir=$RUN/$t
  mkdir -p "$dir/artifacts" "$dir/corpus"
  cp fuzz/corpus/"$t"/* "$dir/corpus/"
  seeds=("$dir/corpus")
  [ -d fuzz/regressions/"$t" ] && seeds+=(fuzz/regressions/"$t")
  mode=()
  [[ $UPSTREAM_TARGETS == *" $t "* ]] && mode=(-fork=1 -ignore_ooms=1 -ignore_crashes=1 -ignore_timeouts=0)
  rc=0
  # -timeout: one input taking longer is a hang; -rss_limit_mb and -malloc_limit_mb: a
  # parser that lets a few bytes claim gigabytes is a finding too.
  nice "$B/activeslam_fuzz_$t" "${mode[@]}" -max_total_time="$SECONDS_PER_TARGET" \
    -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -artifact_prefix="$dir/artifacts/" "${seeds[@]}" >"$dir/log.txt" 2>&1 || rc=$?
  final_stat() { sed -n "s/^stat::$1: *//p" "$dir/log.txt" | tail -1; }
  peak=$(final_stat peak_rss_mb)
  if ((${#mode[@]})); then
    # Fork mode prints no final stats: the last status line has the totals.
    last=$(grep -E '^#[0-9]+: cov:' "$dir/log.txt" | tail -1 || true)
    execs=$(sed -n 's/^#\([0-9]*\):.*/\1/p' <<<"$last")
    secs=$(sed -n 's/.* time: \([0-9]*\)s.*/\1/p' <<<"$last")
    rate=$( ((${secs:-0} > 0)) && echo $((execs / secs)) || echo "?")
  else
    last=$(grep -E '^#[0-9]+' "$dir/log.txt" | tail -1 || true)
    execs=$(final_stat number_of_executed_units)
    rate=$(final_stat average_exec_per_sec)
  fi
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")
  upstream=0
  if ((${#mode[@]})); then
    mkdir -p "$dir/upstream"
    for f in "$dir"/artifacts/oom-* "$dir"/artifacts/crash-*; do
      [ -e "$f" ] || continue
      if [ "$(classify "$B/activeslam_fuzz_$t" "$f")" = upstream ]; then
        mv "$f" "$dir/upstream/"
        upstream=$((upstream + 1))
      fi
    done
    ((upstream > 0)) || rmdir "$dir/upstream"
  fi
  found=$(find "$dir/artifacts" -type f | wc -l)
  # Fork mode exits with the code of the last job it stopped (71: out of memory, 1: a crash),
  # even when told to go on past it; the artifacts left over say whether any was ours.
  ((${#mode[@]} == 0 || upstream == 0)) || rc=0
  if ((rc != 0 || found > 0)); then
    result="FAILED (exit $rc, $found input(s) in $dir/artifacts)"
    failed+=("$t")
  else
    result="ok, 0 crashes"
  fi
  if ((upstream > 0)); then
    n_oom=$(find "$dir/upstream" -name 'oom-*' | wc -l)
    result+="; upstream in MRPT: $n_oom out-of-memory, $((upstream - n_oom)) crash input(s) in $dir/upstream"
  fi
  printf '%-13s %10s %8s %6s %7s %6s %9s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" \
    "${ft:-?}" "${corp:-?}" "${peak:--}" "$result"
  if ((MERGE)); then
    "$B/activeslam_fuzz_$t" -merge=1 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
      fuzz/corpus/"$t" "$dir/corpus" >"$dir/merge.txt" 2>&1 ||
      echo "fuzz.sh: merging into fuzz/corpus/$t failed, see $dir/merge.txt" >&2
  fi
  # The grown corpus is scratch; the log and any findings stay.
  rm -rf "$dir/corpus"
  ((found > 0)) || rmdir "$dir/artifacts"
done

echo "fuzz.sh: logs in $RUN"
if ((${#failed[@]})); then
  echo "fuzz.sh: findings in ${failed[*]}: the first report of each is in $RUN/NAME/log.txt;" \
       "reproduce with $B/activeslam_fuzz_NAME $RUN/NAME/artifacts/FILE" >&2
  exit 1
fi
