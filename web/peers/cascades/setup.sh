#!/bin/bash
# Lays out the cascades peer page in DIR (default: a temporary folder) with three@0.187.0 from npm
# (its builds and its CSM add-on beside the page), and prints DIR. The page reads DIR/scene.json
# (or ?scene=): write it with `shadowlab render --scene DIR/scene.json`.
set -eu
DIR=${1:-${TMPDIR:-/tmp}/three-cascades-peer}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$DIR"
if [ ! -f "$DIR/three.webgpu.js" ]; then
  (cd "$DIR" && npm init -y >/dev/null && npm install -q three@0.187.0 >/dev/null 2>&1)
  cp "$DIR"/node_modules/three/build/{three.module.js,three.core.js,three.webgpu.js,three.tsl.js} "$DIR"/
  mkdir -p "$DIR/csm" && cp "$DIR"/node_modules/three/examples/jsm/csm/*.js "$DIR/csm/"
fi
cp "$HERE/index.html" "$DIR/"
echo "$DIR"
