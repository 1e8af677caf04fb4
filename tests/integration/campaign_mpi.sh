#!/usr/bin/env bash
# A campaign under `mpirun -n 2`: the points are dealt over the two ranks, each point runs once, the table equals an
# uninterrupted single-process campaign's bit for bit, and a campaign killed with kill -9 (mpirun, its ranks and
# their runs) resumes under mpirun without re-running a finished point.
set -euo pipefail
granum="$1"; study="$2"; mpirun="$3"
work=$(mktemp -d)
sid=""
cleanup() {
  # The killed campaign's session (mpirun, its ranks, their runs): nothing of it may outlive the test.
  if [ -n "$sid" ]; then pkill -9 -s "$sid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
if OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "$mpirun" --version 2>&1 | grep -qiE "open-?mpi|openrte"; then
  # As root in a container; two ranks on however few cores; no binding, so each rank's runs may use every core.
  mpi=("$mpirun" -n 2 --allow-run-as-root --oversubscribe --bind-to none)
else
  mpi=("$mpirun" -n 2)
fi
# Under the sanitizer pass (scripts/sanitize.sh) Open MPI's own allocations leak at MPI_Finalize, from MCA
# components that are unloaded before LeakSanitizer reports (their frames are "<unknown module>", so no suppression
# can name them): leak checking is off for this test's processes only; memory errors are still fatal.
if [ -n "${ASAN_OPTIONS:-}" ]; then export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"; fi
count_results() { (find "$1/points" -name results.json 2>/dev/null || true) | wc -l; }
# Compared columns: point, run_order, replicate, the factors, the response, status (not the error text, not the time).
table() { cut -d, -f1-7 "$1/results.csv"; }

"$granum" study run "$study" --output "$work/ref" > "$work/ref.txt" 2>&1 || { cat "$work/ref.txt"; exit 1; }
n=$(($(wc -l < "$work/ref/results.csv") - 1))

# 1. The whole campaign over two ranks.
"${mpi[@]}" "$granum" study run "$study" --output "$work/mpi" > "$work/mpi.out" 2> "$work/mpi.err" ||
  { cat "$work/mpi.out" "$work/mpi.err"; exit 1; }
[ "$(count_results "$work/mpi")" -eq "$n" ] || { echo "expected $n finished points"; exit 1; }
# Each point was run once: one progress line per point, no name twice.
finished=$(grep -oE '\] p[0-9]+_r[0-9]+ done' "$work/mpi.err" | awk '{print $2}')
[ "$(echo "$finished" | wc -l)" -eq "$n" ] || { echo "not one run per point:"; cat "$work/mpi.err"; exit 1; }
[ "$(echo "$finished" | sort -u | wc -l)" -eq "$n" ] || { echo "a point ran twice"; exit 1; }
# Both ranks ran points (the farm records which rank ran each).
grep -lq '"rank": 0' "$work"/mpi/points/*.outcome.json || { echo "rank 0 ran nothing"; exit 1; }
grep -lq '"rank": 1' "$work"/mpi/points/*.outcome.json || { echo "rank 1 ran nothing"; exit 1; }
# Only the primary reports and fits.
[ "$(grep -c '^campaign:' "$work/mpi.out")" -eq 1 ] || { echo "the summary was not printed once"; exit 1; }
diff <(table "$work/ref") <(table "$work/mpi")
diff "$work/ref/fit_ke.json" "$work/mpi/fit_ke.json"

# 2. Killed with kill -9 after two finished points, resumed under mpirun.
setsid "${mpi[@]}" "$granum" study run "$study" --output "$work/killed" > "$work/killed.txt" 2>&1 &
pid=$!
sid=$(ps -o sid= -p "$pid" | tr -d ' ')
for _ in $(seq 1 1200); do
  [ "$(count_results "$work/killed")" -ge 2 ] && break
  sleep 0.05
done
kill -9 -- -"$pid" 2>/dev/null || true
pkill -9 -s "$sid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
# Wait until nothing of it runs any more (zombies waiting for init to reap them do not count).
for _ in $(seq 1 100); do
  ps -o stat= -s "$sid" 2>/dev/null | grep -qv '^Z' || break
  sleep 0.05
done
done_before=$(count_results "$work/killed")
[ "$done_before" -ge 2 ] || { echo "campaign did not get going"; cat "$work/killed.txt"; exit 1; }
[ "$done_before" -lt "$n" ] || { echo "the campaign finished before it was killed: nothing to resume"; exit 1; }
stamps_before=$(for f in "$work"/killed/points/*/results.json; do stat -c '%n %y' "$f"; done)
"${mpi[@]}" "$granum" study run "$study" --output "$work/killed" --resume > "$work/resume.out" 2> "$work/resume.err" ||
  { cat "$work/resume.out" "$work/resume.err"; exit 1; }
grep -q "already done" "$work/resume.out"
stamps_after=$(for f in $(echo "$stamps_before" | awk '{print $1}'); do stat -c '%n %y' "$f"; done)
[ "$stamps_before" = "$stamps_after" ] || { echo "a finished point was re-run"; exit 1; }
[ "$(count_results "$work/killed")" -eq "$n" ] || { echo "the resumed campaign did not finish every point"; exit 1; }
diff <(table "$work/ref") <(table "$work/killed")
echo "campaign over 2 MPI ranks: $n points, each run once, table identical to the single-process campaign;" \
     "killed after $done_before points and resumed under mpirun to the same table"
