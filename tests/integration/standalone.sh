#!/usr/bin/env bash
# The repository stands alone: no tracked file reads, cites or points at anything beside the repository (the
# reference folder ../shared of the development machine, or an absolute /work path). Run by ctest.
set -euo pipefail
root="$1"
cd "$root"
hits=$(git grep -nI -E '\.\./shared|/work/shared|/work/main' -- . ':!tests/integration/standalone.sh' || true)
if [ -n "$hits" ]; then
  echo "files that point outside the repository:"
  echo "$hits"
  exit 1
fi
echo "standalone: no tracked file points outside the repository"
