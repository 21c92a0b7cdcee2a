#!/usr/bin/env bash
# Labels every closed model of ../shared/data/{polycube,cad} (when present) with
# `polyskel polycube --stage labeling` and judges each result with the independent checker.
# Usage: bench/polycut/label_models.sh [POLYSKEL] [OUT_DIR] [MAX_SECONDS] [-- extra polycube flags]
# Prints one markdown table row per model.
set -uo pipefail
bin=${1:-build/bin/polyskel}
out=${2:-out/bench/polycut}
max_seconds=${3:-300}
shift $(( $# < 3 ? $# : 3 ))
[ "${1:-}" = "--" ] && shift
extra=("$@")
shared=$(cd "$(dirname "$0")/../../.." && pwd)/shared
checker=$shared/tools/polycube_check.py
py=/usr/bin/python3
[ -f "$checker" ] || { echo "no ../shared: nothing to benchmark"; exit 0; }
mkdir -p "$out"
echo "| model | triangles | refined | charts | smallest chart (faces) | corners | TP before | TP after (ours) | zero-length edges | checker valid | checker TP coarse | fidelity (deg) | seconds | status |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for mesh in "$shared"/data/polycube/*.obj "$shared"/data/polycube/*.off "$shared"/data/cad/*.obj "$shared"/data/cad/*.off; do
  name=$(basename "$mesh")
  case "$name" in *lion_vase_poly*) continue;; esac
  dir=$out/${name%.*}
  rm -rf "$dir"
  start=$(date +%s.%N)
  "$bin" -q polycube "$mesh" -o "$dir" --stage labeling --max-seconds "$max_seconds" "${extra[@]}" --json > "$dir.json" 2> "$dir.err"
  rc=$?
  secs=$(echo "$(date +%s.%N) - $start" | bc)
  if [ ! -f "$dir/report.json" ]; then
    echo "| $name | | | | | | | | | | | | $(printf %.1f "$secs") | refused (rc $rc): $(head -c 120 "$dir.err") |"
    continue
  fi
  surface=$mesh
  [ -f "$dir/surface.obj" ] && surface=$dir/surface.obj
  $py "$checker" "$surface" "$dir/labeling.txt" --dump "$dir/check.json" > /dev/null 2>&1
  $py - "$dir/report.json" "$dir/check.json" "$name" "$secs" <<'PY'
import json, os, sys
r = json.load(open(sys.argv[1]))
c = json.load(open(sys.argv[2])) if os.path.exists(sys.argv[2]) else {}
charts = c.get("details", {}).get("charts", [])
smallest = min((chart["n_tris"] for chart in charts), default="")
f = r["final"]
print("| %s | %d | %s | %d | %s | %d | %d | %d | %d | %s | %s | %.1f | %.1f | %s |" % (
    sys.argv[3], r["triangles"], r["refinements"] or "", f["charts"], smallest, f["corners"], r["initial"]["turning_points"],
    f["turning_points"], f.get("zero_length_edges", 0), c.get("valid"), c.get("n_turning_points_coarse"), f["fidelity_mean_deg"],
    float(sys.argv[4]), r["status"]))
PY
done
