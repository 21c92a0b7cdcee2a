#!/usr/bin/env bash
# Whole PolyCut pipeline (labelling -> PolyCube -> hex mesh) on shared models, with the independent
# hex checker. Usage: bench/polycut/hex_models.sh POLYSKEL OUTDIR [MODEL...]
# MODEL: paths, PATH@C for compactness C (thesis: bimba 4, armadillo 4.5, others 3); default:
# bundled spot plus the issue-3 models of ../shared/data when present.
# Prints one table row per model: wall and CPU (user + sys) seconds of the whole run, stage
# seconds (wall), hexes, map flips, SJ min/mean (ours and the checker's), Hausdorff, distortion.
# On a shared machine the wall times are inflated by the load; the CPU time much less.
# POLYSKEL_POLYCUBE_FLAGS: extra `polyskel polycube` options for every model (e.g. "--max-edge-hexes 2").
set -euo pipefail
polyskel=${1:?polyskel binary}; out=${2:?output folder}; shift 2
here=$(cd "$(dirname "$0")/../.." && pwd)
shared=${POLYSKEL_SHARED_DATA:-$here/../shared/data}
models=("$@")
if [ ${#models[@]} -eq 0 ]; then
  models=("$here/data/spot.obj")
  for m in polycube/bunny_loopycuts.obj polycube/rocker-arm.off polycube/fertility_FE_20k.off \
           polycube/kitten_loopycuts.obj polycube/bimba_loopycuts.obj@4 polycube/armadillo_odedstein.obj@4.5 \
           cad/cube_carved_loopycuts.obj cad/mech_piece_loopycuts.obj cad/joint_loopycuts.obj; do
    [ -f "$shared/${m%@*}" ] && models+=("$shared/$m")
  done
fi
checker="$shared/../tools/hex_quality.py"
mkdir -p "$out"
echo "| model | c | triangles | tets | hexes | wall s | CPU s | labelling / tets / positioning / map / quantisation / hex / smoothing s | map flips (embedding -> final) | inverted tets | SJ min / mean (ours) | SJ min / mean (checker) | inverted hexes | Hausdorff % diag (ours) | checker surface->hex % | angle / area / stretch |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for spec in "${models[@]}"; do
  mesh=${spec%@*}; c=3; [ "$spec" != "$mesh" ] && c=${spec##*@}
  name=$(basename "${mesh%.*}")
  dir="$out/$name"
  start=$(date +%s.%N)
  if ! /usr/bin/time -f "%U %S" -o "$out/$name.cpu" "$polyskel" -q polycube "$mesh" -o "$dir" -c "$c" --stage hex ${POLYSKEL_POLYCUBE_FLAGS:-} \
       > "$out/$name.log" 2>&1; then
    echo "| $name | failed: $(tail -1 "$out/$name.log") |"; continue
  fi
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  cpu=$(awk '{ print $1 + $2 }' "$out/$name.cpu")
  check="{}"
  surface=$mesh; [ -f "$dir/surface.obj" ] && surface="$dir/surface.obj"
  if [ -f "$checker" ] && [ -f "$dir/hex.mesh" ]; then
    check=$(/usr/bin/python3 "$checker" "$dir/hex.mesh" --mesh "$surface" || echo "{}")
  fi
  /usr/bin/python3 - "$dir/report.json" "$check" "$name" "$wall" "$c" "$cpu" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); c = json.loads(sys.argv[2]); name = sys.argv[3]; wall = float(sys.argv[4]); comp = sys.argv[5]; cpu = float(sys.argv[6])
p, h, s = r.get("polycube", {}), r.get("hex", {}), r["seconds"]
if not h:
    print(f"| {name} | {comp} | {r['triangles']} | no hex: {r['status']} |"); sys.exit()
cm = f"{c['min_sj']:.3f} / {c['mean_sj']:.3f}" if 'min_sj' in c else "-"
cs = f"{100 * c['surface_to_hex_max']:.2f}" if 'surface_to_hex_max' in c else "-"
volume_stages = ("tet meshing", "positioning", "surface map", "quantisation", "hex meshing", "hex smoothing", "hex metrics")
labelling = s["total"] - sum(s.get(k, 0.0) for k in volume_stages)  # labelling, refinement, output
stages = " / ".join(f"{x:.1f}" for x in [labelling] + [s.get(k, 0.0) for k in
                    ("tet meshing", "positioning", "surface map", "quantisation", "hex meshing", "hex smoothing")])
print(f"| {name} | {comp} | {r['triangles']} | {p['tets']} | {h['hexes']} | {wall:.1f} | {cpu:.1f} | {stages} | "
      f"{p.get('flipped_triangles_before_improvement', '-')} -> {p['flipped_triangles']} | {p['inverted_tets']} | "
      f"{h['scaled_jacobian_min']:.3f} / {h['scaled_jacobian_mean']:.3f} | {cm} | {h['inverted_hexes']} | "
      f"{100 * h['hausdorff_rel']:.2f} | {cs} | {p['angle_distortion']:.3f} / {p['area_distortion']:.3f} / {p['stretch']:.3f} |")
PY
done
