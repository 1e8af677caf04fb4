#!/usr/bin/env bash
# A run killed with SIGKILL mid-way and restarted from its last checkpoint ends bit for bit as the uninterrupted run
# (same state digest, same results.json numbers, same observer files), also when restarted with another thread
# count, and when the scenario file is gone by then (the checkpoint carries the resolved scenario); a corrupted
# checkpoint is refused with exit code 2.
set -euo pipefail
granum="$1"; scenario="$2"
# GRANUM_TEST_REDUCED=1 (CI's sanitizer pass): 40 seeds and 0.35 s, the same checks
reduced=()
[ "${GRANUM_TEST_REDUCED:-0}" = 1 ] && reduced=(--set inserters.fill.count=40 --set simulation.duration=0.35)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$granum" run "$scenario" "${reduced[@]}" --output "$work/full" > "$work/full.txt" 2>&1
# The same run from the first run's resolved scenario (a scenario file of its own, removed before the last restart
# below), killed once a few checkpoints exist (waiting for the third so that settling is over).
mkdir "$work/src"
cp "$work/full/scenario.resolved.toml" "$work/src/s.toml"
"$granum" run "$work/src/s.toml" --output "$work/killed" > "$work/killed.txt" 2>&1 &
pid=$!
for _ in $(seq 1 30000); do
  n=$( (ls "$work/killed/checkpoints" 2>/dev/null || true) | grep -c '\.gck$' || true)
  [ "$n" -ge 3 ] && break
  sleep 0.02
done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
[ ! -f "$work/killed/results.json" ] || { echo "the run finished before it could be killed: make it longer"; exit 1; }
last=$(ls "$work/killed/checkpoints"/*.gck | sort | tail -1)
echo "killed; restarting from $last"
cp "$last" "$work/bad.gck"  # corrupted below (the restarted run prunes old checkpoints)
first=$(ls "$work/killed/checkpoints"/*.gck | sort | head -1)
cp "$first" "$work/first.gck"  # written while settling (pouring), restarted into another folder below
# A scenario or --set is refused with --restart (the checkpoint carries its own).
if "$granum" run "$work/src/s.toml" --restart "$last" > /dev/null 2>&1; then echo "accepted a scenario with --restart"; exit 1; fi
"$granum" run --restart "$last" --threads 2 > "$work/restart.txt" 2>&1 || { cat "$work/restart.txt"; exit 1; }
digest() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["state_digest"])' "$1"; }
numbers() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d["steps"], d["simulated_time_s"], sorted(d["results"].items()), d["failures"])' "$1"; }
a=$(digest "$work/full/results.json"); b=$(digest "$work/killed/results.json")
echo "state digest uninterrupted $a, killed + restarted $b"
[ "$a" = "$b" ] || { echo "restarted run differs"; exit 1; }
[ "$(numbers "$work/full/results.json")" = "$(numbers "$work/killed/results.json")" ] || { echo "results differ"; exit 1; }
for f in aor.csv energy.csv regime.csv; do cmp "$work/full/$f" "$work/killed/$f" || { echo "$f differs"; exit 1; }; done
# From the first checkpoint (the settling phase) into another folder, the scenario file gone: the same end state again.
rm "$work/src/s.toml"
"$granum" run --restart "$work/first.gck" --output "$work/early" > "$work/early.txt" 2>&1 || { cat "$work/early.txt"; exit 1; }
c=$(digest "$work/early/results.json")
echo "restarted from the settling phase ($(basename "$first")): $c"
grep -q "is gone: continuing from the resolved scenario in the checkpoint" "$work/early.txt" || { cat "$work/early.txt"; exit 1; }
[ "$a" = "$c" ] || { echo "run restarted while settling differs"; exit 1; }
[ "$(numbers "$work/full/results.json")" = "$(numbers "$work/early/results.json")" ] || { echo "results differ"; exit 1; }
# keep = 3: no more than three checkpoints are left
[ "$(ls "$work/killed/checkpoints" | grep -c '\.gck$')" -le 3 ] || { echo "old checkpoints were not pruned"; exit 1; }
# A corrupted checkpoint: exit code 2 and a message naming the file.
printf '\xff\xff\xff\xff' | dd of="$work/bad.gck" bs=1 seek=200 conv=notrunc 2> /dev/null
set +e
"$granum" run --restart "$work/bad.gck" > "$work/bad.txt" 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "corrupt checkpoint: exit code $rc, expected 2"; cat "$work/bad.txt"; exit 1; }
grep -q "checksum" "$work/bad.txt" || { cat "$work/bad.txt"; exit 1; }
echo "restart after kill -9 is bit-for-bit identical; corrupt checkpoint refused"
