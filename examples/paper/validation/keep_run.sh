#!/usr/bin/env bash
# Copies the small files of a finished run into this folder's runs/NAME so they can be committed beside the table:
# the AOR samples and probes, results.json, the resolved scenario and the last picture. Absolute paths inside them
# are written relative to the repository root (a path under RUNS_DIR becomes runs/...), so the kept files name no
# machine's folders.
#   keep_run.sh RUN_DIR [NAME]        (NAME defaults to the run folder's name)
set -euo pipefail
run=$(cd "$1" && pwd); name=${2:-$(basename "$run")}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../../.." && pwd)
[ -f "$run/results.json" ] || { echo "keep_run.sh: $run has no results.json (the run has not finished)" >&2; exit 2; }
dest=$here/runs/$name
tmp=$(mktemp -d "$here/runs/.keep.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
runs_parent=$(dirname "$run")
last_svg=$(ls "$run"/aor_sample_*.svg 2>/dev/null | sort -V | tail -1 || true)
for f in aor.csv aor_probes.csv results.json scenario.resolved.toml ${last_svg:+$(basename "$last_svg")}; do
  [ -f "$run/$f" ] || continue
  # longest prefix first: the runs folder may lie inside the repository
  sed -e "s#$runs_parent/#runs/#g" -e "s#$repo/##g" "$run/$f" > "$tmp/$f"
done
rm -rf "$dest"; mv "$tmp" "$dest"; trap - EXIT
echo "kept $name in ${dest#$repo/}"
