pub mod backend;
pub mod brdf;
pub mod converge;
pub mod parse;
pub mod plot;
pub mod preset;
pub mod render;
