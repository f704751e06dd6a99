#!/usr/bin/env python3
"""Noise per sample of glint against Mitsuba 3 on the shared Cornell variant
lit by a constant environment as well as its ceiling light (the box is open
towards the camera), at equal samples per pixel: docs/speed-vs-accuracy.md,
"Choosing the environment".

For each renderer (Mitsuba 3 llvm_ad_rgb, and glint under each
`--env-share`), K renders of N spp with different seeds give each pixel's
variance across seeds; the RMSE of one N-spp image is the root of their
mean (the light and its border masked out, as the reference's README asks),
and `RMSE·√N` is the noise of one sample. The means of the K renders are
compared too (they must agree: the share changes the noise, not the
picture).

Run it with the Python that ../shared/bench/mitsuba-samples-per-second.sh
prepares (it holds Mitsuba and numpy):

    DRJIT_LIBLLVM_PATH=/tmp/glint-mitsuba/llvm19/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 \\
      /tmp/glint-mitsuba/venv/bin/python scripts/noise-vs-mitsuba.py \\
      --glint target/release/glint [--spp 256] [--seeds 4] [--env 0.5] \\
      [--shares power,half,0.25]
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser()
ap.add_argument("--glint", required=True)
ap.add_argument("--shared", default=os.path.join(HERE, "..", "..", "shared"))
ap.add_argument("--spp", type=int, default=256)
ap.add_argument("--seeds", type=int, default=4)
ap.add_argument("--env", type=float, default=0.5)
ap.add_argument("--shares", default="power,half")
ap.add_argument("--backend", default="cpu")
args = ap.parse_args()

variant_dir = os.path.join(args.shared, "refs", "cornell-variant")
sys.path.insert(0, variant_dir)
import make_variant as mv  # noqa: E402

mi = mv.setup_mitsuba("llvm_ad_rgb")
gltf = os.path.join(variant_dir, "cornell-variant.gltf")
mask = np.array(mi.Bitmap(os.path.join(variant_dir, "light-mask.png")))
keep = (mask.reshape(mv.HEIGHT, mv.WIDTH, -1)[..., 0] < 128)


def read_exr(path):
    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def stats(images):
    imgs = np.stack(images)
    var = imgs.var(axis=0, ddof=1)[keep]
    rmse = float(np.sqrt(var.mean()))
    return imgs.mean(axis=0), rmse


def mitsuba():
    objs, _, _ = mv.read_gltf(gltf)
    d = mv.mitsuba_scene_dict(mi, objs, spp=args.spp)
    d["environment"] = {"type": "constant", "radiance": {"type": "rgb", "value": [args.env] * 3}}
    scene = mi.load_dict(d)
    return [mv.render_np(mi, scene, args.spp, seed=1000 + k).astype(np.float64) for k in range(args.seeds)]


def glint(share, tmp):
    out = []
    for k in range(args.seeds):
        path = os.path.join(tmp, f"glint-{share}-{k}.exr")
        subprocess.run([args.glint, "render", gltf, "--backend", args.backend, "--spp", str(args.spp),
                        "--width", str(mv.WIDTH), "--height", str(mv.HEIGHT), "--seed", str(k + 1),
                        "--env", f"{args.env},{args.env},{args.env}", "--env-share", share,
                        "--out", path], check=True, stdout=subprocess.DEVNULL)
        out.append(read_exr(path))
    return out


rows = [("Mitsuba 3 llvm_ad_rgb", *stats(mitsuba()))]
with tempfile.TemporaryDirectory() as tmp:
    for share in args.shares.split(","):
        rows.append((f"glint {args.backend}, --env-share {share}", *stats(glint(share, tmp))))
ref_mean = rows[0][1]
print(f"Cornell variant + constant environment {args.env}, 160×120, {args.spp} spp, "
      f"{args.seeds} seeds each, light masked\n")
print("| renderer | RMSE of one image | RMSE·√spp (one sample) | vs Mitsuba | mean / Mitsuba's mean |")
print("| --- | --- | --- | --- | --- |")
for name, mean, rmse in rows:
    ratio = mean[keep].mean() / ref_mean[keep].mean()
    print(f"| {name} | {rmse:.5f} | {rmse * np.sqrt(args.spp):.4f} | {rmse / rows[0][2]:.3f}× | {ratio:.4f} |")
