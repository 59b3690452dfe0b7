//! Chapter 9, "Modern OpenGL: the beginning", as Vulkan: one file per technique.
mod cube_map;
mod draw_calls;
mod instancing;
mod interpolation;
mod knot_textured;
mod point_sprites;
mod render_to_texture;
mod texture_3d;
mod triangle;

pub use cube_map::{cube_map_camera, skybox_matrix, CUBE_FACE, MIRROR_SPHERE};
pub use draw_calls::{
    calls_per_frame, layout as draw_calls_layout, Mode as DrawMode, Object as DrawObject,
};
pub use instancing::{instance_offset, instancing_camera, instancing_model, INSTANCES};
pub use interpolation::RGB_TRIANGLE;
pub use point_sprites::{
    sprite_camera, sprite_model, sprite_order, sprite_points, SPRITES, SPRITE_SIZE, SPRITE_TEXTURE,
};
pub use render_to_texture::{
    rtt_cube, rtt_cube_camera, rtt_cube_model, rtt_knot_camera, rtt_knot_model, RTT_GREY, RTT_SIZE,
};
pub use texture_3d::{VOLUME_SEED, VOLUME_SIZE};
pub use triangle::TRIANGLE;

use crate::technique::TechniqueInfo;

/// The techniques of chapter 9, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    draw_calls::INFO,
    triangle::INFO,
    interpolation::INFO,
    knot_textured::INFO,
    texture_3d::INFO,
    cube_map::INFO,
    instancing::INFO,
    render_to_texture::INFO,
    point_sprites::INFO,
];
