//! Procedural texturing and modelling (ch. 18) on the CPU: fractals, fractal terrain,
//! L-systems, Perlin noise and Worley's cellular texture. Each module is the reference its GPU
//! technique (techniques::ch18) and GLSL twin are checked against.
pub mod cellular;
pub mod fractal;
pub mod lsystem;
pub mod noise;
pub mod terrain;
