"""The binary side of the small glTF files the make.py scripts beside it
write: one embedded buffer, its views and accessors. `import` it with
`sys.path.insert(0, "..")` from a script's own directory."""
import base64, struct


class Buffer:
    def __init__(self):
        self.blob = b""
        self.views = []
        self.accessors = []

    def add(self, data, fmt, count, type_, comp, target, minmax=None):
        """Appends `data` (packed with `fmt`, 4-byte aligned) as a view and
        an accessor; returns the accessor's index."""
        while len(self.blob) % 4:
            self.blob += b"\0"
        off = len(self.blob)
        raw = b"".join(struct.pack(fmt, *d) if isinstance(d, tuple) else struct.pack(fmt, d) for d in data)
        self.blob += raw
        self.views.append({"buffer": 0, "byteOffset": off, "byteLength": len(raw), "target": target})
        a = {"bufferView": len(self.views) - 1, "componentType": comp, "count": count, "type": type_}
        if minmax:
            a["min"], a["max"] = minmax
        self.accessors.append(a)
        return len(self.accessors) - 1

    def add_quad(self, pos, nrm, idx):
        """A quad's positions (with their bounds), normals and indices: the
        accessors (POSITION, NORMAL, indices)."""
        mn = [min(p[c] for p in pos) for c in range(3)]
        mx = [max(p[c] for p in pos) for c in range(3)]
        a_p = self.add(pos, "<3f", 4, "VEC3", 5126, 34962, (mn, mx))
        a_n = self.add(nrm, "<3f", 4, "VEC3", 5126, 34962)
        a_i = self.add(idx, "<H", 6, "SCALAR", 5123, 34963)
        return a_p, a_n, a_i

    def quad_meshes(self, meshes):
        """One glTF mesh per `(name, (pos, nrm, idx), material)`: its quad's
        accessors and its material."""
        out = []
        for name, (pos, nrm, idx), mat in meshes:
            a_p, a_n, a_i = self.add_quad(pos, nrm, idx)
            prim = {"attributes": {"POSITION": a_p, "NORMAL": a_n}, "indices": a_i, "material": mat}
            out.append({"name": name, "primitives": [prim]})
        return out

    def gltf_fields(self):
        """The `buffers`, `bufferViews` and `accessors` of the file."""
        uri = "data:application/octet-stream;base64," + base64.b64encode(self.blob).decode()
        return {
            "buffers": [{"byteLength": len(self.blob), "uri": uri}],
            "bufferViews": self.views,
            "accessors": self.accessors,
        }
