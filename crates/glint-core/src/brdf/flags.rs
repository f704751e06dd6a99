//! Lobe flags: which kinds of scattering a BSDF has, and which one a sample
//! was drawn from (pbrt-v4's `BxDFFlags`, Mitsuba 3's `BSDFFlags`). The
//! integrator decides everything that depends on the material from these
//! alone: whether light sampling can pay at a vertex, which side of the
//! surface a ray leaves from, whether an emitter hit gets an MIS weight, and
//! when radiance crosses an interface. The bits are pbrt-v4's and are shared
//! with WGSL (`BSDF_*` in `shaders/common.wgsl`).

use std::ops::BitOr;

/// `BSDF_REFLECTION` in WGSL: light leaves on the side it arrived from.
pub const FLAG_REFLECTION: u32 = 1;
/// `BSDF_TRANSMISSION`: light leaves on the other side.
pub const FLAG_TRANSMISSION: u32 = 2;
/// `BSDF_DIFFUSE`: a lobe spread over the hemisphere.
pub const FLAG_DIFFUSE: u32 = 4;
/// `BSDF_GLOSSY`: a lobe with a finite pdf concentrated about a direction.
pub const FLAG_GLOSSY: u32 = 8;
/// `BSDF_SPECULAR`: a lobe the integrator treats as a delta: no light
/// sample can reach it, so an emitter its ray hits gets MIS weight 1.
pub const FLAG_SPECULAR: u32 = 16;

/// A set of lobe flags.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct BsdfFlags(pub u32);

impl BsdfFlags {
    pub const EMPTY: Self = Self(0);
    pub const REFLECTION: Self = Self(FLAG_REFLECTION);
    pub const TRANSMISSION: Self = Self(FLAG_TRANSMISSION);
    pub const DIFFUSE: Self = Self(FLAG_DIFFUSE);
    pub const GLOSSY: Self = Self(FLAG_GLOSSY);
    pub const SPECULAR: Self = Self(FLAG_SPECULAR);
    pub const DIFFUSE_REFLECTION: Self = Self(FLAG_DIFFUSE | FLAG_REFLECTION);
    pub const GLOSSY_REFLECTION: Self = Self(FLAG_GLOSSY | FLAG_REFLECTION);
    pub const SPECULAR_REFLECTION: Self = Self(FLAG_SPECULAR | FLAG_REFLECTION);
    pub const DIFFUSE_TRANSMISSION: Self = Self(FLAG_DIFFUSE | FLAG_TRANSMISSION);
    pub const GLOSSY_TRANSMISSION: Self = Self(FLAG_GLOSSY | FLAG_TRANSMISSION);
    pub const SPECULAR_TRANSMISSION: Self = Self(FLAG_SPECULAR | FLAG_TRANSMISSION);

    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// Whether any bit of `other` is set here.
    const fn intersects(self, other: Self) -> bool {
        self.0 & other.0 != 0
    }

    pub const fn is_reflective(self) -> bool {
        self.intersects(Self::REFLECTION)
    }

    pub const fn is_transmissive(self) -> bool {
        self.intersects(Self::TRANSMISSION)
    }

    pub const fn is_specular(self) -> bool {
        self.intersects(Self::SPECULAR)
    }

    /// pbrt-v4's `IsNonSpecular`: some lobe has a pdf a light sample can
    /// meet, so sampling lights here can pay.
    pub const fn is_non_specular(self) -> bool {
        self.intersects(Self(FLAG_DIFFUSE | FLAG_GLOSSY))
    }

    /// The same lobes, each counted as specular (the near-mirror rule).
    pub const fn as_specular(self) -> Self {
        Self((self.0 & !(FLAG_DIFFUSE | FLAG_GLOSSY)) | FLAG_SPECULAR)
    }

    /// The lobes of a reflective model with a diffuse and a glossy lobe
    /// (each where its flag is set). A glossy lobe with no diffuse beside
    /// it that the near-mirror rule covers (`near_mirror`: the model's
    /// lobe is at least as narrow as the context's threshold) counts as
    /// specular, so no light is sampled there.
    pub fn reflection(diffuse: bool, glossy: bool, near_mirror: bool) -> Self {
        if !diffuse && near_mirror {
            return if glossy {
                Self::SPECULAR_REFLECTION
            } else {
                Self::EMPTY
            };
        }
        let mut flags = Self::EMPTY;
        if diffuse {
            flags = flags | Self::DIFFUSE_REFLECTION;
        }
        if glossy {
            flags = flags | Self::GLOSSY_REFLECTION;
        }
        flags
    }

    /// Whether these lobes send light to a direction whose cosine with the
    /// geometric normal on the viewer's side is `cos_ng`: reflection above
    /// the surface (> 0), transmission below (< 0), nothing in its plane.
    pub fn scatters_to(self, cos_ng: f32) -> bool {
        (cos_ng > 0.0 && self.is_reflective()) || (cos_ng < 0.0 && self.is_transmissive())
    }
}

impl BitOr for BsdfFlags {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        self.union(rhs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The predicates by hand: pbrt-v4's bit values, and each side test.
    #[test]
    fn predicates_read_the_bits_they_name() {
        assert_eq!(
            [
                FLAG_REFLECTION,
                FLAG_TRANSMISSION,
                FLAG_DIFFUSE,
                FLAG_GLOSSY,
                FLAG_SPECULAR
            ],
            [1, 2, 4, 8, 16]
        );
        let plastic = BsdfFlags::DIFFUSE_REFLECTION | BsdfFlags::GLOSSY_REFLECTION;
        assert!(plastic.is_reflective() && !plastic.is_transmissive());
        assert!(plastic.is_non_specular() && !plastic.is_specular());
        assert!(
            plastic.scatters_to(0.5) && !plastic.scatters_to(-0.5) && !plastic.scatters_to(0.0)
        );
        let glass = BsdfFlags::SPECULAR_REFLECTION | BsdfFlags::SPECULAR_TRANSMISSION;
        assert!(glass.scatters_to(0.5) && glass.scatters_to(-0.5) && !glass.scatters_to(0.0));
        assert!(!glass.is_non_specular());
        assert_eq!(plastic.as_specular(), BsdfFlags::SPECULAR_REFLECTION);
        assert_eq!(
            BsdfFlags::GLOSSY_TRANSMISSION.as_specular(),
            BsdfFlags::SPECULAR_TRANSMISSION
        );
        assert!(!BsdfFlags::EMPTY.scatters_to(1.0) && !BsdfFlags::EMPTY.is_non_specular());
    }
}
