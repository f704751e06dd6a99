#!/usr/bin/env bash
# Regenerates the measurements behind docs/speed-vs-accuracy.md (CSV, tables
# and plots under docs/data/). Takes ~10 minutes on 2 cores; GPU rows use the
# adapter GLINT_ADAPTER selects (software = lavapipe by default here).
set -euo pipefail
cd "$(dirname "$0")/.."
export GLINT_ADAPTER="${GLINT_ADAPTER:-software}"
cargo build --release --quiet
g=${CARGO_TARGET_DIR:-target}/release/glint
out=docs/data
for scene in mirrors mirrors-meshes two-spheres; do
    $g converge "$scene" --mis equal,balance,power --spp-max 1024 --out-dir "$out" --name "mis-$scene"
done
$g converge mirrors --mis power --backend cpu,gpu --spp-max 256 --out-dir "$out" --name backend-mirrors
$g converge mirrors --preset draft,preview,final --out-dir "$out" --name presets-mirrors
$g converge mirrors --mis power --max-depth 3,5,9,65 --spp-max 256 --out-dir "$out" --name depth-mirrors
$g converge mirrors --mis power --clamp 0,1,10 --spp-max 256 --out-dir "$out" --name clamp-mirrors
$g converge mirrors --mis none,power --spp-max 256 --out-dir "$out" --name none-vs-power-mirrors
$g converge mirrors --mis power --g1 fit,exact --spp-max 512 --out-dir "$out" --name g1-mirrors
$g converge mirrors --mis power --near-mirror-alpha 0,1000 --spp-max 512 --out-dir "$out" --name near-mirror-mirrors
$g converge mirrors --mis power --near-mirror-alpha 0,1000 --region metal --spp-max 512 --out-dir "$out" --name near-mirror-metal
# The environment's share of the light samples (docs: "Choosing the
# environment"): the Cornell variant opened to a constant environment, and
# a glTF lamp under the studio environment.
shared=${GLINT_SHARED:-../shared}
$g converge "$shared/refs/cornell-variant/cornell-variant.gltf" --env 0.5,0.5,0.5 --mis power --env-share power,half,auto --spp-max 512 --out-dir "$out" --name env-share-cornell
$g converge "$shared/data/gltf/LightsPunctualLamp/LightsPunctualLamp.gltf" --mis power --env-share power,half,auto --spp-max 256 --out-dir "$out" --name env-share-lamp
