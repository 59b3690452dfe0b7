//! Chapter 8, "Hidden surface removal", on the GPU: one file per technique.
mod depth_complexity;
mod hzb_culling;
mod occlusion_query;
mod painter;
mod portals;

pub use depth_complexity::{
    complexity_camera, complexity_mesh, complexity_model, COMPLEXITY_OBJECTS,
};
pub use hzb_culling::{
    hzb_camera, hzb_instances, hzb_level_sizes, hzb_mesh, hzb_occluders, hzb_selected_occluders,
    hzb_wall_plan, HZB_WALLS, MAX_HZB_INSTANCES,
};
pub use occlusion_query::{
    box_matrix, query_camera, query_object_mesh, query_object_model, query_occluders, world_box,
    QUERY_GRID,
};
pub use painter::{painter_camera, painter_model, painter_order, painter_scene, PainterKey};

pub use portals::{
    portal_camera, portal_level, portal_view, portal_wedge, room_object_model, DOOR, ROOMS,
    ROOM_HEIGHT, ROOM_SIZE,
};

use crate::technique::TechniqueInfo;

/// The techniques of chapter 8, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    depth_complexity::INFO,
    hzb_culling::INFO,
    painter::INFO,
    occlusion_query::INFO,
    portals::INFO,
];
