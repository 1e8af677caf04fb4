#!/usr/bin/env bash
# Every scenario shipped under examples/ loads, validates and builds its objects (`granum check`, exit 0): a
# renamed key, a moved file or a plugin parameter that changed cannot leave an example broken. A scenario is a TOML
# file with a [simulation] table or an `extends` line; the resolved scenarios kept beside validation results are
# records of runs (their beds are not kept) and are not checked.
set -euo pipefail
granum="$1"; root="$2"
cd "$root"
checked=0; failed=0
while IFS= read -r f; do
  case "$f" in examples/paper/validation/runs/*) continue ;; esac
  grep -qE '^\[simulation\]|^extends *=' "$f" || continue
  if ! out=$("$granum" check "$f" 2>&1); then
    echo "FAILED: granum check $f"; echo "$out" | tail -5; failed=$((failed + 1))
  fi
  checked=$((checked + 1))
done < <(git ls-files 'examples/*.toml' 2>/dev/null || find examples -name '*.toml' | sort)
echo "example scenarios: $checked checked, $failed failed"
[ "$checked" -ge 10 ] && [ "$failed" -eq 0 ]
