#!/usr/bin/env bash
# Full-size rate measurements of `granum trace` (docs/trace.md, Validation): power against a cubic of 0.3 sigma a^3
# on the paper's 13-run CCD x 4 replicates and the false-positive rate on null data, each over
# GRANUM_TRACE_RATE_SETS seeded sets (default 400), for the paper's candidates and for a 14-candidate family.
# Usage: benchmarks/trace_rates.sh [BUILD_DIR]   (a Release build with tests; takes about 2 minutes)
set -euo pipefail
build="${1:-build}"
exe="$build/tests/test_trace"
[[ -x "$exe" ]] || { echo "no $exe: build the test_trace target first" >&2; exit 2; }
export GRANUM_TRACE_RATE_SETS="${GRANUM_TRACE_RATE_SETS:-400}"
"$exe" "[.rates]" 2>&1 | sed -n 's/^ *RATE /RATE /p; s/^  *\(another candidate.*\)/    \1/p'
