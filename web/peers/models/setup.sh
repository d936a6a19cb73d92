#!/bin/bash
# Lays out the models peer page in DIR (default: a temporary folder) with three@0.187.0 from npm
# (its builds, GLTFLoader and the two helpers it imports, beside the page), and prints DIR. The
# page loads DIR/<model>.glb: write them with `shadowlab render --glb DIR/<model>.glb`.
set -eu
DIR=${1:-${TMPDIR:-/tmp}/three-models-peer}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$DIR"
if [ ! -f "$DIR/jsm/loaders/GLTFLoader.js" ]; then
  (cd "$DIR" && npm init -y >/dev/null && npm install -q three@0.187.0 >/dev/null 2>&1)
  cp "$DIR"/node_modules/three/build/{three.module.js,three.core.js,three.webgpu.js,three.tsl.js} "$DIR"/
  mkdir -p "$DIR/jsm/loaders" "$DIR/jsm/utils"
  cp "$DIR"/node_modules/three/examples/jsm/loaders/GLTFLoader.js "$DIR/jsm/loaders/"
  cp "$DIR"/node_modules/three/examples/jsm/utils/{BufferGeometryUtils,SkeletonUtils}.js "$DIR/jsm/utils/"
fi
cp "$HERE/index.html" "$DIR/"
echo "$DIR"
