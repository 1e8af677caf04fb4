#!/usr/bin/env bash
# One full-scale point of the paper's vertical steel drum (examples/wheat_drum/base.toml: 9000 seeds, 150 x 50 mm),
# warm-started from a poured bed, sampled once the AOR is steady, ended after the fourth sample:
#   run_point.sh GRANUM BED OUTDIR A B [G] [threads] [--set ...]
# A, B: wheat-wheat static and rolling friction (Table 7's factors); G: wheat shear modulus (default the paper's
# 1.13e7 Pa). The AOR observer probes every 0.1 s from the start, begins sampling when a line through the last
# 1.0 s of probes changes by at most 1 deg, then takes four pictures 0.5 s apart; duration = "auto" ends the run
# there (at most 6 s). aor_probes.csv holds the series: how the bed forgot the friction it was poured with.
# SCENARIO=examples/wheat_drum/tilted_steel.toml runs the tilted drum instead (its bed must be poured in it); the
# wall's D and E are then given as --set 'interactions."wheat-steel".static_friction=...' after the seven arguments.
set -euo pipefail
granum=$1; bed=$2; out=$3; A=$4; B=$5; G=${6:-1.13e7}; threads=${7:-1}; shift 7 || shift $#
here=$(cd "$(dirname "$0")" && pwd)
scenario=${SCENARIO:-$here/../../wheat_drum/base.toml}
"$granum" run "$scenario" --bed "$bed" --output "$out" --force --threads "$threads" \
  --set start.settle=0.0 --set 'simulation.duration="auto"' --set simulation.max_duration=6.0 \
  --set observers.aor.steady=true --set observers.aor.start=0.0 --set observers.aor.probe_interval=0.1 \
  --set observers.aor.steady_window=1.0 --set observers.aor.steady_tolerance=1.0 --set observers.aor.interval=0.5 \
  --set observers.vtk.interval=1.0 --set checkpoint.interval=0.25 --set checkpoint.keep=3 \
  --set simulation.progress_interval=60 --set "materials.wheat.shear_modulus=$G" \
  --set "interactions.\"wheat-wheat\".static_friction=$A" --set "interactions.\"wheat-wheat\".rolling_friction=$B" "$@"
