#!/usr/bin/env python3
"""Writes a .glb of one UV sphere mesh drawn by a grid of nodes: the scene
docs/performance.md measures instancing on (memory and load time grow with
the unique triangles, not with the instances).

    python3 scripts/make-instanced-grid.py OUT.glb [--nodes 500] [--rings 70]

A sphere of R rings and 2R segments has 4R(R-1) triangles (70 rings:
19,320); 500 nodes of it draw 9.66 M. `--gpu-instancing` draws the grid
from one node with EXT_mesh_gpu_instancing instead of one node each.
`--textured` gives the sphere normals, UVs, a base colour and a normal texture (a
4×4 checker and a flat normal map, embedded PNGs), as a production mesh
has: glint then stores its UV rows and MikkTSpace tangents per triangle.
"""
import argparse
import base64
import json
import math
import struct
import zlib

import numpy as np


def sphere(rings):
    segs = 2 * rings
    th = np.linspace(0.0, math.pi, rings + 1)
    ph = np.linspace(0.0, 2.0 * math.pi, segs + 1)
    t, p = np.meshgrid(th, ph, indexing="ij")
    pos = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], -1).reshape(-1, 3)
    idx = []
    for i in range(rings):
        for j in range(segs):
            a, b = i * (segs + 1) + j, (i + 1) * (segs + 1) + j
            if i != 0:
                idx.append((a, a + 1, b))
            if i != rings - 1:
                idx.append((a + 1, b + 1, b))
    uv = np.stack([p / (2.0 * math.pi), t / math.pi], -1).reshape(-1, 2)
    return pos.astype(np.float32), uv.astype(np.float32), np.array(idx, dtype=np.uint32).reshape(-1)


def png_uri(rgb):
    """An 8-bit RGB PNG of the H×W×3 array `rgb`, as a data URI."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\0" + rgb[y].astype(np.uint8).tobytes() for y in range(h))
    chunk = lambda tag, data: (struct.pack(">I", len(data)) + tag + data
                               + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    return "data:image/png;base64," + base64.b64encode(png).decode()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--nodes", type=int, default=500)
    ap.add_argument("--rings", type=int, default=70)
    ap.add_argument("--gpu-instancing", action="store_true")
    ap.add_argument("--textured", action="store_true")
    a = ap.parse_args()
    pos, uv, idx = sphere(a.rings)
    side = math.ceil(math.sqrt(a.nodes))
    grid = [(2.5 * (k % side), 2.5 * (k // side), 0.0) for k in range(a.nodes)]
    blobs = [idx.tobytes(), pos.tobytes()]
    views = [
        {"buffer": 0, "byteOffset": 0, "byteLength": len(blobs[0]), "target": 34963},
        {"buffer": 0, "byteOffset": len(blobs[0]), "byteLength": len(blobs[1]), "target": 34962},
    ]
    accessors = [
        {"bufferView": 0, "componentType": 5125, "count": int(idx.size), "type": "SCALAR"},
        {"bufferView": 1, "componentType": 5126, "count": int(len(pos)), "type": "VEC3",
         "min": pos.min(0).tolist(), "max": pos.max(0).tolist()},
    ]
    doc = {
        "asset": {"version": "2.0", "generator": "glint scripts/make-instanced-grid.py"},
        "scene": 0,
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.5, 0.3, 1.0],
                                                "metallicFactor": 0.0, "roughnessFactor": 0.5}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0, "material": 0}]}],
    }
    if a.textured:
        off = len(blobs[0]) + len(blobs[1])
        blobs.append(uv.tobytes())
        views.append({"buffer": 0, "byteOffset": off, "byteLength": uv.nbytes, "target": 34962})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5126,
                          "count": int(len(uv)), "type": "VEC2"})
        doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = len(accessors) - 1
        # The unit sphere's normals are its positions (MikkTSpace needs them).
        off = sum(len(b) for b in blobs)
        blobs.append(pos.tobytes())
        views.append({"buffer": 0, "byteOffset": off, "byteLength": pos.nbytes, "target": 34962})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5126,
                          "count": int(len(pos)), "type": "VEC3"})
        doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = len(accessors) - 1
        checker = np.kron((np.indices((4, 4)).sum(0) % 2)[..., None] * 155 + 100,
                          np.ones((1, 1, 3), dtype=np.int64))
        flat = np.tile(np.array([128, 128, 255]), (4, 4, 1))
        doc["images"] = [{"uri": png_uri(checker)}, {"uri": png_uri(flat)}]
        doc["textures"] = [{"source": 0}, {"source": 1}]
        m = doc["materials"][0]
        m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
        m["normalTexture"] = {"index": 1}
    if a.gpu_instancing:
        t = np.array(grid, dtype=np.float32)
        off = sum(len(b) for b in blobs)
        blobs.append(t.tobytes())
        views.append({"buffer": 0, "byteOffset": off, "byteLength": t.nbytes})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5126,
                          "count": a.nodes, "type": "VEC3"})
        doc["nodes"] = [{"mesh": 0, "extensions": {"EXT_mesh_gpu_instancing": {
            "attributes": {"TRANSLATION": len(accessors) - 1}}}}]
        doc["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    else:
        doc["nodes"] = [{"mesh": 0, "translation": list(g)} for g in grid]
    doc["scenes"] = [{"nodes": list(range(len(doc["nodes"])))}]
    body = b"".join(blobs)
    doc.update({"buffers": [{"byteLength": len(body)}], "bufferViews": views, "accessors": accessors})
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    body += b"\0" * (-len(body) % 4)
    with open(a.out, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(body)))
        f.write(struct.pack("<II", len(js), 0x4E4F534A) + js)
        f.write(struct.pack("<II", len(body), 0x004E4942) + body)
    print(f"{a.out}: {a.nodes} draws of {idx.size // 3} triangles = {a.nodes * idx.size // 3} triangles")


if __name__ == "__main__":
    main()
