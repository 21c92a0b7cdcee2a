#!/usr/bin/env bash
# The demo: runs the main jobs on the models bundled in data/ and prints a summary.
set -euo pipefail
bin=${1:-build/bin/polyskel}
out=${2:-out/demo}
mkdir -p "$out"
echo "== polyskel demo (outputs in $out)"
"$bin" info data/fandisk_like.obj 2>/dev/null || true
