//! `brdf-grid` (13.1-13.15): every model side by side, one per row, a parameter sweep along each
//! row. The Vulkan code: a single full-screen triangle (no vertex buffer) whose fragment shader
//! ray-casts an analytic sphere per cell and reads that cell's parameters from a storage buffer.
//! The CPU twin of each pixel's inputs ([`brdf_grid_pixel`]) lets the tests compare every
//! covered pixel of a float render with `renderer::lighting`.
use super::lighting_err;
use crate::error::{Error, Result};
use crate::lighting::models::{Model, ModelParams};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::ColorTarget;
use crate::vk::Pass;
use crate::vk::{Buffer, Framebuffer, GraphicsPipelineDesc, Pipeline, RenderPass, RenderPassDesc};
use ash::vk;
use glam::{Vec3, Vec4};

/// The parameter each row of `brdf-grid` sweeps and its values at the first and last column.
pub fn sweep(model: Model) -> (&'static str, f32, f32) {
    match model {
        Model::Lambert => ("kd", 0.2, 1.0),
        Model::LambertWrap => ("wrap", 0.0, 1.0),
        Model::Phong
        | Model::BlinnPhong
        | Model::PhongNormalized
        | Model::BlinnPhongNormalized
        | Model::Anisotropic => ("p", 4.0, 256.0),
        Model::Ward => ("roughness", 2.0, 60.0),
        Model::WardAnisotropic => ("kt", 1.0, 60.0),
        Model::Minnaert => ("roughness", 0.0, 1.0),
        Model::LommelSeeliger => ("kd", 0.2, 1.0),
        Model::Rim => ("rim-power", 1.0, 8.0),
        Model::Strauss => ("smoothness", 0.0, 0.9),
        Model::OrenNayar => ("roughness", 0.0, 3.0),
        Model::CookTorrance => ("roughness", 0.05, 0.6),
        Model::AshikhminShirley => ("et", 1.0, 200.0),
    }
}

/// The parameters of cell (`column`, row = model) of a grid with `columns` columns.
pub fn brdf_grid_cell(model: Model, column: u32, columns: u32) -> Result<ModelParams> {
    let (name, a, b) = sweep(model);
    let f = if columns > 1 {
        column as f32 / (columns - 1) as f32
    } else {
        0.5
    };
    // Exponents sweep geometrically, the rest linearly.
    let v = if name == "p" || name == "et" || name == "kt" || model == Model::Ward {
        a * (b / a).powf(f)
    } else {
        a + (b - a) * f
    };
    let mut p = ModelParams::defaults(model);
    p.set(name, v).map_err(lighting_err)?;
    Ok(p)
}

/// The light direction of `brdf-grid` (unit, towards the light): upper right, in front.
pub fn brdf_grid_light() -> Vec3 {
    Vec3::new(0.5, 0.6, 0.62).normalize()
}

