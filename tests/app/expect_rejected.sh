#!/usr/bin/env bash
# Runs `activeslam_run --world FILE --validate` on a bad world file, which must be rejected:
# a non-zero exit that is not a crash (signal, abort), printable text only, and an error
# matching the regular expression on the file's first line ("# expect: REGEX").
# usage: expect_rejected.sh WORLD_FILE ACTIVESLAM_RUN
set -u
file=$1; run=$2
regex=$(head -n 1 "$file" | sed -n 's/^# expect: //p')
[ -n "$regex" ] || { echo "FAIL: $file has no '# expect: REGEX' first line"; exit 1; }
out=$("$run" --world "$file" --validate 2>&1); rc=$?
echo "$out"
if [ "$rc" -eq 0 ]; then echo "FAIL: exit 0, expected a rejection"; exit 1; fi
if [ "$rc" -ge 128 ]; then echo "FAIL: crashed with exit $rc"; exit 1; fi
# Messages quote the input; raw bytes of a binary file must not reach the terminal.
if LC_ALL=C grep -q '[^[:print:][:space:]]' <<<"$out"; then echo "FAIL: unprintable bytes in the message"; exit 1; fi
if ! grep -Eq -- "$regex" <<<"$out"; then echo "FAIL: message does not match /$regex/"; exit 1; fi
echo "OK: rejected with exit $rc"
