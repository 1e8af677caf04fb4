#!/usr/bin/env bash
# A campaign killed with SIGKILL mid-way resumes with --resume, never repeats a finished point, and ends with the
# same response table as an uninterrupted campaign (runs are deterministic for a scenario and a seed); the run that
# is going when a campaign is killed dies with it.
set -euo pipefail
granum="$1"; study="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$granum" study run "$study" --output "$work/full" > "$work/full.txt" 2>&1
# Same campaign, killed after the third finished point.
"$granum" study run "$study" --output "$work/killed" > "$work/killed.txt" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  n=$( (find "$work/killed/points" -name results.json 2>/dev/null || true) | wc -l)
  [ "$n" -ge 3 ] && break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null || true
pkill -9 -f "$work/killed/points" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
done_before=$( (find "$work/killed/points" -name results.json 2>/dev/null || true) | wc -l)
[ "$done_before" -ge 3 ] || { echo "campaign did not get going"; cat "$work/killed.txt"; exit 1; }
stamps_before=$(for f in "$work"/killed/points/*/results.json; do stat -c '%n %y' "$f"; done)
# Refuses to reuse a non-empty campaign folder without --resume.
if "$granum" study run "$study" --output "$work/killed" > /dev/null 2>&1; then echo "reused a campaign folder without --resume"; exit 1; fi
"$granum" study run "$study" --output "$work/killed" --resume > "$work/resume.txt" 2>&1 || { echo "resume failed:"; cat "$work/resume.txt"; exit 1; }
grep -q "already done" "$work/resume.txt"
# Finished points were not re-run: their results.json files are untouched.
stamps_after=$(for f in $(echo "$stamps_before" | awk '{print $1}'); do stat -c '%n %y' "$f"; done)
[ "$stamps_before" = "$stamps_after" ] || { echo "a finished point was re-run"; exit 1; }
# Same responses as the uninterrupted campaign (columns: point..ke, drop status/time columns).
cut -d, -f1-6 "$work/full/results.csv" > "$work/a.csv"
cut -d, -f1-6 "$work/killed/results.csv" > "$work/b.csv"
diff "$work/a.csv" "$work/b.csv"
grep -q "done" "$work/killed/results.csv"
test -f "$work/killed/fit_ke.json"
# A campaign killed while one of its runs (made long and quiet here: no gravity) is going leaves no run behind: it would race the resumed
# campaign's run in the same folder.
"$granum" study run "$study" --output "$work/orphan" --set simulation.duration=1000 --set "simulation.gravity=[0.0,0.0,0.0]" > "$work/orphan.txt" 2>&1 &
pid=$!
for _ in $(seq 1 1500); do
  pgrep -f "$work/orphan/points" > /dev/null && break
  sleep 0.02
done
pgrep -f "$work/orphan/points" > /dev/null || { echo "the long run did not start"; cat "$work/orphan.txt"; exit 1; }
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
left=1
for _ in $(seq 1 500); do
  pgrep -f "$work/orphan/points" > /dev/null || { left=0; break; }
  sleep 0.02
done
if [ "$left" != 0 ]; then
  echo "the killed campaign's run is still going: $(pgrep -af "$work/orphan/points")"
  pkill -9 -f "$work/orphan/points" || true
  exit 1
fi
echo "campaign resume after kill -9: $done_before points kept, table identical to the uninterrupted campaign; no run left going"
