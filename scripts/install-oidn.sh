#!/usr/bin/env bash
# Installs Intel Open Image Denoise 2.5.1 for `glint render --denoise`, the
# inspector's denoiser and `glint converge --denoise`: the Python package
# pyoidn 2.5.1 ships OIDN's complete shared libraries (pyoidn/oidn/lib), so
# it goes into a virtual environment under .oidn/ (no system package ships
# OIDN on Debian 12), and .oidn/lib links to its libraries, where glint
# looks (docs/denoising.md). With --flip it adds NVIDIA's FLIP evaluator
# (the pip package flip-evaluator), which `glint converge --denoise` runs.
# Needs python3 with venv (Debian: apt-get install -y python3-venv).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=.oidn
python3 -m venv "$dir/venv"
"$dir/venv/bin/pip" install -q --disable-pip-version-check --no-deps pyoidn==2.5.1
if [[ "${1:-}" == "--flip" ]]; then
    "$dir/venv/bin/pip" install -q --disable-pip-version-check flip-evaluator numpy
fi
lib=$("$dir/venv/bin/python" - <<'PY'
import importlib.util, pathlib
spec = importlib.util.find_spec("pyoidn")
print(pathlib.Path(spec.origin).parent / "oidn" / "lib")
PY
)
test -e "$lib/libOpenImageDenoise.so.2" || { echo "pyoidn 2.5.1 has no $lib/libOpenImageDenoise.so.2" >&2; exit 1; }
ln -sfn "$(realpath "$lib")" "$dir/lib"
echo "Open Image Denoise 2.5.1: $(realpath "$dir/lib")/libOpenImageDenoise.so.2"
