#!/usr/bin/env bash
# Times LIGGGHTS-PUBLIC and Granum on the same rotating-drum bed on this machine, interleaved, and prints the
# throughput ratio (the target: Granum >= 2x LIGGGHTS at 10 000 and 60 000 spheres, 1 and 2 workers).
#
#   benchmarks/liggghts_side_by_side.sh [SPHERES=10000] [STEPS=5000] [REPS=3]
#
# Needs the Debian package `liggghts` (apt-get install liggghts; it brings Open MPI) and a Release build of
# drum_spheres (build/benchmarks/drum_spheres, or $DRUM_SPHERES). The bed is prepared once by LIGGGHTS with the
# LIGGGHTS drum decks ($LIGGGHTS_DECKS: jittered lattice, 0.4 s at rest, 3 s at 5 rpm; NSPIN=... shortens
# the spin-up) and kept in $WORK (default build/liggghts-drum-SPHERES); LIGGGHTS then dumps it
# (benchmarks/liggghts/in.drum_dump) and Granum starts from that dump (drum_spheres --init), so both time the same
# state. LIGGGHTS' figure is its "Loop time" of in.drum_bench; Granum's the timed steps of drum_spheres after 200
# warm-up steps (contact history builds up: the dump carries none). 2 LIGGGHTS processes are MPI ranks split along
# the drum axis (processors 1 2 1), 2 Granum workers OpenMP threads. Medians over REPS, runs interleaved so a slow
# phase of a shared machine hits both codes.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
n="${1:-10000}"
steps="${2:-5000}"
reps="${3:-3}"
decks="${LIGGGHTS_DECKS:-}"
if [ -z "$decks" ] || [ ! -f "$decks/in.drum_bench" ]; then
  echo "liggghts_side_by_side.sh: set LIGGGHTS_DECKS to the folder of the LIGGGHTS drum decks (in.drum_prep, in.drum_bench," >&2
  echo "in.drum_common); they are not part of Granum" >&2
  exit 2
fi
work="${WORK:-$root/build/liggghts-drum-$n}"
drum="${DRUM_SPHERES:-$root/build/benchmarks/drum_spheres}"
case "$n" in 10000) len=0.050 ;; 60000) len=0.300 ;; *) echo "SPHERES must be 10000 or 60000 (the decks' two drums)" >&2; exit 2 ;; esac
for tool in liggghts mpirun python3; do
  command -v "$tool" > /dev/null || { echo "$tool not found: apt-get install liggghts (brings mpirun)" >&2; exit 2; }
done
[ -x "$drum" ] || { echo "$drum not found: build it (cmake --build build --target drum_spheres)" >&2; exit 2; }
[ -d "$decks" ] || { echo "$decks: the LIGGGHTS decks are missing (LIGGGHTS_DECKS=...)" >&2; exit 2; }
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"  # what the granum program uses by default
mpi=(mpirun -n 2 --oversubscribe)
[ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
mkdir -p "$work"
cd "$work"
cp -f "$decks"/in.drum_common "$decks"/in.drum_prep "$decks"/in.drum_bench "$here"/liggghts/in.drum_dump .
c="drum$((n / 1000))k"
if [ ! -f "$c.restart" ]; then
  python3 "$decks/gen_drum_inputs.py" "$n" "$len" "$c"
  echo "== preparing the bed with LIGGGHTS (2 ranks, not timed; log: $work/prep.log)"
  "${mpi[@]}" liggghts -in in.drum_prep -var case "$c" -var px 1 -var py 2 ${NSPIN:+-var nspin "$NSPIN"} > prep.log.part
  mv prep.log.part prep.log  # a prepared bed only once the run has finished
fi
[ -f "$c.dump" ] || { liggghts -in in.drum_dump -var case "$c" > dump.log && [ -s "$c.dump" ]; }

loop_time() {  # "Loop time of 34.2 on 2 procs for 20000 steps with 10000 atoms" -> 34.2
  awk '/^Loop time of/ {print $4}' "$1" | tail -1
}
declare -A rate
for ((r = 1; r <= reps; ++r)); do
  for w in 1 2; do
    if [ "$w" = 1 ]; then liggghts -in in.drum_bench -var case "$c" -var nsteps "$steps" -var px 1 -var py 1 > lig.log
    else "${mpi[@]}" liggghts -in in.drum_bench -var case "$c" -var nsteps "$steps" -var px 1 -var py 2 > lig.log; fi
    lt="$(loop_time lig.log)"
    lr="$(python3 -c "print($n * $steps / $lt)")"
    lc="$(awk '/^Loop time/ {print c} NF == 5 && $1 ~ /^[0-9]+$/ {c = $4}' lig.log | tail -1)"  # c_cnave, last thermo line
    "$drum" --init "$c.dump" --threads "$w" --steps "$steps" > granum.log 2> granum.err
    gr="$(sed -n 's/.*"sphere_steps_per_s":\([0-9.e+-]*\).*/\1/p' granum.log)"
    gc="$(sed -n 's/.*"contacts_per_sphere":\([0-9.]*\).*/\1/p' granum.log)"
    builds="$(grep -o '"engine_build":"[a-z0-9]*","contact_build":"[a-z0-9]*"' granum.log | tail -1)"
    q="$(python3 -c "print($gr / $lr)")"
    printf "rep %d, %d worker(s): LIGGGHTS %.3e sphere-steps/s (%s s, %s contacts/sphere), Granum %.3e (%s contacts/sphere): %.2fx\n" \
      "$r" "$w" "$lr" "$lt" "${lc:-?}" "$gr" "$gc" "$q"
    rate[$w,lig]+=" $lr"
    rate[$w,gra]+=" $gr"
    rate[$w,ratio]+=" $q"
  done
done
median() { python3 -c "import statistics, sys; print(statistics.median(float(x) for x in sys.argv[1:]))" $1; }
for w in 1 2; do
  ml="$(median "${rate[$w,lig]}")"
  mg="$(median "${rate[$w,gra]}")"
  # the headline is the median of the per-repetition ratios: each pair ran back to back, in the same phase of the machine
  ratio="$(python3 -c "print(f'{$(median "${rate[$w,ratio]}"):.2f}')")"
  printf "median, %d worker(s): LIGGGHTS %.3e, Granum %.3e sphere-steps/s; median of the paired ratios Granum / LIGGGHTS = %s (target >= 2)\n" "$w" "$ml" "$mg" "$ratio"
  echo "JSON {\"bench\":\"liggghts_side_by_side\",\"spheres\":$n,\"workers\":$w,\"steps\":$steps,\"reps\":$reps,\"liggghts_sphere_steps_per_s\":$ml,\"granum_sphere_steps_per_s\":$mg,\"ratio\":$ratio,\"omp_wait_policy\":\"$OMP_WAIT_POLICY\"${builds:+,$builds}}"
done
