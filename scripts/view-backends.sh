#!/usr/bin/env bash
# The inspector's two backends side by side on this machine's adapter
# (docs/inspector.md, "Backends"): for each, alternating, RUNS times,
#   - editing: `glint view mirrors --frames 200 --sweep-alpha` (alpha
#     edited every frame for 100 frames, then left): the frame rate while
#     editing and the last edit's time to its preview, first rows and first
#     full pass;
#   - converging: `glint view mirrors --frames 150` untouched: the time of
#     the last pass, and from it samples/s (360 × 360 a pass).
# Needs xvfb-run and a release build (cargo build --release).
set -euo pipefail
cd "$(dirname "$0")/.."
GLINT=${GLINT:-target/release/glint}
RUNS=${RUNS:-3}
export GLINT_ADAPTER=${GLINT_ADAPTER:-software}
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
x() { xvfb-run -a -s "-screen 0 1400x900x24" "$GLINT" view mirrors "$@" 2>/dev/null; }
for run in $(seq "$RUNS"); do
    for backend in gpu cpu; do
        edit=$(x --backend "$backend" --frames 200 --sweep-alpha | grep '^editing:')
        idle=$(x --backend "$backend" --frames 150 | grep '^frames=')
        ms=$(sed -n 's/.*last_pass_ms=\([0-9]*\).*/\1/p' <<<"$idle")
        msps=$(awk -v ms="$ms" 'BEGIN { if (ms > 0) printf "%.3f", 360 * 360 / ms / 1e3; else print "nan" }')
        echo "run=$run backend=$backend $edit converging: last_pass_ms=$ms msamples_per_s=$msps"
    done
done
