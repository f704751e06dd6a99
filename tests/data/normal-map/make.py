"""Writes normal-quad.gltf: an upward 2 m quad (UV u along +x, v along +z,
so up the image is -z) with a 2x1 nearest normal texture and no TANGENT
(glint generates MikkTSpace tangents): the left texel (x < 0) tilts the
normal up the image (green), the right one along +u (red). A small coloured glossy tile floats above it,
under a directional and a point light.

Also writes normal-quad-mirrored.gltf: the same quad with u mirrored (u
along -x, as on the mirrored half of a real asset's UV layout), so the
tangent is -x and its handedness w = -1, twice: without TANGENT (glint's
MikkTSpace must find w = -1) with normalTexture.scale 0.5, and beside it
(x + 2.5) with an explicit TANGENT (-1, 0, 0, -1) and scale 1.5.

And coat-normal-quad.gltf: the quad under a clear coat that keeps the
vertex normal, and beside it (x + 2.5) a plain quad under a coat bent by
the texture (clearcoatNormalTexture, scale 0.8).

The texels are repeated in crates/glint-core/tests/textures.rs; run
`python3 make.py` here after changing either."""
import base64, io, json, math, struct
from PIL import Image

TEXELS = [(128, 218, 218), (218, 128, 218)]  # ≈ 45° tilts: 2·218/255 − 1 = 0.7098
img = Image.new("RGB", (2, 1))
for i, t in enumerate(TEXELS):
    img.putpixel((i, 0), t)
png = io.BytesIO(); img.save(png, "PNG")

def write(name, mirrored=False, coated=False):
    global blob, views, accessors
    pos = [(-1.0, 0.0, -1.0), (1.0, 0.0, -1.0), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0)]
    uv = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
    if mirrored:
        uv = [(1.0 - u, v) for u, v in uv]
    nrm = [(0.0, 1.0, 0.0)] * 4
    idx = [0, 2, 1, 1, 2, 3]
    blob = b""; views = []; accessors = []
    def add(data, fmt, type_, comp, target, minmax=None):
        global blob
        while len(blob) % 4: blob += b"\0"
        off = len(blob); raw = b"".join(struct.pack(fmt, *d) if isinstance(d, tuple) else struct.pack(fmt, d) for d in data)
        blob += raw
        views.append({"buffer": 0, "byteOffset": off, "byteLength": len(raw), "target": target})
        a = {"bufferView": len(views) - 1, "componentType": comp, "count": len(data), "type": type_}
        if minmax: a["min"], a["max"] = minmax
        accessors.append(a); return len(accessors) - 1
    a_p = add(pos, "<3f", "VEC3", 5126, 34962, ([-1.0, 0.0, -1.0], [1.0, 0.0, 1.0]))
    a_n = add(nrm, "<3f", "VEC3", 5126, 34962)
    a_t = add(uv, "<2f", "VEC2", 5126, 34962)
    a_i = add(idx, "<H", "SCALAR", 5123, 34963)
    if mirrored:
        a_tan = add([(-1.0, 0.0, 0.0, -1.0)] * 4, "<4f", "VEC4", 5126, 34962)
    gltf = {
        "asset": {"version": "2.0", "generator": "glint tests/data/normal-map/make.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "directional", "color": [1.0, 0.9, 0.7], "intensity": 3.0},
            {"type": "point", "color": [0.4, 0.6, 1.0], "intensity": 2.0}]}},
        "scene": 0,
        "scenes": [{"nodes": [0, 1, 2, 3, 4]}],
        "nodes": [
            {"mesh": 0, "name": "quad"},
            {"mesh": 1, "name": "tile", "translation": [0.4, 0.3, 0.3], "scale": [0.3, 0.3, 0.3]},
            {"camera": 0, "name": "camera", "translation": [0.0, 2.2, 2.2],
             "rotation": [-math.sin(math.pi / 8), 0.0, 0.0, math.cos(math.pi / 8)]},
            # Travelling along -Z rotated 60° down about X, from behind the camera's left.
            {"extensions": {"KHR_lights_punctual": {"light": 0}},
             "rotation": [-math.sin(math.pi / 6), 0.0, 0.0, math.cos(math.pi / 6)]},
            {"extensions": {"KHR_lights_punctual": {"light": 1}}, "translation": [-0.8, 1.0, 0.6]},
        ],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "aspectRatio": 1.0, "znear": 0.01}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": a_p, "NORMAL": a_n, "TEXCOORD_0": a_t}, "indices": a_i, "material": 0}]},
                   {"primitives": [{"attributes": {"POSITION": a_p, "NORMAL": a_n}, "indices": a_i, "material": 1}]}],
        "materials": [
            {"name": "bumpy", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.5, 0.2, 1], "metallicFactor": 0.0, "roughnessFactor": 0.5},
             "normalTexture": {"index": 0}},
            {"name": "tile", "pbrMetallicRoughness": {"baseColorFactor": [0.3, 0.6, 0.4, 1], "metallicFactor": 0.5, "roughnessFactor": 0.3}},
        ],
        "textures": [{"sampler": 0, "source": 0}],
        "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}],
        "images": [{"uri": "data:image/png;base64," + base64.b64encode(png.getvalue()).decode(), "name": "normal-2x1"}],
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
        "bufferViews": views,
        "accessors": accessors,
    }
    if coated:
        # The coat's own normal (KHR_materials_clearcoat): the bumpy base
        # under a coat that keeps the vertex normal, and beside it a plain
        # base under a coat bent by the same texture (its tangents from
        # MikkTSpace on the coat's texture alone).
        gltf["extensionsUsed"].append("KHR_materials_clearcoat")
        gltf["materials"][0]["extensions"] = {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.25}}
        gltf["materials"].append({"name": "coat-bumpy", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.5, 0.8, 1], "metallicFactor": 0.0, "roughnessFactor": 0.5},
                                  "extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.25,
                                                                             "clearcoatNormalTexture": {"index": 0, "scale": 0.8}}}})
        gltf["meshes"].append({"primitives": [{"attributes": {"POSITION": a_p, "NORMAL": a_n, "TEXCOORD_0": a_t}, "indices": a_i, "material": 2}]})
    if mirrored or coated:
        gltf["scenes"][0]["nodes"].append(5)
        gltf["nodes"].append({"mesh": 2, "name": "quad with TANGENT" if mirrored else "coat-bumpy quad", "translation": [2.5, 0.0, 0.0]})
        gltf["nodes"][2]["translation"] = [1.25, 2.2, 3.4]
        down = math.atan2(2.2, 3.4) / 2  # look at the quads' centre line
        gltf["nodes"][2]["rotation"] = [-math.sin(down), 0.0, 0.0, math.cos(down)]
    if mirrored:
        gltf["meshes"].append({"primitives": [{"attributes": {"POSITION": a_p, "NORMAL": a_n, "TEXCOORD_0": a_t, "TANGENT": a_tan}, "indices": a_i, "material": 2}]})
        gltf["materials"][0]["normalTexture"]["scale"] = 0.5
        gltf["materials"].append({"name": "bumpy with TANGENT", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.5, 0.8, 1], "metallicFactor": 0.0, "roughnessFactor": 0.5},
                                  "normalTexture": {"index": 0, "scale": 1.5}})
    json.dump(gltf, open(name, "w"), indent=1)

write("normal-quad.gltf")
write("normal-quad-mirrored.gltf", mirrored=True)
write("coat-normal-quad.gltf", coated=True)
