#!/usr/bin/env bash
# The test suite, as CI runs it: sets up and builds build/ (Release) and runs every test there,
# then builds build-asan/ (AddressSanitizer + UBSan, tools/build.sh --sanitize) and runs the
# fast unit and cli tests there (not those labelled slow), then each libFuzzer target for 10 s
# (tools/fuzz.sh, in build-fuzz/). The netns and python tests run in build/ only: the netns ones run
# the executables the sanitized cli tests already run, over UDP multicast and under time limits
# fitted to Release speed; the python ones need the binding, which is not built sanitized (an
# uninstrumented python3 cannot load an ASan module without preloading ASan's runtime).
# A test that runs past 20 minutes (--timeout 1200; a few set their own) is a hang: it fails.
# Exit status: nonzero when either run has a failure or any sanitizer wrote a report.
set -euo pipefail
cd "$(dirname "$0")/.."

status=0
bash tools/build.sh
ctest --test-dir build --output-on-failure -j 2 --timeout 1200 || status=1

bash tools/build.sh --sanitize
# ASan's and LSan's reports go to files of their own, since the test scripts redirect or grep
# the output of the executables they run, which would hide a report on stderr. UBSan's runtime
# (a library apart from ASan's with gcc) writes to stderr whatever log_path says; it halts at
# the first report. Exit status 86 is one no executable gives by itself, so a test expecting a
# refusal does not take a sanitizer's exit for one.
reports=build-asan/sanitizer-reports
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="halt_on_error=1:exitcode=86:log_exe_name=1:log_path=$PWD/$reports/asan:detect_leaks=1:strict_init_order=1:check_initialization_order=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:exitcode=86:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
ctest --test-dir build-asan -L 'unit|cli' -LE slow --output-on-failure -j 2 --timeout 1200 || status=1
if compgen -G "$reports/*" > /dev/null; then
  echo "test.sh: sanitizer reports in $reports:" >&2
  for f in "$reports"/*; do
    echo "=== $f" >&2
    cat "$f" >&2
  done
  status=1
fi
unset ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS  # tools/fuzz.sh sets its own
bash tools/fuzz.sh --seconds 10 || status=1
exit "$status"
