//! The path tracer's bind group (group 0): one table of named bindings, the
//! `@binding`s of `shaders/pathtrace_bindings.wgsl`. The renderer binds
//! each buffer by its [`Binding`], never by its place in a list, and
//! `tests/layout.rs` reflects the composed WGSL with naga and checks every
//! binding's name, index and access against this table, both ways.

/// How the shader may use a binding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Read,
    ReadWrite,
}

/// A binding of the path tracer; its discriminant is its `@binding`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    Params = 0,
    Materials = 1,
    TriangleWords = 2,
    WideNodes = 3,
    Spheres = 4,
    Lights = 5,
    Accum = 6,
    AccumSq = 7,
    AccumC = 8,
    Preview = 9,
    PunctualLights = 10,
    EnvironmentMap = 11,
    Texels = 12,
    TextureInfos = 13,
    MaterialTextures = 14,
    TriangleUvs = 15,
    WideLeaves = 16,
    Coverage = 17,
    TriangleColors = 18,
    Instances = 19,
    AlbedoTables = 20,
    Features = 21,
    /// The triangles past the first binding's, in up to three more
    /// ([`TRIANGLE_BINDINGS`]).
    TriangleWords1 = 22,
    TriangleWords2 = 23,
    TriangleWords3 = 24,
    /// The texels past the first binding's, in up to three more
    /// ([`TEXEL_BINDINGS`]).
    Texels1 = 25,
    Texels2 = 26,
    Texels3 = 27,
    /// glint-core's `texture::texel_decode()`: the 8-bit texels' decoding
    /// tables.
    TexelDecode = 28,
}

/// How many bindings the triangles may spread over: a scene whose
/// triangles' words exceed one storage binding (lavapipe's 128 MiB holds
/// about 2.3 M triangles of a closed mesh, 57 bytes each) fills them in
/// order.
pub const TRIANGLE_BINDINGS: usize = 4;

/// How many bindings the texels may spread over, as the triangles do:
/// glint-core's `texture::MAX_TEXEL_BYTES` is what four of wgpu's default
/// (and lavapipe's) 128 MiB bindings hold, three 2048² textures at 16
/// bytes a texel being more than one.
pub const TEXEL_BINDINGS: usize = 4;

impl Binding {
    pub const ALL: [Binding; 29] = [
        Binding::Params,
        Binding::Materials,
        Binding::TriangleWords,
        Binding::WideNodes,
        Binding::Spheres,
        Binding::Lights,
        Binding::Accum,
        Binding::AccumSq,
        Binding::AccumC,
        Binding::Preview,
        Binding::PunctualLights,
        Binding::EnvironmentMap,
        Binding::Texels,
        Binding::TextureInfos,
        Binding::MaterialTextures,
        Binding::TriangleUvs,
        Binding::WideLeaves,
        Binding::Coverage,
        Binding::TriangleColors,
        Binding::Instances,
        Binding::AlbedoTables,
        Binding::Features,
        Binding::TriangleWords1,
        Binding::TriangleWords2,
        Binding::TriangleWords3,
        Binding::Texels1,
        Binding::Texels2,
        Binding::Texels3,
        Binding::TexelDecode,
    ];

    pub const fn index(self) -> u32 {
        self as u32
    }

    /// The WGSL variable it is bound to.
    pub const fn wgsl_name(self) -> &'static str {
        match self {
            Binding::Params => "params",
            Binding::Materials => "materials",
            Binding::TriangleWords => "triangle_words",
            Binding::TriangleWords1 => "triangle_words_1",
            Binding::TriangleWords2 => "triangle_words_2",
            Binding::TriangleWords3 => "triangle_words_3",
            Binding::WideNodes => "wide_nodes",
            Binding::Spheres => "spheres",
            Binding::Lights => "lights",
            Binding::Accum => "accum",
            Binding::AccumSq => "accum_sq",
            Binding::AccumC => "accum_c",
            Binding::Preview => "preview",
            Binding::PunctualLights => "punctual_lights",
            Binding::EnvironmentMap => "environment_map",
            Binding::Texels => "texels",
            Binding::Texels1 => "texels_1",
            Binding::Texels2 => "texels_2",
            Binding::Texels3 => "texels_3",
            Binding::TexelDecode => "texel_decode",
            Binding::TextureInfos => "texture_infos",
            Binding::MaterialTextures => "material_textures",
            Binding::TriangleUvs => "triangle_uvs",
            Binding::WideLeaves => "wide_leaves",
            Binding::Coverage => "coverage",
            Binding::TriangleColors => "triangle_colors",
            Binding::Instances => "instances",
            Binding::AlbedoTables => "albedo_tables",
            Binding::Features => "features",
        }
    }

    /// The accumulation, the preview and the features are written; the
    /// scene is read.
    pub const fn access(self) -> Access {
        match self {
            Binding::Accum
            | Binding::AccumSq
            | Binding::AccumC
            | Binding::Preview
            | Binding::Features => Access::ReadWrite,
            _ => Access::Read,
        }
    }
}

/// The bind group of `buffers`, each at its binding's index. Panics on a
/// binding given twice or left out: that is a bug in the renderer, which
/// lists every binding by name.
pub fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    buffers: &[(Binding, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    for b in Binding::ALL {
        let n = buffers.iter().filter(|(x, _)| *x == b).count();
        assert!(n == 1, "binding {b:?} given {n} times");
    }
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|(b, buf)| wgpu::BindGroupEntry {
            binding: b.index(),
            resource: buf.as_entire_binding(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("pathtrace"),
        layout,
        entries: &entries,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ALL` lists every binding once, in index order.
    #[test]
    fn all_lists_every_binding_in_order() {
        for (i, b) in Binding::ALL.iter().enumerate() {
            assert_eq!(b.index() as usize, i, "{b:?}");
        }
    }
}
