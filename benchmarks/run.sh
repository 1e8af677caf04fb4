#!/usr/bin/env bash
# Builds and runs the Granum benchmarks; see docs/performance.md.
#   benchmarks/run.sh [--quick] [--native] [--reps N] [BUILD_DIR]
# --quick:  10 000 spheres only, 2000 timed steps (the full run is 20 000 steps at 10 000 and 60 000 spheres).
# --native: build with -DGRANUM_NATIVE=ON (-march=native) in build-perf-native (default BUILD_DIR: build-perf).
# --reps N: N interleaved repetitions of each thread count (default 3); the summary prints the median of each.
# Output: human-readable lines plus one "JSON {...}" line per configuration; JSON lines are collected in
# BUILD_DIR/benchmarks/results.jsonl, medians in BUILD_DIR/benchmarks/summary.txt.
set -euo pipefail
# libgomp's default wait policy spins at every barrier; on a shared / oversubscribed machine a spinning thread burns
# the core its partner needs (measured: 2-thread drum_spheres 5-10x slower). Passive waiting is the default here;
# export OMP_WAIT_POLICY=active on a dedicated machine (a step has two barriers: spinning saves their wake-ups,
# ~13 us each on the development VM, up to 10 % of a 10 000-sphere step with 2 threads; docs/performance.md).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
quick=0 native=OFF reps=3
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --native) native=ON; shift ;;
    --reps) reps="$2"; shift 2 ;;
    *) break ;;
  esac
done
default_build="$here/../build-perf"
[[ $native == ON ]] && default_build="$here/../build-perf-native"
build="${1:-$default_build}"
cmake -S "$here/.." -B "$build" -DCMAKE_BUILD_TYPE=Release -DGRANUM_BUILD_BENCHMARKS=ON -DGRANUM_NATIVE=$native >/dev/null
cmake --build "$build" --target drum_spheres drum_wheat bench_kernels core_latency -j"$(nproc)"
bin="$build/benchmarks"
out="$bin/results.jsonl"
: > "$out"
threads=$(for ((r = 0; r < reps; ++r)); do printf '1,2,'; done)
threads=${threads%,}
echo "== OMP_WAIT_POLICY=$OMP_WAIT_POLICY native=$native; machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-)"
# how far apart the first two cores are (a cache line's round trip): what bounds the 2-thread gain
[[ $(nproc) -ge 2 ]] && "$bin/core_latency" | tee -a "$out.log"
if [[ $quick == 1 ]]; then
  "$bin/drum_spheres" --sizes 10000 --threads "$threads" --steps 2000 --settle-steps 4000 | tee -a "$out.log"
  "$bin/drum_wheat" --threads 1,2 --steps 1000 | tee -a "$out.log"
else
  "$bin/drum_spheres" --sizes 10000,60000 --threads "$threads" --steps 20000 --settle-steps 5000 | tee -a "$out.log"
  # the paper's drum as granum run makes it (the bed is poured once and cached in the build folder: about an hour)
  "$bin/drum_wheat" --threads "$threads" | tee -a "$out.log"
fi
grep '^JSON ' "$out.log" | sed 's/^JSON //' >> "$out" || true
rm -f "$out.log"
python3 - "$out" <<'PY' | tee "$bin/summary.txt"
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
groups = {}
for r in rows:
    if "sphere_steps_per_s" not in r:  # core_latency
        print(f"{r['bench']}: cores {r['core_a']} and {r['core_b']}, round trip {r['round_trip_ns']} ns")
        continue
    groups.setdefault((r["bench"], r.get("spheres"), r["threads"]), []).append(r["sphere_steps_per_s"])
for (bench, n, th), v in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1] or 0, kv[0][2])):
    one = groups.get((bench, n, 1))
    ratio = f", {statistics.median(v) / statistics.median(one):.2f}x 1 thread" if one and th != 1 else ""
    print(f"{bench} {n} spheres, {th} thread(s): median {statistics.median(v):.3e} sphere-steps/s of {len(v)} "
          f"(min {min(v):.3e}, max {max(v):.3e}){ratio}")
PY
"$bin/bench_kernels" --benchmark_format=console --benchmark_out="$bin/bench_kernels.json" --benchmark_out_format=json
echo "JSON lines: $out; medians: $bin/summary.txt; kernel micro-benchmarks: $bin/bench_kernels.json"
