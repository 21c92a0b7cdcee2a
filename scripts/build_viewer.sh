#!/usr/bin/env bash
# Builds the page `polyskel view` serves: installs three.js (and playwright-core, for the
# end-to-end test) from npm into NPM_DIR with the locked versions of viewer/package-lock.json,
# then copies the page and the few three.js modules it imports into OUT_DIR. Nothing is
# fetched when the page runs.
# Usage: scripts/build_viewer.sh NPM_DIR OUT_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
npm_dir=$1
out=$2
mkdir -p "$npm_dir" "$out"
cp "$here/viewer/package.json" "$here/viewer/package-lock.json" "$npm_dir/"
if [ ! -f "$npm_dir/node_modules/three/package.json" ] ||
   ! cmp -s "$here/viewer/package-lock.json" "$npm_dir/node_modules/.package-lock.stamp"; then
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$here/viewer/package-lock.json" "$npm_dir/node_modules/.package-lock.stamp"
fi
three="$npm_dir/node_modules/three"
vendor="$out/vendor/three"
mkdir -p "$vendor/build" "$vendor/examples/jsm/controls" "$vendor/examples/jsm/loaders" "$vendor/examples/jsm/utils"
cp "$three/LICENSE" "$vendor/"
cp "$three/build/three.module.js" "$vendor/build/"
[ -f "$three/build/three.core.js" ] && cp "$three/build/three.core.js" "$vendor/build/"
cp "$three/examples/jsm/controls/OrbitControls.js" "$vendor/examples/jsm/controls/"
cp "$three/examples/jsm/loaders/GLTFLoader.js" "$vendor/examples/jsm/loaders/"
cp "$three/examples/jsm/utils/BufferGeometryUtils.js" "$three/examples/jsm/utils/SkeletonUtils.js" "$vendor/examples/jsm/utils/"
cp "$here/viewer/index.html" "$here/viewer/viewer.js" "$here/viewer/viewer.css" "$out/"
echo "viewer: $out"