/// What ch13/brdf-grid.frag computes at the pixel centre (x + 0.5, y + 0.5): the cell index and
/// the sphere's unit normal, view, tangent and binormal; `None` outside the cell's disc. The same
/// f32 operations in the same order as the shader.
pub fn brdf_grid_pixel(
    x: u32,
    y: u32,
    extent: vk::Extent2D,
    columns: u32,
    rows: u32,
) -> Option<(usize, [Vec3; 4])> {
    let cell_w = extent.width as f32 / columns as f32;
    let cell_h = extent.height as f32 / rows as f32;
    let px = x as f32 + 0.5;
    let py = y as f32 + 0.5;
    let cx = ((px / cell_w) as u32).min(columns - 1);
    let cy = ((py / cell_h) as u32).min(rows - 1);
    let centre_x = (cx as f32 + 0.5) * cell_w;
    let centre_y = (cy as f32 + 0.5) * cell_h;
    let radius = 0.42 * cell_w.min(cell_h);
    let p = glam::Vec2::new((px - centre_x) / radius, -((py - centre_y) / radius));
    let r2 = p.dot(p);
    if r2 >= 1.0 {
        return None;
    }
    let n = Vec3::new(p.x, p.y, (1.0 - r2).sqrt());
    let v = Vec3::Z;
    let t = Vec3::new(n.z, 0.0, -n.x).normalize();
    let b = n.cross(t);
    Some(((cy * columns + cx) as usize, [n, v, t, b]))
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GridPush {
    light: Vec4,
    size: [u32; 4],
}

struct BrdfGrid {
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    pipeline: Pipeline,
    sets: crate::vk::pipeline::DescriptorSets,
    _cells: Buffer,
    push: GridPush,
    legend: String,
}

fn create_brdf_grid(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "brdf-grid";
    let ctx = setup.ctx;
    let columns = u32::try_from(setup.params.int("columns"))
        .ok()
        .filter(|c| (1..=16).contains(c))
        .ok_or_else(|| Error::Parameter(format!("{name}: columns must be 1..=16")))?;
    let models = Model::ALL;
    let rows = models.len() as u32;
    let mut cells = Vec::with_capacity((rows * columns) as usize);
    let mut legend = format!(
        "{rows} rows x {columns} columns; light from {:?}, view along -z\n",
        brdf_grid_light().to_array()
    );
    for &m in models.iter() {
        let (param, a, b) = sweep(m);
        legend.push_str(&format!("{:<24} {param} {a} .. {b}\n", m.name()));
        for c in 0..columns {
            cells.push(brdf_grid_cell(m, c, columns)?);
        }
    }
    let render_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(name, vec![setup.output_attachment([0.0; 4])]),
    )?;
    // Single-sampled (`--msaa` does not apply): the slot's output is the only attachment.
    let framebuffers =
        ColorTarget::new(setup, name)?.framebuffers(setup, &render_pass, None, name)?;
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["common/fullscreen.vert", "ch13/brdf-grid.frag"]),
        render_pass.raw,
        0,
    )?;
    let cells_buf = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&cells),
        vk::BufferUsageFlags::STORAGE_BUFFER,
        &format!("{name}.cells"),
    )?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    pipeline
        .layout
        .write_buffer(sets.first()?, 0, 0, &cells_buf)?;
    let push = GridPush {
        light: brdf_grid_light().extend(0.0),
        size: [setup.extent.width, setup.extent.height, columns, rows],
    };
    Ok(Box::new(BrdfGrid {
        render_pass,
        framebuffers,
        pipeline,
        sets,
        _cells: cells_buf,
        push,
        legend,
    }))
}

impl Technique for BrdfGrid {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!("brdf-grid: no framebuffer for slot {}", frame.slot))
        })?;
        let output = frame.output;
        frame.begin(Pass::new("spheres").render_pass(&self.render_pass, &[output]))?;
        self.render_pass.begin(frame.cmd, fb);
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        self.pipeline.push(frame.cmd, &self.push)?;
        // SAFETY: inside the render pass; three vertices from gl_VertexIndex.
        unsafe { frame.ctx.device().cmd_draw(frame.cmd, 3, 1, 0, 0) };
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
    fn report(&self) -> Option<String> {
        Some(self.legend.clone())
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "brdf-grid",
    section: "13.1-13.15",
    description: "every lighting model on analytic spheres, one model per row, one parameter swept along each row (legend in NAME.txt)",
    params: &[ParamSpec {
        name: "columns",
        kind: ParamKind::Int { min: 1, max: 16 },
        default: "5",
        help: "parameter values per row",
    }],
    msaa: Msaa::No("its spheres are ray-cast per pixel inside one full-screen triangle, so multisampling (which smooths triangle edges) would change nothing"),
    features: &[],
    create: create_brdf_grid,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_grid_cell_has_valid_parameters() {
        for m in Model::ALL {
            for c in 0..16 {
                brdf_grid_cell(m, c, 16).unwrap();
            }
        }
    }
}
