#!/usr/bin/env bash
# A campaign point whose simulation fails is recorded as failed with its error, the campaign goes on, and the
# analysis refuses to fit on the incomplete design unless --drop-failed (then it names the dropped point).
set -euo pipefail
granum="$1"; study="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
set +e
"$granum" study run "$study" --output "$work/c" > "$work/out.txt" 2> "$work/err.txt"
rc=$?
set -e
cat "$work/out.txt" "$work/err.txt"
[ "$rc" -eq 3 ] || { echo "expected exit code 3 (incomplete design), got $rc"; exit 1; }
grep -q "refusing to fit" "$work/err.txt"
# 9 points: 8 done, 1 failed, with the validation error recorded in results.csv
[ "$(grep -c ',done' "$work/c/results.csv")" -eq 8 ] || { echo "the other points did not all run"; exit 1; }
grep ',failed' "$work/c/results.csv" | grep -q "restitution" || { echo "failed point without its error"; cat "$work/c/results.csv"; exit 1; }
[ ! -f "$work/c/fit_ke.json" ] || { echo "fitted an incomplete design"; exit 1; }
# With --drop-failed the fit is made on the 8 points and the dropped one is named.
"$granum" study run "$study" --output "$work/c" --resume --drop-failed > "$work/out2.txt" 2> "$work/err2.txt" || { cat "$work/out2.txt" "$work/err2.txt"; exit 1; }
grep -q "fitting without 1 failed point" "$work/err2.txt"
grep -q "p0" "$work/err2.txt"
test -f "$work/c/fit_ke.json"
echo "failed point recorded, campaign completed, fit refused until --drop-failed"
