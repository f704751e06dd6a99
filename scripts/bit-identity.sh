#!/usr/bin/env bash
# Renders the set a structure change must leave bit-identical: the built-in
# scenes under every MIS mode (and the near-mirror rule and the exact G1),
# an OBJ alone, a `base` tweak, a scene file appending a glTF mesh, a
# constant and a map environment (--env), and every asset of
# ../shared/data/gltf, on both backends, as EXRs in DIR (GLINT names the
# binary, target/debug/glint by default). Compare two runs with
# `scripts/bit-identity.sh --compare BEFORE AFTER`: it fails on any file
# that differs or exists on one side only.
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
    for g in "$after"/*.exr; do
        [ -e "$before/$(basename "$g")" ] || { differ=$((differ + 1)); echo "only in $after: $(basename "$g")"; }
    done
    echo "$same identical, $differ different (of $(ls "$before"/*.exr | wc -l) in $before)"
    [ "$differ" = 0 ]
    exit
fi
out=${1:?usage: scripts/bit-identity.sh DIR}
mkdir -p "$out"
glint=${GLINT:-target/debug/glint}
export GLINT_ADAPTER=${GLINT_ADAPTER:-software}
# render NAME ARGS...: one render into $out/NAME.exr; a failure stops the run.
render() {
    local name=$1
    shift
    "$glint" render "$@" --out "$out/$name.exr" >"$out/$name.log" 2>&1 ||
        { echo "failed: glint render $* (see $out/$name.log)"; exit 1; }
}
inputs=$(mktemp -d)
trap 'rm -rf "$inputs"' EXIT
cat >"$inputs/tweak.toml" <<TOML
base = "mirrors"
[materials.metal]
ks = [0.9, 0.6, 0.3]
alpha = 320.0
TOML
cat >"$inputs/with-gltf.toml" <<TOML
[camera]
position = [0.0, 1.5, 3.0]
look_at = [0.0, 0.0, 0.0]
yfov_deg = 40.0
[materials.light]
emission = [8.0, 8.0, 8.0]
[[quads]]
corner = [-0.5, 2.0, -0.5]
u = [1.0, 0.0, 0.0]
v = [0.0, 0.0, 1.0]
material = "light"
[[meshes]]
file = "$(realpath ../shared/data/gltf/Box/Box.gltf)"
TOML
"$glint" render cornell --width 32 --height 16 --spp 4 --out "$inputs/map.exr" >/dev/null 2>&1
for backend in cpu gpu; do
    for scene in mirrors mirrors-meshes two-spheres cornell; do
        for mis in none equal balance power; do
            render "$scene-$mis-$backend" "$scene" --backend "$backend" --mis "$mis" \
                --width 96 --height 96 --spp 4
        done
        render "$scene-nearmirror-exact-$backend" "$scene" --backend "$backend" \
            --near-mirror-alpha 1000 --g1 exact --width 96 --height 96 --spp 4
    done
    render "bunny-obj-$backend" assets/meshes/bunny.obj --backend "$backend" --width 64 --height 64 --spp 2
    render "tweak-$backend" "$inputs/tweak.toml" --backend "$backend" --width 64 --height 64 --spp 2
    render "with-gltf-$backend" "$inputs/with-gltf.toml" --backend "$backend" --width 64 --height 64 --spp 2
    render "env-constant-$backend" two-spheres --env 0.3,0.5,0.9 --backend "$backend" --width 64 --height 64 --spp 2
    render "env-map-$backend" mirrors --env "$inputs/map.exr" --backend "$backend" --width 64 --height 64 --spp 2
    for dir in ../shared/data/gltf/*/; do
        name=$(basename "$dir")
        file=$(ls "$dir"glTF/*.gltf "$dir"glTF-Binary/*.glb "$dir"*.gltf "$dir"*.glb 2>/dev/null | head -1 || true)
        [ -n "$file" ] || continue
        "$glint" render "$file" --backend "$backend" --width 64 --height 64 --spp 2 \
            --out "$out/$name-$backend.exr" >"$out/$name-$backend.log" 2>&1 ||
            echo "$name ($backend): refused ($(tail -1 "$out/$name-$backend.log"))"
    done
done
ls "$out"/*.exr | wc -l
