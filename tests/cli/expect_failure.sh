#!/usr/bin/env bash
# expect_failure.sh OUT_DIR EXPECTED_SUBSTRING -- COMMAND...
# Passes when COMMAND exits non-zero, prints exactly one line on stderr containing
# EXPECTED_SUBSTRING (case-insensitive), and leaves OUT_DIR empty or absent.
set -u
out_dir=$1; expected=$2; shift 3
rm -rf "$out_dir"
stderr_file=$(mktemp)
"$@" >/dev/null 2>"$stderr_file"
rc=$?
lines=$(grep -c . "$stderr_file" || true)
msg=$(cat "$stderr_file"); rm -f "$stderr_file"
if [ "$rc" -eq 0 ]; then echo "FAIL: exit 0 (expected failure)"; exit 1; fi
if [ "$lines" -ne 1 ]; then echo "FAIL: $lines lines on stderr: $msg"; exit 1; fi
if ! printf '%s' "$msg" | grep -qi -- "$expected"; then echo "FAIL: stderr '$msg' lacks '$expected'"; exit 1; fi
if [ -d "$out_dir" ] && [ -n "$(ls -A "$out_dir")" ]; then echo "FAIL: files left in $out_dir"; ls -A "$out_dir"; exit 1; fi
echo "ok: rc=$rc: $msg"
