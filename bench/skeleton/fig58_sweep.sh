#!/bin/bash
# Thesis Fig. 5.8 on the horse: silhouette resolution x grid resolution, whole-process wall time
# (median of RUNS runs) and the Hausdorff distance (skel_eval.py, % of the bounding-box diagonal)
# of each skeleton to the finest one (1024 px, grid 256). Development aid (needs ../shared).
#   bench/skeleton/fig58_sweep.sh BUILD_DIR OUT_DIR [RUNS=3] [MESH]
set -euo pipefail
build=$1; out=$2; runs=${3:-3}
mesh=${4:-$(dirname "$0")/../../../shared/data/skeleton/horse_cyberware.off}
eval=$(dirname "$0")/../../../shared/tools/skel_eval.py
mkdir -p "$out"
# The diagonal only (--mesh would also run the slow inside test on every skeleton).
diag=$(/usr/bin/python3 -c "import sys; sys.path.insert(0, '$(dirname "$eval")'); import skel_eval as se, numpy as np
V, _ = se.read_mesh('$mesh'); print(np.linalg.norm(V.max(0) - V.min(0)))")
skel() {  # res grid -> median seconds
  local t=()
  for ((k = 0; k < runs; ++k)); do
    local s=$(date +%s.%N)
    "$build/bin/polyskel" skeleton "$mesh" -o "$out/r$1_g$2.skel" --resolution "$1" --grid "$2" > /dev/null
    t+=($(echo "$(date +%s.%N) - $s" | bc))
  done
  printf '%s\n' "${t[@]}" | sort -n | sed -n "$(((runs + 1) / 2))p"
}
skel 1024 256 > "$out/finest.time"
printf '| resolution \\ grid | 64 | 128 | 256 |\n|---|---|---|---|\n'
for res in 256 512 1024; do
  row="| $res px"
  for grid in 64 128 256; do
    if [[ $res == 1024 && $grid == 256 ]]; then t=$(cat "$out/finest.time"); h=0; else
      t=$(skel $res $grid)
      h=$(/usr/bin/python3 "$eval" "$out/r${res}_g$grid.skel" "$out/r1024_g256.skel" --diag "$diag" |
          /usr/bin/python3 -c "import json, sys; print('%.2f' % (100 * json.load(sys.stdin)['hausdorff']))")
    fi
    row+=" | $(printf '%.2f' "$t") s, $h%"
  done
  echo "$row |"
done
