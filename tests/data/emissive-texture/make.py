"""Writes emissive-quad.gltf: a quad whose 4x4 nearest emissive texture
(columns 0-1 black, 2-3 coloured) lights a coloured glossy floor, and a
quad textured only from the black columns (so not a light). The texel
table is repeated in crates/glint-core/tests/textures.rs; run
`python3 make.py` here after changing either."""
import base64, io, json, sys

sys.path.insert(0, "..")
from gltf_buffer import Buffer  # noqa: E402
from PIL import Image

COLS = {2: [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)],
        3: [(255, 255, 255), (255, 255, 0), (0, 255, 255), (255, 0, 255)]}
img = Image.new("RGB", (4, 4))
for j in range(4):
    for i in range(4):
        img.putpixel((i, j), COLS[i][j] if i in COLS else (0, 0, 0))
png = io.BytesIO(); img.save(png, "PNG")

def quad(x0, x1, z0, z1, y, down, u0, u1):
    # Vertices p0 (x0,z0), p1 (x1,z0), p2 (x0,z1), p3 (x1,z1); UV u along
    # x, v along z; facing -Y (down) or +Y.
    pos = [(x0, y, z0), (x1, y, z0), (x0, y, z1), (x1, y, z1)]
    uv = [(u0, 0.0), (u1, 0.0), (u0, 1.0), (u1, 1.0)]
    n = (0.0, -1.0 if down else 1.0, 0.0)
    idx = [0, 1, 2, 1, 3, 2] if down else [0, 2, 1, 1, 2, 3]
    return pos, [n] * 4, uv, idx

meshes = [quad(-0.2, 0.8, -0.3, 0.7, 1.5, True, 0.0, 1.0),     # emitter
          quad(2.0, 3.0, -0.3, 0.7, 1.5, True, 0.0, 0.45),     # black texels only
          quad(-4.0, 4.0, -4.0, 4.0, 0.0, False, 0.0, 1.0)]    # floor
buf = Buffer()
prims = []
for k, (pos, nrm, uv, idx) in enumerate(meshes):
    mn = [min(p[c] for p in pos) for c in range(3)]; mx = [max(p[c] for p in pos) for c in range(3)]
    a_p = buf.add(pos, "<3f", 4, "VEC3", 5126, 34962, (mn, mx))
    a_n = buf.add(nrm, "<3f", 4, "VEC3", 5126, 34962)
    a_t = buf.add(uv, "<2f", 4, "VEC2", 5126, 34962)
    a_i = buf.add(idx, "<H", 6, "SCALAR", 5123, 34963)
    prims.append({"attributes": {"POSITION": a_p, "NORMAL": a_n, "TEXCOORD_0": a_t}, "indices": a_i, "material": [0, 0, 1][k]})
gltf = {
    "asset": {"version": "2.0", "generator": "glint tests/data/emissive-texture/make.py"},
    "extensionsUsed": ["KHR_materials_emissive_strength"],
    "scene": 0,
    "scenes": [{"nodes": [0, 1, 2, 3]}],
    "nodes": [{"mesh": 0, "name": "emitter"}, {"mesh": 1, "name": "black"}, {"mesh": 2, "name": "floor"},
              {"camera": 0, "translation": [0.3, 0.9, 3.0], "name": "camera"}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "aspectRatio": 1.0, "znear": 0.01}}],
    "meshes": [{"primitives": [prims[0]]}, {"primitives": [prims[1]]}, {"primitives": [prims[2]]}],
    "materials": [
        {"name": "emitter", "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0, "roughnessFactor": 1},
         "emissiveFactor": [1.0, 0.8, 0.6], "emissiveTexture": {"index": 0},
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 5.0}}},
        {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.4, 0.25, 1], "metallicFactor": 0.3, "roughnessFactor": 0.4}},
    ],
    "textures": [{"sampler": 0, "source": 0}],
    "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}],
    "images": [{"uri": "data:image/png;base64," + base64.b64encode(png.getvalue()).decode(), "name": "emissive-4x4"}],
    **buf.gltf_fields(),
}
json.dump(gltf, open("emissive-quad.gltf", "w"), indent=1)
