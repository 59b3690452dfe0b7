//! Chapter 16, special effects, on the GPU: one file per technique, and the `effects-check`
//! kernel that runs the techniques' shader functions against their CPU twins
//! (`renderer::effects`).
mod ambient_cubes;
mod bump_mapping;
mod cone_map;
mod deferred;
mod dof;
mod effects_check;
mod env_refraction;
mod env_sky;
mod fur;
mod hdr;
mod layered_fog;
mod light_prepass;
mod overlay;
mod parallax;
mod perez_sky;
mod planar_reflection;
mod rsm;
mod soft_particles;
mod splatting;
mod ssao;
mod water;

pub use ambient_cubes::{
    cube_centres, face_view, GRID_HI, GRID_LO, LIGHT_E as CUBES_LIGHT_E, SKY as CUBES_SKY,
};
/// The ambient-cube grid's first and last centres.
pub const CUBES_GRID: (glam::Vec3, glam::Vec3) = (GRID_LO, GRID_HI);
pub use bump_mapping::{fieldstone_normal_map, with_book_tangents};
pub use deferred::{
    deferred_camera, ground_albedo, ground_mesh, knot_model, GROUND_SPECULAR, GROUND_Y, LIGHT_SEED,
    TRANSPARENT_ALBEDO, TRANSPARENT_CENTER, TRANSPARENT_RADIUS, TRANSPARENT_SPECULAR,
};
pub use effects_check::{field_texture, FUNCTIONS as CHECK_FUNCTIONS, RELIEF};
pub use hdr::{hdr_camera, HDR_FORMAT};
pub use layered_fog::{fog_camera, FOG_COLOR};
pub use parallax::{parallax_camera, METHODS as PARALLAX_METHODS};
pub use perez_sky::perez_sky_view;
pub use planar_reflection::{mirror_camera, MIRROR};
pub use rsm::{rsm_light, Gather as RsmGather, LIGHT_E as RSM_LIGHT_E, PATTERN_SEED};
pub use ssao::{AMBIENT as SSAO_AMBIENT, AO_FORMAT, LIGHT as SSAO_LIGHT, ROTATE_SEED};

use crate::kernel::KernelInfo;
use crate::technique::{float, TechniqueInfo};

/// The first depth/stencil format the device can attach (D32_SFLOAT_S8_UINT, else
/// D24_UNORM_S8_UINT); `Unsupported`, naming `who`, when it has neither.
fn depth_stencil_format(
    setup: &crate::technique::Setup,
    who: &str,
) -> crate::error::Result<ash::vk::Format> {
    use ash::vk;
    for f in [
        vk::Format::D32_SFLOAT_S8_UINT,
        vk::Format::D24_UNORM_S8_UINT,
    ] {
        // SAFETY: a plain query on a valid physical device.
        let props = unsafe {
            setup
                .ctx
                .instance()
                .get_physical_device_format_properties(setup.ctx.physical_device(), f)
        };
        if props
            .optimal_tiling_features
            .contains(vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT)
        {
            return Ok(f);
        }
    }
    Err(crate::error::Error::Unsupported(format!(
        "{who} needs a depth/stencil format (D32_SFLOAT_S8_UINT or D24_UNORM_S8_UINT)"
    )))
}

/// The techniques of chapter 16, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    planar_reflection::INFO,
    layered_fog::INFO,
    soft_particles::INFO,
    bump_mapping::INFO,
    env_refraction::INFO,
    fur::INFO,
    parallax::INFO,
    perez_sky::INFO,
    hdr::INFO,
    water::INFO,
    ssao::INFO,
    dof::INFO,
    deferred::INFO,
    light_prepass::INFO,
    ambient_cubes::INFO,
    rsm::INFO,
    splatting::INFO,
];

/// The kernels of chapter 16 (`ashlar compute`).
pub(crate) const KERNELS: &[KernelInfo] = &[effects_check::KERNEL, cone_map::KERNEL];
