pub mod brdf;
pub mod parse;
