#!/usr/bin/env bash
# Builds and runs the Granum benchmarks (issue 7); see docs/performance.md.
#   benchmarks/run.sh [--quick] [BUILD_DIR]
# --quick: 10 000 spheres only, 2000 timed steps (the full run is 20 000 steps at 10 000 and 60 000 spheres).
# Output: human-readable lines plus one "JSON {...}" line per configuration; JSON lines are collected in
# BUILD_DIR/benchmarks/results.jsonl.
set -euo pipefail
# libgomp's default wait policy spins at every barrier; on a shared / oversubscribed machine a spinning thread burns
# the core its partner needs (measured: 2-thread drum_spheres 5-10x slower). Passive waiting is the default here;
# export OMP_WAIT_POLICY=active to override on a dedicated machine.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
quick=0
if [[ "${1:-}" == "--quick" ]]; then quick=1; shift; fi
build="${1:-$here/../build-perf}"
cmake -S "$here/.." -B "$build" -DCMAKE_BUILD_TYPE=Release -DGRANUM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" --target drum_spheres drum_wheat bench_kernels -j"$(nproc)"
bin="$build/benchmarks"
out="$bin/results.jsonl"
: > "$out"
echo "== OMP_WAIT_POLICY=$OMP_WAIT_POLICY; machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-)"
if [[ $quick == 1 ]]; then
  "$bin/drum_spheres" --sizes 10000 --threads 1,2 --steps 2000 --settle-steps 4000 | tee -a "$out.log"
  "$bin/drum_wheat" --threads 1,2 --steps 200 --settle-steps 3000 | tee -a "$out.log"
else
  "$bin/drum_spheres" --sizes 10000,60000 --threads 1,2 --steps 20000 --settle-steps 5000 | tee -a "$out.log"
  "$bin/drum_wheat" --threads 1,2 | tee -a "$out.log"
fi
grep '^JSON ' "$out.log" | sed 's/^JSON //' >> "$out" || true
rm -f "$out.log"
"$bin/bench_kernels" --benchmark_format=console --benchmark_out="$bin/bench_kernels.json" --benchmark_out_format=json
echo "JSON lines: $out; kernel micro-benchmarks: $bin/bench_kernels.json"
