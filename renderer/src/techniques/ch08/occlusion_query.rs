//! `occlusion-query` (8.8): hardware occlusion queries. A grid of 8×8 tori stands behind three
//! walls (the occluders, drawn first). Each object owns one query of a `VK_QUERY_TYPE_OCCLUSION`
//! pool per frame slot; the frame's command buffer resets the pool before its render pass,
//! wraps draws in `vkCmdBeginQuery`/`vkCmdEndQuery` and, after the pass, copies every result
//! into a host-visible buffer (`vkCmdCopyQueryPoolResults` with WAIT, then a transfer → host
//! barrier), so the CPU never stalls on a query: it reads a slot's results when it records that
//! slot again, after the frame loop waited for it (the book's "never wait on the CPU").
//!
//! `--set cull=`:
//! - `none`: every object drawn, no queries (the baseline);
//! - `boxes`: after the occluders, every object's bounding box is queried (colour and depth
//!   writes off, depth test LESS), then the objects whose box passed samples the last time this
//!   slot ran are drawn; the first frame of a slot draws everything;
//! - `chc`: the principles of CHC++ the book lists, on a flat list: objects sorted front to
//!   back; an object visible last time is drawn with its own geometry inside its query (no
//!   extra box), one invisible last time is only box-queried; an eye inside a box counts as
//!   visible. The latency is the number of frames in flight.
//!
//! `--set precise=true` asks for exact sample counts (VK_QUERY_CONTROL_PRECISE_BIT, feature
//! occlusionQueryPrecise); without it a visible query may report any non-zero count. The
//! drawn / culled / box-query counts of every frame and the last frame's sample counts are in
//! the results (`NAME.json`).
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::spatial::Aabb;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{lit_material, uniform_buffer, DepthPass, MeshBuffers, Transform};
use crate::vk::{
    Access, Blend, Buffer, GraphicsPipelineDesc, Image, OcclusionQueries, Pass, Pipeline,
    VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

/// Objects along each side of the grid.
pub const QUERY_GRID: usize = 8;
/// Frames whose counts the results keep.
const LOG_FRAMES: usize = 4096;

/// The object mesh (the book's torus).
pub fn query_object_mesh() -> Mesh {
    Mesh::torus(0.5, 1.5, 48, 24)
}

/// Object `i`'s model matrix at `time`: on a 4.5-unit grid, each turning about its own
/// vertical axis and tilted.
pub fn query_object_model(i: usize, time: f32) -> Mat4 {
    let (gx, gy) = ((i % QUERY_GRID) as f32, (i / QUERY_GRID) as f32);
    let c = 4.5 * (QUERY_GRID as f32 - 1.0) * 0.5;
    Mat4::from_translation(Vec3::new(4.5 * gx - c, 4.5 * gy - c, 0.5))
        * Mat4::from_rotation_z(0.5 * time + i as f32)
        * Mat4::from_rotation_x(0.6)
}

/// The occluders: three walls, as boxes (min, max).
pub fn query_occluders() -> Vec<(Vec3, Vec3)> {
    vec![
        (Vec3::new(-16.0, -11.5, -1.5), Vec3::new(-1.5, -10.9, 5.0)),
        (Vec3::new(3.0, -11.5, -1.5), Vec3::new(16.0, -10.9, 4.0)),
        (Vec3::new(-8.0, 2.0, -1.5), Vec3::new(10.0, 2.6, 7.5)),
    ]
}

/// Low over the grid, looking across the walls.
pub fn query_camera() -> Camera {
    Camera {
        eye: Vec3::new(3.0, -38.0, 9.0),
        center: Vec3::new(0.0, 0.0, -1.0),
        up: Vec3::Z,
        fovy_degrees: 45.0,
        near: 0.5,
        far: 100.0,
    }
}

/// The world-space box of `local` under `model` (its 8 corners transformed: conservative).
pub fn world_box(local: &Aabb, model: Mat4) -> Aabb {
    let corners = local.corners().map(|c| model.transform_point3(c));
    Aabb::from_points(&corners).unwrap_or(*local)
}

/// The matrix that maps the unit cube [0, 1]³ onto `b`.
pub fn box_matrix(b: &Aabb) -> Mat4 {
    Mat4::from_translation(b.min) * Mat4::from_scale(b.max - b.min)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Cull {
    None,
    Boxes,
    Chc,
}

/// What one query of the last recorded frame covered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Queried {
    Nothing,
    Box,
    Object,
}

struct SlotState {
    queries: OcclusionQueries,
    /// What each query covered when the slot last ran (its results are in `queries`).
    queried: Vec<Queried>,
    ran: bool,
}

struct OcclusionQuery {
    pass: DepthPass,
    lit: Pipeline,
    object_set: vk::DescriptorSet,
    occluder_set: vk::DescriptorSet,
    _sets: crate::vk::pipeline::DescriptorSets,
    probe: Pipeline,
    object: MeshBuffers,
    unit_box: MeshBuffers,
    occluders: Vec<MeshBuffers>,
    local_box: Aabb,
    cull: Cull,
    precise: bool,
    /// The newest visibility known (from the slot that ran last with results).
    visible: Vec<bool>,
    slots: Vec<SlotState>,
    last_slot: Option<usize>,
    log: Vec<[u32; 3]>,
    aspect: f32,
    _materials: [Buffer; 2],
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "occlusion-query";
    let ctx = setup.ctx;
    let precise = setup.params.bool("precise");
    if precise && !ctx.features().occlusion_query_precise {
        return Err(Error::Unsupported(format!(
            "occlusion-query: precise=true needs occlusionQueryPrecise, which this device ({}) lacks",
            ctx.device_name()
        )));
    }
    let pass = DepthPass::new(setup, name, [0.55, 0.65, 0.8, 1.0])?;
    let lit = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["common/mesh.vert", "common/lit.frag"])
            .samples(setup.samples)
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth(),
        pass.render_pass.raw,
        0,
    )?;
    // Bounding-box probes: both faces rasterized (from outside one of them is nearer), tested
    // against the depth so far with the book's strict less, nothing written.
    let probe = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.probe"),
            &["ch08/count.vert", "ch08/count.frag"],
        )
        .samples(setup.samples)
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::NONE)
        .blend(vec![Blend::NoColor])
        .depth_test_only(vk::CompareOp::LESS),
        pass.render_pass.raw,
        0,
    )?;
    let camera = query_camera();
    let light = Vec3::new(10.0, -30.0, 40.0);
    let material = |front: [f32; 3], label: &str| {
        let m = lit_material(
            &camera,
            light,
            [0.2, 0.8, 0.3, 30.0],
            front,
            [0.3, 0.3, 0.3],
        );
        uniform_buffer(ctx, &m, &format!("{name}.{label}.material"))
    };
    let materials = [
        material([0.9, 0.55, 0.15], "object")?,
        material([0.6, 0.6, 0.62], "occluder")?,
    ];
    let sets = lit.layout.allocate_sets(0, 2, &format!("{name}.set0"))?;
    let (object_set, occluder_set) = match sets.sets.as_slice() {
        [a, b] => (*a, *b),
        _ => {
            return Err(Error::Parameter(format!(
                "{name}: two descriptor sets expected"
            )))
        }
    };
    lit.layout.write_buffer(object_set, 0, 0, &materials[0])?;
    lit.layout.write_buffer(occluder_set, 0, 0, &materials[1])?;
    let mesh = query_object_mesh();
    let (lo, hi) = mesh.bounds();
    let local_box = Aabb::new(lo, hi);
    let object = MeshBuffers::new(ctx, &mesh, &format!("{name}.object"))?;
    let unit_box = MeshBuffers::new(
        ctx,
        &Mesh::cube(Vec3::ZERO, Vec3::ONE),
        &format!("{name}.box"),
    )?;
    let occluders = query_occluders()
        .iter()
        .enumerate()
        .map(|(i, (lo, hi))| {
            MeshBuffers::new(ctx, &Mesh::cube(*lo, *hi - *lo), &format!("{name}.wall{i}"))
        })
        .collect::<Result<Vec<_>>>()?;
    let cull = match setup.params.text("cull") {
        "none" => Cull::None,
        "boxes" => Cull::Boxes,
        _ => Cull::Chc,
    };
    let n = QUERY_GRID * QUERY_GRID;
    let slots = (0..setup.outputs.len().max(1))
        .map(|s| {
            Ok(SlotState {
                queries: OcclusionQueries::new(ctx, n as u32, &format!("{name}.slot{s}"))?,
                queried: vec![Queried::Nothing; n],
                ran: false,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Box::new(OcclusionQuery {
        pass,
        lit,
        object_set,
        occluder_set,
        _sets: sets,
        probe,
        object,
        unit_box,
        occluders,
        local_box,
        cull,
        precise,
        visible: vec![true; n],
        slots,
        last_slot: None,
        log: Vec::new(),
        aspect: setup.aspect(),
        _materials: materials,
    }))
}

impl OcclusionQuery {
    /// Folds the slot's last results into the newest visibility.
    fn take_results(&mut self, slot: usize) -> Result<()> {
        let s = &self.slots[slot];
        if !s.ran {
            return Ok(());
        }
        let samples = s.queries.samples()?;
        for (i, q) in s.queried.iter().enumerate() {
            if *q != Queried::Nothing {
                self.visible[i] = samples.get(i).copied().unwrap_or(1) > 0;
            }
        }
        Ok(())
    }
}

impl Technique for OcclusionQuery {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let slot = frame.slot;
        if slot >= self.slots.len() {
            return Err(Error::Parameter(format!(
                "occlusion-query: no queries for slot {slot}"
            )));
        }
        self.take_results(slot)?;
        let d = frame.ctx.device();
        let cmd = frame.cmd;
        let camera = query_camera();
        let vp = camera.projection_vulkan(self.aspect) * frame.view(&camera);
        let n = QUERY_GRID * QUERY_GRID;
        let models: Vec<Mat4> = (0..n).map(|i| query_object_model(i, frame.time)).collect();
        let boxes: Vec<Aabb> = models
            .iter()
            .map(|&m| world_box(&self.local_box, m))
            .collect();
        // Front to back by the distance of the box centre.
        let mut order: Vec<usize> = (0..n).collect();
        let dist: Vec<f32> = boxes
            .iter()
            .map(|b| b.center().distance(camera.eye))
            .collect();
        order.sort_by(|&a, &b| dist[a].total_cmp(&dist[b]));

        if self.cull != Cull::None {
            self.slots[slot].queries.reset(cmd);
        }
        self.pass.begin(frame, "shade")?;
        let push = |p: &Pipeline, model: Mat4| {
            p.push(
                cmd,
                &Transform {
                    mvp: vp * model,
                    mv: frame.view(&camera) * model,
                },
            )
        };
        // The occluders.
        self.lit.bind(cmd, &[self.occluder_set]);
        for o in &self.occluders {
            push(&self.lit, Mat4::IDENTITY)?;
            o.bind(d, cmd);
            o.draw(d, cmd);
        }
        let (mut drawn_count, mut box_queries) = (0u32, 0u32);
        let mut queried = vec![Queried::Nothing; n];
        let queries = &self.slots[slot].queries;
        let precise = self.precise;
        let draw_object = |i: usize, query: bool| -> Result<()> {
            self.lit.bind(cmd, &[self.object_set]);
            push(&self.lit, models[i])?;
            self.object.bind(d, cmd);
            if query {
                queries.begin(cmd, i as u32, precise)?;
            }
            self.object.draw(d, cmd);
            if query {
                queries.end(cmd, i as u32);
            }
            Ok(())
        };
        let probe_box = |i: usize| -> Result<()> {
            self.probe.bind(cmd, &[]);
            self.probe.push(cmd, &(vp * box_matrix(&boxes[i])))?;
            self.unit_box.bind(d, cmd);
            queries.begin(cmd, i as u32, precise)?;
            self.unit_box.draw(d, cmd);
            queries.end(cmd, i as u32);
            Ok(())
        };
        match self.cull {
            Cull::None => {
                for &i in &order {
                    draw_object(i, false)?;
                    drawn_count += 1;
                }
            }
            Cull::Boxes => {
                for &i in &order {
                    probe_box(i)?;
                    queried[i] = Queried::Box;
                    box_queries += 1;
                }
                for &i in &order {
                    if self.visible[i] {
                        draw_object(i, false)?;
                        drawn_count += 1;
                    }
                }
            }
            Cull::Chc => {
                for &i in &order {
                    if self.visible[i] || boxes[i].contains_point(camera.eye) {
                        draw_object(i, true)?;
                        queried[i] = Queried::Object;
                        drawn_count += 1;
                    } else {
                        probe_box(i)?;
                        queried[i] = Queried::Box;
                        box_queries += 1;
                    }
                }
            }
        }
        self.pass.end(frame);
        if self.cull != Cull::None {
            let q = &self.slots[slot].queries;
            frame.begin(Pass::new("query-results").buffer(q.buffer(), Access::TransferWrite))?;
            q.copy(cmd, n as u32);
            frame.end_pass();
        }
        let s = &mut self.slots[slot];
        s.queried = queried;
        s.ran = self.cull != Cull::None;
        self.last_slot = Some(slot);
        if self.log.len() < LOG_FRAMES {
            self.log
                .push([drawn_count, n as u32 - drawn_count, box_queries]);
        }
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }

    fn draws_per_frame(&self) -> Option<u64> {
        self.log.last().map(|f| u64::from(f[0]))
    }

    fn results(&self) -> Option<serde_json::Value> {
        let (samples, queried) = match self.last_slot.and_then(|s| self.slots.get(s)) {
            Some(s) if s.ran => (
                s.queries.samples().ok()?,
                s.queried
                    .iter()
                    .map(|q| match q {
                        Queried::Nothing => "none",
                        Queried::Box => "box",
                        Queried::Object => "object",
                    })
                    .collect::<Vec<_>>(),
            ),
            _ => (Vec::new(), Vec::new()),
        };
        let frames: Vec<serde_json::Value> = self
            .log
            .iter()
            .map(|f| serde_json::json!({"drawn": f[0], "culled": f[1], "box_queries": f[2]}))
            .collect();
        Some(serde_json::json!({
            "objects": QUERY_GRID * QUERY_GRID,
            "precise": self.precise,
            "frames": frames,
            "last_samples": samples.iter().take(QUERY_GRID * QUERY_GRID).collect::<Vec<_>>(),
            "last_queried": queried,
        }))
    }
}

const CULLS: [&str; 3] = ["chc", "boxes", "none"];

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "occlusion-query",
    section: "8.8",
    description: "64 tori behind three walls culled by occlusion queries of last frame's results (CHC-style, or boxes for all); drawn/culled per frame in the results",
    params: &[
        ParamSpec {
            name: "cull",
            kind: ParamKind::Choice(&CULLS),
            default: "chc",
            help: "chc: draw last frame's visible objects inside their queries, box-query the rest; boxes: query every box; none: draw everything",
        },
        ParamSpec {
            name: "precise",
            kind: ParamKind::Bool,
            default: "false",
            help: "exact sample counts (occlusionQueryPrecise) instead of any non-zero",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
