//! Quality presets: named trades of speed for accuracy. Their measured cost
//! and error are in `docs/speed-vs-accuracy.md` (from `glint converge --preset`).

use clap::ValueEnum;
use glint_core::integrator::{DEFAULT_MAX_DEPTH, DEFAULT_RR_DEPTH, TraceSettings};
use glint_core::mis::MisMode;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// 16 spp, 4 path segments, indirect light clamped at 2: fast, dark, biased.
    Draft,
    /// 128 spp, 12 path segments, indirect light clamped at 20: mildly biased.
    Preview,
    /// 1024 spp, full depth, no clamp: unbiased.
    Final,
}

impl Preset {
    pub fn name(self) -> &'static str {
        match self {
            Preset::Draft => "draft",
            Preset::Preview => "preview",
            Preset::Final => "final",
        }
    }

    /// The trace settings and spp of the preset.
    pub fn settings(self, seed: u32) -> (TraceSettings, u32) {
        let base = TraceSettings {
            mis: MisMode::Power,
            seed,
            rr_depth: DEFAULT_RR_DEPTH,
            ..Default::default()
        };
        match self {
            Preset::Draft => (
                TraceSettings {
                    max_depth: 4,
                    rr_depth: 3,
                    clamp: 2.0,
                    ..base
                },
                16,
            ),
            Preset::Preview => (
                TraceSettings {
                    max_depth: 12,
                    clamp: 20.0,
                    ..base
                },
                128,
            ),
            Preset::Final => (
                TraceSettings {
                    max_depth: DEFAULT_MAX_DEPTH,
                    clamp: 0.0,
                    ..base
                },
                1024,
            ),
        }
    }
}
