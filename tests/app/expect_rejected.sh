#!/usr/bin/env bash
# Runs a command that must reject its input: a non-zero exit that is not a crash (signal,
# abort), and an error message matching the given regular expression.
# usage: expect_rejected.sh REGEX COMMAND [ARGS...]
set -u
regex=$1; shift
out=$("$@" 2>&1); rc=$?
echo "$out"
if [ "$rc" -eq 0 ]; then echo "FAIL: exit 0, expected a rejection"; exit 1; fi
if [ "$rc" -ge 128 ]; then echo "FAIL: crashed with exit $rc"; exit 1; fi
if ! grep -Eq -- "$regex" <<<"$out"; then echo "FAIL: message does not match /$regex/"; exit 1; fi
echo "OK: rejected with exit $rc"
