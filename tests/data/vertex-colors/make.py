"""Writes vertex-colors.gltf: glTF's COLOR_0 against closed forms. A camera
at z = 2 looks down -Z at two quads at z = 0 facing it, both with a 1x1
white base-colour texture (so they are textured materials), Lambertian
(KHR_materials_specular specularFactor 0), with no light of their own:

- "tinted": COLOR_0 (0.2, 0.6, 0.9, 1) at every vertex -> under a constant
  environment L it shows exactly Kd·L with Kd = that colour;
- "cut": MASK (cutoff 0.5), COLOR_0 alpha 0.3 at every vertex -> never met:
  the environment shows through, exactly L.

Run `python3 make.py` here after changing it."""
import base64, io, json, sys

from PIL import Image

sys.path.insert(0, "..")
from gltf_buffer import Buffer  # noqa: E402

png = io.BytesIO()
Image.new("RGBA", (1, 1), (255, 255, 255, 255)).save(png, "PNG")

def quad(x0, x1):
    pos = [(x0, -0.5, 0.0), (x1, -0.5, 0.0), (x0, 0.5, 0.0), (x1, 0.5, 0.0)]
    return pos, [(0.0, 0.0, 1.0)] * 4, [0, 1, 2, 1, 3, 2]

buf = Buffer()
meshes = []
for name, (x0, x1), color, mat in [("tinted", (-0.9, -0.1), (0.2, 0.6, 0.9, 1.0), 0),
                                   ("cut", (0.1, 0.9), (1.0, 1.0, 1.0, 0.3), 1)]:
    pos, nrm, idx = quad(x0, x1)
    a_p, a_n, a_i = buf.add_quad(pos, nrm, idx)
    a_t = buf.add([(0.5, 0.5)] * 4, "<2f", 4, "VEC2", 5126, 34962)
    a_c = buf.add([color] * 4, "<4f", 4, "VEC4", 5126, 34962)
    meshes.append({"name": name, "primitives": [{"attributes": {"POSITION": a_p, "NORMAL": a_n, "TEXCOORD_0": a_t, "COLOR_0": a_c},
                                                 "indices": a_i, "material": mat}]})

def lambert(name, **extra):
    m = {"name": name, "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0, "roughnessFactor": 1},
         "extensions": {"KHR_materials_specular": {"specularFactor": 0}}}
    m.update(extra)
    return m

gltf = {
    "asset": {"version": "2.0", "generator": "glint tests/data/vertex-colors/make.py"},
    "extensionsUsed": ["KHR_materials_specular"],
    "scene": 0,
    "scenes": [{"nodes": [0, 1, 2]}],
    "nodes": [{"mesh": 0}, {"mesh": 1}, {"camera": 0, "translation": [0, 0, 2], "name": "front"}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "aspectRatio": 1.0, "znear": 0.01}}],
    "meshes": meshes,
    "materials": [lambert("tinted"), lambert("cut", alphaMode="MASK")],
    "textures": [{"sampler": 0, "source": 0}],
    "samplers": [{"magFilter": 9728, "minFilter": 9728}],
    "images": [{"uri": "data:image/png;base64," + base64.b64encode(png.getvalue()).decode(), "name": "white"}],
    **buf.gltf_fields(),
}
with open("vertex-colors.gltf", "w") as f:
    json.dump(gltf, f, indent=1)
