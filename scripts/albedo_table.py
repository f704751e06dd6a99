"""The 33 × 33 grid and the Rust writer of glint's albedo tables
(scripts/ggx-albedo-table.py, scripts/sheen-albedo-table.py): row j at
N·V = j/32 (row 0 at 1e-3, the grazing limit), column i at roughness i/32,
read bilinearly by `brdf::ggx::albedo_lookup`."""

N = 33


def grid():
    """The N·V of each row and the roughness of each column."""
    mus = [max(j / (N - 1), 1e-3) for j in range(N)]
    rs = [i / (N - 1) for i in range(N)]
    return mus, rs


def write_rust_table(path, name, title, table):
    """Writes `table` (N·N f32s, row-major) to `path` as the Rust constant
    `name`, under the module doc `title` (its lines, without `//! `)."""
    # Nine significant digits round-trip an f32; a float literal for both.
    words = ["%.9g" % float(x) for x in table]
    words = [w if ("." in w or "e" in w) else w + ".0" for w in words]
    rows = [", ".join(words[k : k + N]) for k in range(0, len(words), N)]
    with open(path, "w") as f:
        for line in title:
            f.write(f"//! {line}\n")
        f.write(f"//! `{name}[j·33 + i]` is E(N·V = j/32, roughness = i/32), row 0 at\n")
        f.write("//! N·V = 1e-3.\n\n")
        f.write("#[allow(clippy::excessive_precision)] // nine digits round-trip an f32\n")
        f.write(f"#[rustfmt::skip]\npub const {name}: [f32; {N * N}] = [\n")
        for row in rows:
            f.write(f"    {row},\n")
        f.write("];\n")
