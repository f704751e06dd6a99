#!/usr/bin/env bash
# Where the GPU kernel's time goes on lavapipe, the software adapter. perf
# samples the render; the kernel is code that llvmpipe JIT-compiles, with
# no symbols, so gdb copies that code out of the running process and
# objdump disassembles it. The script prints the share of samples in the
# kernel, the instruction mix weighted by samples, and the hottest blocks
# of code with their instructions.
#
# Usage: scripts/profile-lavapipe.sh [scene.gltf] [extra `glint render` flags]
# The default scene is the shared Cornell variant. Needs perf, gdb and
# objdump (Debian: linux-perf gdb binutils), and the right to attach to a
# process (root, or kernel.yama.ptrace_scope=0).
set -euo pipefail
cd "$(dirname "$0")/.."
SCENE=${1:-${GLINT_SHARED:-../shared}/refs/cornell-variant/cornell-variant.gltf}
shift || true
for tool in perf gdb objdump python3; do
    command -v "$tool" >/dev/null || { echo "profile-lavapipe: needs $tool" >&2; exit 1; }
done
export GLINT_ADAPTER=software
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
cargo build --release --quiet
out=$(mktemp -d)
# More passes than the profile lasts; the render is stopped after it.
"${CARGO_TARGET_DIR:-target}"/release/glint render "$SCENE" --backend gpu --spp 1000000 --width 160 --height 120 \
    --out "$out/profile.exr" "$@" >"$out/render.log" 2>&1 &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$out"' EXIT
sleep 5 # the pipeline is compiled and passes are running
kill -0 "$pid" 2>/dev/null || { echo "profile-lavapipe: the render stopped:" >&2; cat "$out/render.log" >&2; exit 1; }
perf record -q -o "$out/perf.data" -F 2000 -p "$pid" -- sleep 5 2>/dev/null
# The JIT's code: the process's anonymous executable mappings.
awk '$2 ~ /x/ && NF == 5 {print $1}' "/proc/$pid/maps" >"$out/ranges"
while read -r range; do
    gdb -p "$pid" -batch -ex "dump binary memory $out/jit_${range%-*}.bin 0x${range%-*} 0x${range#*-}" \
        >/dev/null 2>&1
done <"$out/ranges"
kill "$pid"
perf script -i "$out/perf.data" -F ip 2>/dev/null | sort | uniq -c >"$out/ips"
for f in "$out"/jit_*.bin; do
    base=${f##*jit_}
    objdump -D -b binary -mi386:x86-64 --adjust-vma="0x${base%.bin}" "$f"
done >"$out/jit.s"
python3 - "$out/jit.s" "$out/ips" <<'PY'
import collections, re, sys
samples = collections.Counter()
for line in open(sys.argv[2]):
    n, ip = line.split()
    samples[int(ip, 16)] += int(n)
code = {}
for line in open(sys.argv[1]):
    m = re.match(r"\s*([0-9a-f]+):\s+(?:[0-9a-f]{2} )+\s*(\S.*)", line)
    if m:
        code[int(m.group(1), 16)] = m.group(2).strip()
total = sum(samples.values())
jit = {a: n for a, n in samples.items() if a in code}
in_jit = sum(jit.values())
print(f"{total} samples, {100 * in_jit / total:.1f}% in the JIT-compiled kernel\n")
# Scalar instructions are what llvmpipe emits for work done lane by lane
# (a storage-buffer load is a loop over the lanes, testing each lane's
# execution mask); lane moves put scalars into vectors and take them out
# (gathers done element by element); vector arithmetic is the SIMD work.
def kind(ins):
    op = ins.split()[0]
    if not op.startswith("v"):
        return "scalar (lane-by-lane loops, branches, addressing)"
    if re.match(r"v(p?extr|p?insr|extract|insert|movd|movq|pbroadcast)", op):
        return "lane moves (element-wise gathers, inserts, extracts)"
    if re.match(r"v(add|sub|mul|div|fmadd|fmsub|fnmadd|min|max|sqrt|rcp|rsqrt|cmp|round)", op):
        return "vector float arithmetic"
    return "other vector (integer, masks, blends, spills)"
kinds, ops = collections.Counter(), collections.Counter()
for a, n in jit.items():
    kinds[kind(code[a])] += n
    ops[code[a].split()[0]] += n
for k, n in kinds.most_common():
    print(f"{100 * n / in_jit:5.1f}%  {k}")
print("\ninstruction mix:", ", ".join(f"{op} {100 * n / in_jit:.1f}%" for op, n in ops.most_common(16)))
blocks = collections.Counter()
for a, n in jit.items():
    blocks[a // 64 * 64] += n
addrs = sorted(code)
print("\nhottest 64-byte blocks:")
for b, n in blocks.most_common(3):
    print(f"\n{100 * n / in_jit:.1f}% at {b:#x}")
    for a in addrs:
        if b <= a < b + 64:
            print(f"  {jit.get(a, 0):5d}  {code[a]}")
PY
