#!/usr/bin/env bash
# glint's samples/s on both backends next to Mitsuba 3's (llvm_ad_rgb, its
# vectorising JIT, and scalar_rgb) on the shared Cornell variant, in one
# run on this machine: 160×120 (the shared bench's size), SPP samples per
# pixel (default 256), max depth 65, Russian roulette from depth 5 (glint's
# defaults), its ceiling light alone (`--env none`). Each figure is the median of 3 runs; the table gives ratios to
# Mitsuba llvm. Needs ../shared (override with GLINT_SHARED); the first run
# prepares Mitsuba in a scratch venv (a few minutes).
set -euo pipefail
cd "$(dirname "$0")/.."
SPP=${SPP:-256}
SHARED=${GLINT_SHARED:-../shared}
BENCH="$SHARED/bench/mitsuba-samples-per-second.sh"
SCENE="$SHARED/refs/cornell-variant/cornell-variant.gltf"
export GLINT_ADAPTER="${GLINT_ADAPTER:-software}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
cargo build --release --quiet
g=${CARGO_TARGET_DIR:-target}/release/glint
out=$(mktemp -d)
sps() { grep -o 'samples_per_second=[0-9.e+]*' | tail -1 | cut -d= -f2; }
median3() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
glint_sps() {
    local runs=()
    for _ in 1 2 3; do
        # --env none: the variant's own light alone, the scene Mitsuba
        # renders (its README's black background), not glint's studio
        # environment a glTF file gets by default.
        runs+=("$($g render "$SCENE" --backend "$1" --spp "$SPP" --width 160 --height 120 \
            --env none --out "$out/cornell.exr" 2>/dev/null | sps)")
    done
    median3 "${runs[@]}"
}
mi_llvm=$(bash "$BENCH" --variant llvm_ad_rgb --spp "$SPP" | sps)
mi_scalar=$(bash "$BENCH" --variant scalar_rgb --spp "$SPP" | sps)
cpu=$(glint_sps cpu)
gpu=$(glint_sps gpu)
adapter=$($g render "$SCENE" --backend gpu --spp 1 --width 8 --height 8 --out "$out/a.exr" 2>&1 |
    sed -n 's/^adapter: //p' | head -1)
rm -rf "$out"
python3 - "$mi_llvm" "$mi_scalar" "$cpu" "$gpu" "$adapter" "$SPP" <<'PY'
import platform, subprocess, sys
llvm, scalar, cpu, gpu = map(float, sys.argv[1:5])
adapter, spp = sys.argv[5], sys.argv[6]
lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
model = next((l.split(":", 1)[1].strip() for l in lscpu.splitlines() if l.startswith("Model name")), platform.processor())
flags = open("/proc/cpuinfo").read()
width = "AVX-512" if " avx512f" in flags else "AVX2" if " avx2" in flags else "SSE"
print(f"Cornell variant, 160×120, {spp} spp, max depth 65, RR from 5 (median of 3 runs each); CPU: {model}, widest vectors {width}\n")
print("| renderer | samples/s | vs Mitsuba llvm |")
print("| --- | --- | --- |")
for name, v in [("Mitsuba 3 llvm_ad_rgb", llvm), ("Mitsuba 3 scalar_rgb", scalar),
                ("glint CPU", cpu), (f"glint GPU ({adapter})", gpu)]:
    print(f"| {name} | {v / 1e6:.2f} M | {v / llvm:.2f}× |")
PY
