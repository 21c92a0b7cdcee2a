#!/usr/bin/env bash
# The demo: runs the main jobs on the model bundled in data/ and prints a short summary.
# Usage: scripts/demo.sh [POLYSKEL_BINARY] [OUTPUT_DIR]
set -uo pipefail
bin=${1:-build/bin/polyskel}
out=${2:-out/demo}
model=data/spot.obj
mkdir -p "$out"
echo "== polyskel demo on $model (outputs in $out/)"
"$bin" info "$model"
status=0

echo "== PolyCut (thesis ch. 2): labelling, PolyCube, map and hex mesh"
"$bin" polycube "$model" -o "$out/polycube" --stage hex || status=$?
ls "$out/polycube" 2>/dev/null | sed 's/^/   /'
[ -f "$out/polycube/report.json" ] && python3 - "$out/polycube/report.json" <<'PY' || true
import json, sys
r = json.load(open(sys.argv[1])); p, h = r.get("polycube", {}), r.get("hex", {})
if h:
    print(f"   PolyCube: {p['charts']} charts, {p['flipped_triangles']} flipped triangles, {p['inverted_tets']} inverted tets,"
          f" stretch {p['stretch']:.3f}")
    print(f"   hex mesh: {h['hexes']} hexes, scaled Jacobian min {h['scaled_jacobian_min']:.3f} mean {h['scaled_jacobian_mean']:.3f},"
          f" {h['inverted_hexes']} inverted")
PY

if "$bin" skeleton --help >/dev/null 2>&1; then
  echo "== Curve-skeleton (perception-based, thesis ch. 5)"
  "$bin" skeleton "$model" -o "$out/skeleton.skel" || status=$?
fi

if "$bin" register --help >/dev/null 2>&1; then
  echo "== Pose registration (thesis appendix A): spot against a rigidly moved copy of itself"
  python3 - "$model" "$out/spot_moved.obj" <<'PY' || true
import math, sys
src, dst = sys.argv[1], sys.argv[2]
c, s = math.cos(0.7), math.sin(0.7)
with open(src) as fin, open(dst, "w") as fout:
    for line in fin:
        if line.startswith("v "):
            x, y, z = map(float, line.split()[1:4])
            fout.write("v %.17g %.17g %.17g\n" % (c * x - s * y + 0.3, s * x + c * y - 0.2, z + 0.5))
        elif line.startswith("f "):
            fout.write(line)
PY
  [ -f "$out/spot_moved.obj" ] && { "$bin" register "$model" "$out/spot_moved.obj" -o "$out/spot_aligned.obj" || status=$?; }
fi
echo "== Pictures (polyskel render; glTF in polycube/labeling.glb; browse with: $bin view $out)"
pictures=()
picture() {  # picture OUT.png ARGS...: render, and list OUT.png when it was written
  local png=$1; shift
  "$bin" -q render "$@" -o "$png" >/dev/null && pictures+=("$png") || status=$?
}
picture "$out/spot_views.png" "$model" --grid
[ -f "$out/polycube/labeling.txt" ] && picture "$out/labeling.png" "$model" --labels "$out/polycube/labeling.txt" \
  --glb "$out/polycube/labeling.glb" --title "spot: PolyCut labelling"
[ -f "$out/polycube/polycube.obj" ] && picture "$out/polycube.png" "$out/polycube/polycube.obj" --axis-colors --grid \
  --title "spot: the PolyCube"
[ -f "$out/polycube/hex.mesh" ] && picture "$out/hex.png" "$out/polycube/hex.mesh" --grid --title "spot: hex mesh (scaled Jacobian)"
[ -f "$out/skeleton.skel" ] && picture "$out/skeleton.png" "$model" --skeleton "$out/skeleton.skel" --title "spot: curve-skeleton"
[ -f "$out/spot_aligned.obj" ] && picture "$out/registration.png" "$out/spot_aligned.obj" "$out/spot_moved.obj" \
  --title "spot aligned onto its moved copy"
printf '   %s\n' "${pictures[@]}"
echo "== demo finished (status $status); outputs:"
find "$out" -maxdepth 2 -type f | sort | sed 's/^/   /'
exit $status
