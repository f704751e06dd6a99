#!/usr/bin/env bash
# How glint grows with the scene: load + BVH build time, peak resident
# memory and samples/s on both backends, for grids of UV spheres of 0.1, 1,
# 4 and 10 M unique triangles (scripts/make-instanced-grid.py with
# `--instancing never`, so every copy is stored) and for 10 M drawn from one
# 19,320-triangle mesh (instanced). Renders 160×120 under a constant white
# environment, SPP samples per pixel (default 16 on the CPU, 4 on the GPU).
# Writes a markdown table, DIR/scale.csv and the log-log plot
# DIR/scale.svg (default DIR: a scratch folder, printed at the end).
#
#   scripts/scale.sh [DIR]          GLINT=path/to/glint BACKENDS="cpu gpu"
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-$(mktemp -d)}
mkdir -p "$out"
export GLINT_ADAPTER="${GLINT_ADAPTER:-software}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
if [ -z "${GLINT:-}" ]; then
    cargo build --release --quiet
    GLINT=${CARGO_TARGET_DIR:-target}/release/glint
fi
BACKENDS=${BACKENDS:-cpu gpu}
python=python3
"$python" -c 'import numpy' 2>/dev/null || python=.oidn/venv/bin/python
"$python" -c 'import numpy' 2>/dev/null ||
    { echo "scripts/scale.sh: make-instanced-grid.py needs numpy (pip install numpy, or scripts/install-oidn.sh --flip)"; exit 1; }

# name nodes instancing: 19,320 triangles a node.
cases="0.1M 5 never
1M 52 never
4M 207 never
10M 518 never
10M-instanced 500 auto"
csv="$out/scale.csv"
echo "case,backend,drawn_triangles,stored_triangles,load_s,peak_rss_mb,gpu_scene_mb,samples_per_s,note" >"$csv"
while read -r name nodes inst; do
    glb="$out/grid-$name.glb"
    [ -e "$glb" ] || "$python" scripts/make-instanced-grid.py "$glb" --nodes "$nodes" >/dev/null
    for backend in $BACKENDS; do
        spp=16
        [ "$backend" = gpu ] && spp=4
        log="$out/$name-$backend.log"
        if /usr/bin/time -f "peak_rss_kb=%M" "$GLINT" render "$glb" --env 1,1,1 --width 160 --height 120 \
            --spp "$spp" --instancing "$inst" --backend "$backend" --out "$out/$name-$backend.png" >"$log" 2>&1; then
            note=""
        else
            note=$(grep -m1 -i "error" "$log" | tr ',' ';' | cut -c1-200 || true)
        fi
        drawn=$(sed -n 's/^scene [^:]*: \([0-9]*\) triangles.*/\1/p' "$log")
        stored=$(sed -n 's/.*triangles (\([0-9]*\) stored.*/\1/p' "$log")
        load=$(sed -n 's/.*loaded in \([0-9.]*\) s.*/\1/p' "$log")
        rss=$(sed -n 's/^peak_rss_kb=//p' "$log")
        gpu_mb=$(sed -n 's/^GPU scene data: \([0-9.]*\) MB.*/\1/p' "$log")
        sps=$(grep -o 'samples_per_second=[0-9.e+]*' "$log" | tail -1 | cut -d= -f2 || true)
        echo "$name,$backend,${drawn:-},${stored:-$drawn},${load:-},$((${rss:-0} / 1024)),${gpu_mb:-},${sps:-},$note" >>"$csv"
    done
done <<<"$cases"

"$python" - "$csv" "$out/scale.svg" "$(lscpu | sed -n 's/^Model name: *//p')" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(f"CPU: {sys.argv[3]}\n")
print("| case | backend | stored triangles | load + BVH | peak RSS | B per stored triangle | GPU scene data | samples/s |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for r in rows:
    stored = int(r["stored_triangles"] or 0)
    rss = float(r["peak_rss_mb"] or 0)
    per = f"{rss * 1048576 / stored:.0f}" if stored else ""
    gpu = f"{r['gpu_scene_mb']} MB" if r["gpu_scene_mb"] else ""
    sps = f"{float(r['samples_per_s']) / 1e6:.3f} M" if r["samples_per_s"] else (r["note"] or "failed")
    print(f"| {r['case']} | {r['backend']} | {stored:,} | {r['load_s']} s | {rss:.0f} MB | {per} | {gpu} | {sps} |")

# Log-log plot of load time and peak memory against stored triangles (CPU
# rows, the flattened grids), drawn as SVG by hand: no plotting library.
pts = [r for r in rows if r["backend"] == "cpu" and r["load_s"] and "instanced" not in r["case"]]
series = [("load + BVH (s)", [(int(r["stored_triangles"]), float(r["load_s"])) for r in pts], "#1f77b4"),
          ("peak RSS (GB)", [(int(r["stored_triangles"]), float(r["peak_rss_mb"]) / 1024) for r in pts], "#d62728")]
W, H, M = 560, 380, 60
xs = [x for _, s, _ in series for x, _ in s]
ys = [y for _, s, _ in series for _, y in s if y > 0]
if xs and ys:
    x0, x1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    X = lambda x: M + (math.log10(x) - x0) / max(x1 - x0, 1) * (W - 2 * M)
    Y = lambda y: H - M - (math.log10(y) - y0) / max(y1 - y0, 1) * (H - 2 * M)
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>']
    for e in range(x0, x1 + 1):
        svg.append(f'<line x1="{X(10**e)}" y1="{M}" x2="{X(10**e)}" y2="{H-M}" stroke="#ddd"/>'
                   f'<text x="{X(10**e)}" y="{H-M+16}" text-anchor="middle">1e{e}</text>')
    for e in range(y0, y1 + 1):
        svg.append(f'<line x1="{M}" y1="{Y(10**e)}" x2="{W-M}" y2="{Y(10**e)}" stroke="#ddd"/>'
                   f'<text x="{M-6}" y="{Y(10**e)+4}" text-anchor="end">1e{e}</text>')
    svg.append(f'<text x="{W/2}" y="{H-18}" text-anchor="middle">stored triangles</text>')
    for k, (label, s, colour) in enumerate(series):
        path = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in s if y > 0)
        svg.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"/>')
        svg += [f'<circle cx="{X(x):.1f}" cy="{Y(y):.1f}" r="3" fill="{colour}"/>' for x, y in s if y > 0]
        svg.append(f'<text x="{M+10}" y="{M+16+16*k}" fill="{colour}">{label}</text>')
    svg.append("</svg>")
    open(sys.argv[2], "w").write("\n".join(svg))
PY
echo
echo "csv, plot and renders in $out"
