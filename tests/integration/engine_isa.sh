#!/usr/bin/env bash
# The AVX2 copy of libgranum (lib/glibc-hwcaps/x86-64-v3, engine compiled for AVX2 without FMA) together with the
# plugins' AVX2 builds ends two scenarios -- spheres with the Euler integrator, and wheat clumps poured by rain
# with every observer -- in the same state bit for bit, with the same CSV files, as the baseline builds.
# usage: engine_isa.sh GRANUM_EXE SCENARIO...
set -euo pipefail
granum=$1
shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
baseline=(env GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2 GRANUM_ISA=baseline)
"$granum" --version > "$work/v_auto.txt"
"${baseline[@]}" "$granum" --version > "$work/v_base.txt"
cat "$work/v_auto.txt"
grep -q "engine build: baseline" "$work/v_base.txt" || { echo "the tunable did not select the baseline engine"; cat "$work/v_base.txt"; exit 1; }
grep -q "plugin builds: baseline" "$work/v_base.txt" || { echo "GRANUM_ISA=baseline did not select the baseline plugins"; exit 1; }
if ! grep -q "engine build: avx2" "$work/v_auto.txt"; then
  # Nothing to compare: a CPU below x86-64-v3, or a build without ISA variants (GRANUM_ISA_VARIANTS=OFF).
  echo "skipped: this process runs the baseline engine (no AVX2 copy for this CPU or build)"
  exit 0
fi
digest() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["state_digest"])' "$1"; }
for scenario in "$@"; do
  name=$(basename "$scenario" .toml)
  "$granum" run "$scenario" --output "$work/$name.avx2" > "$work/$name.avx2.txt" 2>&1 || { cat "$work/$name.avx2.txt"; exit 1; }
  "${baseline[@]}" "$granum" run "$scenario" --output "$work/$name.base" > "$work/$name.base.txt" 2>&1 ||
    { cat "$work/$name.base.txt"; exit 1; }
  a=$(digest "$work/$name.avx2/results.json"); b=$(digest "$work/$name.base/results.json")
  echo "$name: state digest avx2 $a, baseline $b"
  [ "$a" = "$b" ] || { echo "$name: the AVX2 builds end in another state"; exit 1; }
  n=0
  for f in "$work/$name.base"/*.csv; do
    cmp "$f" "$work/$name.avx2/$(basename "$f")" || { echo "$name: $(basename "$f") differs"; exit 1; }
    n=$((n + 1))
  done
  [ "$n" -gt 0 ] || { echo "$name: no CSV output to compare"; exit 1; }
done
echo "same bits"
