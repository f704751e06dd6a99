pub mod brdf;
pub mod parse;
pub mod render;
