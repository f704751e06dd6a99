#!/usr/bin/env bash
# Renders the set a structure change must leave bit-identical: the built-in
# scenes under every MIS mode (and the near-mirror rule and the exact G1),
# and every asset of ../shared/data/gltf, on both backends, as EXRs in DIR.
# Compare two runs with `scripts/bit-identity.sh --compare BEFORE AFTER`.
#
#   scripts/bit-identity.sh DIR
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--compare" ]; then
    before=$2 after=$3 same=0 differ=0
    for f in "$before"/*.exr; do
        g="$after/$(basename "$f")"
        if cmp -s "$f" "$g"; then same=$((same + 1)); else differ=$((differ + 1)); echo "differs: $(basename "$f")"; fi
    done
    echo "$same identical, $differ different (of $(ls "$before"/*.exr | wc -l) in $before)"
    [ "$differ" = 0 ]
    exit
fi
out=${1:?usage: scripts/bit-identity.sh DIR}
mkdir -p "$out"
glint=${GLINT:-target/debug/glint}
export GLINT_ADAPTER=${GLINT_ADAPTER:-software}
for backend in cpu gpu; do
    for scene in mirrors mirrors-meshes two-spheres cornell; do
        for mis in none equal balance power; do
            "$glint" render "$scene" --backend "$backend" --mis "$mis" --width 96 --height 96 --spp 4 \
                --out "$out/$scene-$mis-$backend.exr" >/dev/null 2>&1
        done
        "$glint" render "$scene" --backend "$backend" --near-mirror-alpha 1000 --g1 exact \
            --width 96 --height 96 --spp 4 --out "$out/$scene-nearmirror-exact-$backend.exr" >/dev/null 2>&1
    done
    for dir in ../shared/data/gltf/*/; do
        name=$(basename "$dir")
        file=$(ls "$dir"glTF/*.gltf "$dir"glTF-Binary/*.glb "$dir"*.gltf "$dir"*.glb 2>/dev/null | head -1 || true)
        [ -n "$file" ] || continue
        "$glint" render "$file" --backend "$backend" --width 64 --height 64 --spp 2 \
            --out "$out/$name-$backend.exr" >/dev/null 2>&1 || echo "$name ($backend): refused or failed"
    done
done
ls "$out"/*.exr | wc -l
