//! What an edit of a [`Scene`](super::Scene) changed, for the views that
//! mirror it.

use crate::light::LightSet;

/// What an edit of a scene changed (its edit methods return it), for the
/// views that mirror the scene to apply: glint-gpu's
/// `GpuRenderer::apply`, which the inspector calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneChange {
    /// The material (and its texture factors and slots) rewritten.
    pub material: Option<usize>,
    /// The environment's radiance rewritten.
    pub environment: bool,
    pub lights: LightsChange,
    /// The scene's set of model kinds changed ([`super::Scene::model_kinds_mask`]:
    /// the GPU's pipeline is specialised on it, so a new one is needed).
    pub models: bool,
}

impl SceneChange {
    /// Nothing changed.
    pub const NONE: Self = Self {
        material: None,
        environment: false,
        lights: LightsChange::Unchanged,
        models: false,
    };
}

/// How an edit changed the light set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightsChange {
    Unchanged,
    /// The same emitters (kinds and indices, so the triangles' and
    /// spheres' light indices stand) with other selection probabilities
    /// (an emission that moves the power-proportional choice).
    Weights,
    /// Emitters appeared or went: the triangles' light indices, and a
    /// pipeline specialised on the kinds present, are stale.
    Emitters,
}

impl LightsChange {
    /// The change from light set `before` to `after`.
    pub fn between(before: &LightSet, after: &LightSet) -> Self {
        if before.lights == after.lights {
            return Self::Unchanged;
        }
        let same_emitters = before.lights.len() == after.lights.len()
            && before
                .lights
                .iter()
                .zip(&after.lights)
                .all(|(a, b)| (a.kind, a.index) == (b.kind, b.index));
        if same_emitters {
            Self::Weights
        } else {
            Self::Emitters
        }
    }
}
