#!/usr/bin/env bash
# Runs a command and checks its exit status and that its combined output matches a regex.
# usage: cli_expect.sh EXPECTED_STATUS REGEX command [args...]
set -u
expected_status=$1; pattern=$2; shift 2
output=$("$@" 2>&1); status=$?
if [ "$status" -ne "$expected_status" ]; then
  printf 'exit status %s, expected %s; output:\n%s\n' "$status" "$expected_status" "$output"; exit 1
fi
if ! grep -Ezq -- "$pattern" <<<"$output"; then  # -z: a pattern may span lines
  printf 'output does not match /%s/:\n%s\n' "$pattern" "$output"; exit 1
fi
# With EXPECT_NO_FILE set, the command must not have created that path (bad input writes nothing).
if [ -n "${EXPECT_NO_FILE:-}" ] && [ -e "$EXPECT_NO_FILE" ]; then
  printf 'the command left %s behind; output:\n%s\n' "$EXPECT_NO_FILE" "$output"; exit 1
fi
