"""Writes alpha.gltf: glTF's alphaMode against closed forms. A camera at
z = 2 looks down -Z at an emitter quad (z = -1, facing the camera,
emission (1, 0.8, 0.6) x 2) through three black quads at z = 0 (base colour
0, KHR_materials_specular specularFactor 0: they reflect nothing):

- "blend": BLEND, alpha 0.3 -> the emitter shows at exactly 0.7 of its
  radiance in expectation;
- "mask-off": MASK, alpha 0.4 under the default cutoff 0.5 -> not there:
  the emitter shows at its full radiance, every sample;
- "mask-on": MASK, alpha 0.6 -> opaque black: 0, every sample;

and "ghost", a second emitter MASK alpha 0.2 (never met), which the light
choice must leave out. Run `python3 make.py` here after changing it."""
import json, sys

sys.path.insert(0, "..")
from gltf_buffer import Buffer  # noqa: E402

def quad(x0, x1, y0, y1, z):
    # Facing +Z (the camera).
    pos = [(x0, y0, z), (x1, y0, z), (x0, y1, z), (x1, y1, z)]
    return pos, [(0.0, 0.0, 1.0)] * 4, [0, 1, 2, 1, 3, 2]

meshes = [
    ("emitter", quad(-2.0, 2.0, -1.0, 1.0, -1.0), 0),
    ("blend", quad(-1.5, -0.55, -0.5, 0.5, 0.0), 1),
    ("mask-off", quad(-0.45, 0.45, -0.5, 0.5, 0.0), 2),
    ("mask-on", quad(0.55, 1.5, -0.5, 0.5, 0.0), 3),
    ("ghost", quad(-1.0, 1.0, 0.8, 1.2, 0.5), 4),
]
buf = Buffer()
gmeshes = buf.quad_meshes(meshes)

def black(name, mode, alpha):
    m = {"name": name, "alphaMode": mode,
         "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, alpha], "metallicFactor": 0, "roughnessFactor": 1},
         "extensions": {"KHR_materials_specular": {"specularFactor": 0}}}
    return m

ghost = black("ghost", "MASK", 0.2)
ghost["emissiveFactor"] = [1, 1, 1]
gltf = {
    "asset": {"version": "2.0", "generator": "glint tests/data/alpha/make.py"},
    "extensionsUsed": ["KHR_materials_specular", "KHR_materials_emissive_strength"],
    "scene": 0,
    "scenes": [{"nodes": [0, 1, 2, 3, 4, 5]}],
    "nodes": [{"mesh": 0}, {"mesh": 1}, {"mesh": 2}, {"mesh": 3}, {"mesh": 4},
              {"camera": 0, "translation": [0, 0, 2], "name": "front"}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "aspectRatio": 1.0, "znear": 0.01}}],
    "meshes": gmeshes,
    "materials": [
        {"name": "emitter", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0, "roughnessFactor": 1},
         "emissiveFactor": [1.0, 0.8, 0.6],
         "extensions": {"KHR_materials_specular": {"specularFactor": 0}, "KHR_materials_emissive_strength": {"emissiveStrength": 2.0}}},
        black("blend", "BLEND", 0.3), black("mask-off", "MASK", 0.4), black("mask-on", "MASK", 0.6), ghost],
    **buf.gltf_fields(),
}
with open("alpha.gltf", "w") as f:
    json.dump(gltf, f, indent=1)
