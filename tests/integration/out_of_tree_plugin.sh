#!/usr/bin/env bash
# Proves that a new contact law needs no recompilation of Granum: install Granum into a temporary prefix, build
# examples/plugins/rolling_viscous against the INSTALLED tree with find_package(Granum), and run a scenario that
# loads it through GRANUM_PLUGIN_PATH with the installed `granum`.
set -euo pipefail
src="$1"; build="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/examples/plugins/rolling_viscous" -B "$work/plugin" -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/plugin" -j2 >/dev/null
test -f "$work/plugin/granum_contact_viscous.so"
export GRANUM_PLUGIN_PATH="$work/plugin"
"$work/prefix/bin/granum" plugins show contact rolling/viscous | grep -q "reference_spin"
"$work/prefix/bin/granum" run "$src/tests/data/out_of_tree/viscous_rolling.toml" --output "$work/run" > "$work/out.txt"
grep -q "results" "$work/out.txt"
test -f "$work/run/results.json"
echo "out-of-tree plugin: built against the installed Granum and run OK"
