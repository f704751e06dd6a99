#!/usr/bin/env bash
# One short measurement on a real GPU (issue #15 item 5), about 10 minutes:
# passes/s and samples/s of `glint render --backend gpu` at 1920×1080 on
# cornell, mirrors and mirrors-meshes, and the time of one inspector-sized
# pass (960×720; there is no display on the device machine). Run from the
# repository root on the GPU machine after `cargo build --release`; it
# prints one markdown table to copy into the README with the device named.
# FULL="W H SPP" and INSPECTOR="W H SPP" override the two sizes (a quick
# check on a software adapter: FULL="192 108 4" INSPECTOR="96 72 1").
set -euo pipefail
cd "$(dirname "$0")/.."
g=${CARGO_TARGET_DIR:-target}/release/glint
out=$(mktemp -d)
sps() { grep -o 'spp=[0-9]* seconds=[0-9.]* samples_per_second=[0-9.e+]*' | tail -1; }
adapter=$($g render cornell --backend gpu --spp 1 --width 8 --height 8 --out "$out/a.exr" 2>&1 |
    sed -n 's/^adapter: //p' | head -1)
echo "device: $adapter"
echo
echo "| scene | size | spp | seconds | passes/s | samples/s |"
echo "| --- | --- | --- | --- | --- | --- |"
for scene in cornell mirrors mirrors-meshes; do
    for size in "${FULL:-1920 1080 64}" "${INSPECTOR:-960 720 1}"; do
        set -- $size
        line=$($g render "$scene" --backend gpu --width "$1" --height "$2" --spp "$3" \
            --out "$out/x.exr" 2>/dev/null | sps)
        seconds=$(echo "$line" | sed 's/.*seconds=\([0-9.]*\).*/\1/')
        rate=$(echo "$line" | sed 's/.*samples_per_second=//')
        python3 -c "s=$seconds; print(f'| $scene | $1×$2 | $3 | {s:.3f} | {$3/s:.1f} | {$rate/1e6:.1f} M |')"
    done
done
rm -rf "$out"
