"""Writes single-sided.gltf: glTF's back-face culling (doubleSided false)
as glint applies it, camera rays only. Two scenes, every material
Lambertian (KHR_materials_specular specularFactor 0), no light of its own
(the tests light it with a constant environment):

- scene 0 "window": two unit quads at z = -1, both facing -Z (away from
  the camera at z = 2): "window" single-sided (the camera sees through its
  back), "wall" double-sided (the camera sees its back);
- scene 1 "roof": a 20 x 20 floor at y = 0 facing up and a roof at y = 1
  also facing up, single-sided, its back over the floor; the camera stands
  between them at y = 0.5 looking down at the floor.

Run `python3 make.py` here after changing it."""
import json, sys

sys.path.insert(0, "..")
from gltf_buffer import Buffer  # noqa: E402

def quad(x0, x1, y0, y1, z0, z1, normal):
    # An axis-aligned quad in the plane where one extent is zero, wound so
    # that its front faces `normal`.
    if z0 == z1:
        pos = [(x0, y0, z0), (x1, y0, z0), (x0, y1, z0), (x1, y1, z0)]
    else:
        pos = [(x0, y0, z0), (x1, y0, z0), (x0, y0, z1), (x1, y0, z1)]
    a, b, c = pos[0], pos[1], pos[2]
    e1 = [b[i] - a[i] for i in range(3)]; e2 = [c[i] - a[i] for i in range(3)]
    n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
    idx = [0, 1, 2, 1, 3, 2] if sum(n[i] * normal[i] for i in range(3)) > 0 else [0, 2, 1, 1, 2, 3]
    return pos, [tuple(normal)] * 4, idx

meshes = [
    ("window", quad(-1.1, -0.1, -0.5, 0.5, -1.0, -1.0, (0, 0, -1)), 0),
    ("wall", quad(0.1, 1.1, -0.5, 0.5, -1.0, -1.0, (0, 0, -1)), 1),
    ("floor", quad(-10, 10, 0, 0, -10, 10, (0, 1, 0)), 2),
    ("roof", quad(-10, 10, 1, 1, -10, 10, (0, 1, 0)), 3),
]
buf = Buffer()
gmeshes = buf.quad_meshes(meshes)

def lambert(name, rgb, double_sided):
    return {"name": name, "doubleSided": double_sided,
            "pbrMetallicRoughness": {"baseColorFactor": rgb + [1], "metallicFactor": 0, "roughnessFactor": 1},
            "extensions": {"KHR_materials_specular": {"specularFactor": 0}}}

# Look-at rotations as quaternions (x, y, z, w): the camera looks down its -Z.
gltf = {
    "asset": {"version": "2.0", "generator": "glint tests/data/single-sided/make.py"},
    "extensionsUsed": ["KHR_materials_specular"],
    "scene": 0,
    "scenes": [{"name": "window", "nodes": [0, 1, 4]}, {"name": "roof", "nodes": [2, 3, 5]}],
    "nodes": [{"mesh": 0}, {"mesh": 1}, {"mesh": 2}, {"mesh": 3},
              {"camera": 0, "translation": [0, 0, 2], "name": "front"},
              # Pitched down 30 degrees about +X.
              {"camera": 0, "translation": [0, 0.5, 2], "rotation": [-0.25881904, 0, 0, 0.96592583], "name": "under-roof"}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "aspectRatio": 1.0, "znear": 0.01}}],
    "meshes": gmeshes,
    "materials": [lambert("window", [0.8, 0.5, 0.2], False), lambert("wall", [0.8, 0.5, 0.2], True),
                  lambert("floor", [0.8, 0.5, 0.2], False), lambert("roof", [0.5, 0.5, 0.5], False)],
    **buf.gltf_fields(),
}
with open("single-sided.gltf", "w") as f:
    json.dump(gltf, f, indent=1)
