#!/usr/bin/env bash
# Every full-scale validation run, one after the other, resumable: a point whose results.json exists is skipped, a
# point (or the pour) interrupted after a checkpoint continues from its newest checkpoint (bit for bit).
#   run_all.sh GRANUM RUNS_DIR [threads]
# Pours the tilted (45 deg) steel drum once (RUNS_DIR/full_t_steel/bed.gck), then runs Table 8 points (D, E on the
# tilted drum, A, B at the calibrated 0.15, 0.36: the centre, the four factorial corners, then the four axial points)
# and Table 7 points (A, B on the vertical drum, from RUNS_DIR/full_v_steel/bed.gck, poured as README.md says: the
# four factorial corners, then the four axial points). Each point's log is RUNS_DIR/<name>.out.
set -uo pipefail
granum=$1; runs=$2; threads=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
tilted=$here/../../wheat_drum/tilted_steel.toml

newest_checkpoint() { ls "$1"/checkpoints/step_*.gck 2>/dev/null | sort | tail -1; }

# run NAME COMMAND...: skip if done, else continue from the newest checkpoint, else start
run() {
  local name=$1; shift
  local dir=$runs/$name
  if [ -f "$dir/results.json" ] || [ -f "$dir/.done" ]; then echo "$name: done"; return 0; fi
  local ck; ck=$(newest_checkpoint "$dir")
  echo "$name: $(date -u +%FT%TZ) ${ck:+restart from $ck}"
  if [ -n "$ck" ]; then "$granum" run --restart "$ck" --threads "$threads" >> "$runs/$name.out" 2>&1
  else "$@" > "$runs/$name.out" 2>&1; fi
  echo "$name: exit $? $(date -u +%FT%TZ)"
}

# the tilted bed: poured at the calibrated point, saved 0.5 s after the pour; the run ends right after the bed
pour_tilted() {
  "$granum" run "$tilted" --output "$runs/full_t_steel" --force --threads "$threads" --set start.save_bed=true \
    --set inserters.fill.max_settle_time=3.5 --set simulation.duration=0.01 --set checkpoint.interval=0.25 \
    --set checkpoint.keep=2 --set simulation.progress_interval=60
}
if [ ! -f "$runs/full_t_steel/bed.gck" ]; then run full_t_steel pour_tilted; fi
[ -f "$runs/full_t_steel/bed.gck" ] && touch "$runs/full_t_steel/.done"

point45() {  # name D E
  local name=$1 D=$2 E=$3
  run "$name" env SCENARIO="$tilted" "$here/run_point.sh" "$granum" "$runs/full_t_steel/bed.gck" "$runs/$name" \
    0.15 0.36 1.13e7 "$threads" --set "interactions.\"wheat-steel\".static_friction=$D" \
    --set "interactions.\"wheat-steel\".rolling_friction=$E"
}
point90() {  # name A B
  run "$1" "$here/run_point.sh" "$granum" "$runs/full_v_steel/bed.gck" "$runs/$1" "$2" "$3" 1.13e7 "$threads"
}
point45 t8_centre 0.30 0.30
point45 t8_D045_E015 0.45 0.15
point90 t7_A015_B015 0.15 0.15
point90 t7_A045_B045 0.45 0.45
point45 t8_D015_E015 0.15 0.15
point45 t8_D015_E045 0.15 0.45
point45 t8_D045_E045 0.45 0.45
point90 t7_A045_B015 0.45 0.15
point90 t7_A015_B045 0.15 0.45
# the axial points of both designs (each factor at 0.00 and 0.60, the other at 0.30)
point90 t7_A000_B030 0.00 0.30
point90 t7_A060_B030 0.60 0.30
point90 t7_A030_B000 0.30 0.00
point90 t7_A030_B060 0.30 0.60
point45 t8_D000_E030 0.00 0.30
point45 t8_D060_E030 0.60 0.30
point45 t8_D030_E000 0.30 0.00
point45 t8_D030_E060 0.30 0.60
