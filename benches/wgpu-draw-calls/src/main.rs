//! `wgpu-draw-calls`: ashlar's `draw-calls` technique (renderer/src/techniques/ch09/draw_calls.rs)
//! written against wgpu on its Vulkan backend, to compare the CPU cost of recording draws.
//!
//! N small boxes in a grid, each with its own place and colour, drawn four ways:
//! `push-constants` (per draw `set_immediates` + `draw_indexed`), `dynamic-offsets` (per draw
//! `set_bind_group` with a dynamic uniform offset + `draw_indexed`), `instanced` (one
//! `draw_indexed` of N instances reading a storage buffer) and `indirect` (one
//! `multi_draw_indexed_indirect` of N commands, `first_instance` = the object).
//!
//! Per frame it times the CPU recording (command encoder, render pass, the draws, the pass's end
//! and `CommandEncoder::finish`, where wgpu-core turns its recorded commands into Vulkan
//! commands) and the whole frame (recording, submit and the wait for the GPU).
use std::process::ExitCode;
use std::time::Instant;
use wgpu::util::DeviceExt;

/// Most objects (ashlar's `draw-calls` MAX_DRAWS).
const MAX_DRAWS: u32 = 100_000;
/// Bounds on the other arguments, so that a typo cannot mean a day-long run.
const MAX_FRAMES: u32 = 1_000_000;
const MAX_SIDE: u32 = 16_384;

const CLEAR: wgpu::Color = wgpu::Color {
    r: 0.08,
    g: 0.08,
    b: 0.1,
    a: 1.0,
};
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    PushConstants,
    DynamicOffsets,
    Instanced,
    Indirect,
}

impl Mode {
    const ALL: [Mode; 4] = [
        Mode::PushConstants,
        Mode::DynamicOffsets,
        Mode::Instanced,
        Mode::Indirect,
    ];

    fn name(self) -> &'static str {
        match self {
            Mode::PushConstants => "push-constants",
            Mode::DynamicOffsets => "dynamic-offsets",
            Mode::Instanced => "instanced",
            Mode::Indirect => "indirect",
        }
    }

    /// The vertex entry point: the GLSL's SOURCE specialization constant.
    fn vertex_entry(self) -> &'static str {
        match self {
            Mode::PushConstants => "vs_push",
            Mode::DynamicOffsets => "vs_dynamic",
            Mode::Instanced | Mode::Indirect => "vs_storage",
        }
    }
}

#[derive(Debug)]
struct Args {
    draws: u32,
    modes: Vec<Mode>,
    all: bool,
    width: u32,
    height: u32,
    frames: u32,
    warmup: u32,
    png: Option<String>,
    shade_id: bool,
}

const USAGE: &str = "usage: wgpu-draw-calls [--draws N] [--mode push-constants|dynamic-offsets|instanced|indirect|all] [--size WxH] [--frames F] [--warmup W] [--png PATH] [--shade lit|id]";

fn parse_args(argv: &[String]) -> Result<Args, String> {
    let mut a = Args {
        draws: 10_000,
        modes: Mode::ALL.to_vec(),
        all: true,
        width: 256,
        height: 256,
        frames: 60,
        warmup: 5,
        png: None,
        shade_id: false,
    };
    let mut i = 0;
    while i < argv.len() {
        let arg = argv[i].as_str();
        if arg == "-h" || arg == "--help" {
            return Err(String::new());
        }
        // `--key value` or `--key=value`.
        let (key, inline) = match arg.split_once('=') {
            Some((k, v)) if k.starts_with("--") => (k, Some(v.to_string())),
            _ => (arg, None),
        };
        let known = [
            "--draws", "--mode", "--size", "--frames", "--warmup", "--png", "--shade",
        ];
        if !known.contains(&key) {
            return Err(format!("unknown argument '{arg}'"));
        }
        let value = match inline {
            Some(v) => v,
            None => {
                i += 1;
                argv.get(i)
                    .cloned()
                    .ok_or_else(|| format!("{key} needs a value"))?
            }
        };
        let int = |lo: u32, hi: u32| -> Result<u32, String> {
            match value.parse::<u32>() {
                Ok(n) if (lo..=hi).contains(&n) => Ok(n),
                _ => Err(format!(
                    "{key}: '{value}' is not a whole number in {lo}..={hi}"
                )),
            }
        };
        match key {
            "--draws" => a.draws = int(1, MAX_DRAWS)?,
            "--frames" => a.frames = int(1, MAX_FRAMES)?,
            "--warmup" => a.warmup = int(0, MAX_FRAMES)?,
            "--mode" => {
                if value == "all" {
                    a.modes = Mode::ALL.to_vec();
                    a.all = true;
                } else {
                    let m = Mode::ALL
                        .into_iter()
                        .find(|m| m.name() == value)
                        .ok_or_else(|| {
                            format!(
                                "--mode: unknown mode '{value}'; valid: push-constants, dynamic-offsets, instanced, indirect, all"
                            )
                        })?;
                    a.modes = vec![m];
                    a.all = false;
                }
            }
            "--size" => {
                let bad = || format!("--size: '{value}' is not WIDTHxHEIGHT (1..={MAX_SIDE} each)");
                let (w, h) = value.split_once(['x', 'X']).ok_or_else(bad)?;
                let side = |s: &str| s.parse::<u32>().ok().filter(|n| (1..=MAX_SIDE).contains(n));
                a.width = side(w).ok_or_else(bad)?;
                a.height = side(h).ok_or_else(bad)?;
            }
            "--png" => {
                if value.is_empty() {
                    return Err("--png needs a path".into());
                }
                a.png = Some(value);
            }
            "--shade" => {
                a.shade_id = match value.as_str() {
                    "lit" => false,
                    "id" => true,
                    _ => return Err(format!("--shade: '{value}' is not lit or id")),
                }
            }
            _ => unreachable!(),
        }
        i += 1;
    }
    Ok(a)
}

/// One object as the shaders read it (immediate data, uniform and storage buffer alike).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct Object {
    /// Centre (x right, y up, -1..1 across the view) and the unit box's scale in x and y.
    place: [f32; 4],
    color: [f32; 4],
}

/// ashlar's `color::hsv_degrees_to_rgb` (the hexcone), for finite hues and s, v in 0..1.
fn hsv_degrees_to_rgb(h: f32, s: f32, v: f32) -> [f32; 3] {
    let h6 = h.rem_euclid(360.0) / 60.0;
    let i = h6.floor();
    let f = h6 - i;
    let p = v * (1.0 - s);
    let q = v * (1.0 - s * f);
    let t = v * (1.0 - s * (1.0 - f));
    match i as u32 {
        1 => [q, v, p],
        2 => [p, v, t],
        3 => [p, q, v],
        4 => [t, p, v],
        5 => [v, p, q],
        _ => [v, t, p],
    }
}

/// ashlar's `draw_calls::layout`: the grid of `n` objects on a `width`×`height` target, columns
/// and rows chosen so the cells are square in pixels, filled row by row from the top left; each
/// box (a tilted unit cube, ±0.866 across after the tilt) fills 80 % of its cell.
fn layout(n: u32, width: u32, height: u32) -> Vec<Object> {
    let n = n.max(1);
    let aspect = width.max(1) as f64 / height.max(1) as f64;
    let cols = ((n as f64 * aspect).sqrt().ceil() as u32).clamp(1, n);
    let rows = n.div_ceil(cols);
    let (cw, ch) = (2.0 / cols as f32, 2.0 / rows as f32);
    let side = (width as f32 / cols as f32).min(height as f32 / rows as f32);
    let (sx, sy) = (
        0.8 * side / 1.732 * 2.0 / width.max(1) as f32,
        0.8 * side / 1.732 * 2.0 / height.max(1) as f32,
    );
    (0..n)
        .map(|i| {
            let (c, r) = (i % cols, i / cols);
            let rgb = hsv_degrees_to_rgb(i as f32 * 137.508, 0.65, 0.95);
            Object {
                place: [
                    -1.0 + (c as f32 + 0.5) * cw,
                    1.0 - (r as f32 + 0.5) * ch,
                    sx,
                    sy,
                ],
                color: [rgb[0], rgb[1], rgb[2], 1.0],
            }
        })
        .collect()
}

/// ashlar's `mesh::Vertex` (56 bytes): the shader reads position (location 0, offset 0) and
/// normal (location 2, offset 20); the rest keeps the stride the same.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    pos: [f32; 3],
    tex: [f32; 2],
    normal: [f32; 3],
    tangent: [f32; 3],
    binormal: [f32; 3],
}

const VERTEX_STRIDE: u64 = 56;
const _: () = assert!(std::mem::size_of::<Vertex>() == VERTEX_STRIDE as usize);

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// ashlar's `Mesh::cube(Vec3::splat(-0.5), Vec3::ONE)`: 24 vertices, 36 indices, each face's
/// corners counter-clockwise seen from outside.
fn unit_cube() -> (Vec<Vertex>, Vec<u32>) {
    const X: [f32; 3] = [1.0, 0.0, 0.0];
    const NX: [f32; 3] = [-1.0, 0.0, 0.0];
    const Y: [f32; 3] = [0.0, 1.0, 0.0];
    const NY: [f32; 3] = [0.0, -1.0, 0.0];
    const Z: [f32; 3] = [0.0, 0.0, 1.0];
    const NZ: [f32; 3] = [0.0, 0.0, -1.0];
    let faces = [(X, Y), (NX, NY), (Y, NX), (NY, X), (Z, X), (NZ, NX)];
    let (origin, size) = ([-0.5f32; 3], [1.0f32; 3]);
    let mut vertices = Vec::with_capacity(24);
    let mut indices = Vec::with_capacity(36);
    for (n, t) in faces {
        let b = cross(n, t);
        let base = vertices.len() as u32;
        let centre: [f32; 3] = std::array::from_fn(|k| 0.5 + 0.5 * n[k]);
        for (s, r) in [(0.0f32, 0.0f32), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            let unit: [f32; 3] =
                std::array::from_fn(|k| centre[k] + (s - 0.5) * t[k] + (r - 0.5) * b[k]);
            vertices.push(Vertex {
                pos: std::array::from_fn(|k| origin[k] + unit[k] * size[k]),
                tex: [s, r],
                normal: n,
                tangent: t,
                binormal: b,
            });
        }
        indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    (vertices, indices)
}

fn align_up(x: u64, align: u64) -> u64 {
    let align = align.max(1);
    x.div_ceil(align) * align
}

/// Median and 95th percentile, picked as ashlar's `bench::Summary` picks them.
fn summary(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0);
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
    (at(0.5), at(0.95))
}

fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    limits: wgpu::Limits,
    indirect_validation: bool,
}

fn open_gpu() -> Result<Gpu, String> {
    // wgpu's release defaults (VALIDATION_INDIRECT_CALL on), overridable by WGPU_* variables
    // such as WGPU_VALIDATION_INDIRECT_CALL=0.
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
    desc.backends = wgpu::Backends::VULKAN;
    let indirect_validation = desc
        .flags
        .contains(wgpu::InstanceFlags::VALIDATION_INDIRECT_CALL);
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .map_err(|e| format!("no Vulkan adapter: {e}"))?;
    let info = adapter.get_info();
    let needed = wgpu::Features::IMMEDIATES | wgpu::Features::INDIRECT_FIRST_INSTANCE;
    let missing = needed - adapter.features();
    if !missing.is_empty() {
        return Err(format!("the adapter '{}' lacks {missing:?}", info.name));
    }
    // The adapter's own limits: its minUniformBufferOffsetAlignment (ashlar's stride) rather
    // than WebGPU's default 256, and its push-constant size.
    let limits = adapter.limits();
    if limits.max_immediate_size < std::mem::size_of::<Object>() as u32 {
        return Err(format!(
            "the adapter '{}' allows {} bytes of immediate data, fewer than 32",
            info.name, limits.max_immediate_size
        ));
    }
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("wgpu-draw-calls"),
        required_features: needed,
        required_limits: limits.clone(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
        ..Default::default()
    }))
    .map_err(|e| format!("request_device: {e}"))?;
    Ok(Gpu {
        device,
        queue,
        info,
        limits,
        indirect_validation,
    })
}

/// One mode's resources: the same buffers as ashlar's (only the mode's own buffer holds all the
/// objects; the others hold one, so that every binding of the shared layout is valid).
struct Scene {
    mode: Mode,
    objects: Vec<Object>,
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    stride: u32,
    indirect: Option<wgpu::Buffer>,
    color_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    color: wgpu::Texture,
}

struct Shared {
    module: wgpu::ShaderModule,
    bind_group_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    color: wgpu::Texture,
    depth: wgpu::Texture,
}

fn shared(gpu: &Gpu, width: u32, height: u32) -> Shared {
    let d = &gpu.device;
    let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("draw-calls"),
        source: wgpu::ShaderSource::Wgsl(include_str!("draw_calls.wgsl").into()),
    });
    let object_size = wgpu::BufferSize::new(std::mem::size_of::<Object>() as u64);
    // ashlar's set 0: binding 0 a UNIFORM_BUFFER_DYNAMIC of one object, binding 1 the storage
    // buffer of objects; and 32 bytes of push constants, for every mode.
    let bind_group_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("draw-calls.set0"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: object_size,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: object_size,
                },
                count: None,
            },
        ],
    });
    let pipeline_layout = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("draw-calls"),
        bind_group_layouts: &[Some(&bind_group_layout)],
        immediate_size: std::mem::size_of::<Object>() as u32,
    });
    let extent = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let color = d.create_texture(&wgpu::TextureDescriptor {
        label: Some("draw-calls.color"),
        size: extent,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOR_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
        texture_binding_view_dimension: None,
    });
    let depth = d.create_texture(&wgpu::TextureDescriptor {
        label: Some("draw-calls.depth"),
        size: extent,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: DEPTH_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
        texture_binding_view_dimension: None,
    });
    Shared {
        module,
        bind_group_layout,
        pipeline_layout,
        color,
        depth,
    }
}

fn scene(gpu: &Gpu, sh: &Shared, mode: Mode, args: &Args) -> Scene {
    let d = &gpu.device;
    let n = args.draws;
    let objects = layout(n, args.width, args.height);
    let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(mode.name()),
        layout: Some(&sh.pipeline_layout),
        vertex: wgpu::VertexState {
            module: &sh.module,
            entry_point: Some(mode.vertex_entry()),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: VERTEX_STRIDE,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &[
                    wgpu::VertexAttribute {
                        format: wgpu::VertexFormat::Float32x3,
                        offset: 0,
                        shader_location: 0,
                    },
                    wgpu::VertexAttribute {
                        format: wgpu::VertexFormat::Float32x3,
                        offset: 20,
                        shader_location: 2,
                    },
                ],
            })],
        },
        // ashlar's GraphicsPipelineDesc: triangle list, counter-clockwise front faces, back
        // faces culled (wgpu's Ccw is in its y-up clip space, so the same faces are front).
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            strip_index_format: None,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: Some(wgpu::Face::Back),
            unclipped_depth: false,
            polygon_mode: wgpu::PolygonMode::Fill,
            conservative: false,
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &sh.module,
            entry_point: Some(if args.shade_id { "fs_id" } else { "fs_lit" }),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let (cube_vertices, cube_indices) = unit_cube();
    let vertices = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("draw-calls.vertices"),
        contents: bytemuck::cast_slice(&cube_vertices),
        usage: wgpu::BufferUsages::VERTEX,
    });
    let indices = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("draw-calls.indices"),
        contents: bytemuck::cast_slice(&cube_indices),
        usage: wgpu::BufferUsages::INDEX,
    });
    let object_size = std::mem::size_of::<Object>() as u64;
    // Dynamic offsets must be multiples of min_uniform_buffer_offset_alignment.
    let stride = align_up(
        object_size,
        u64::from(gpu.limits.min_uniform_buffer_offset_alignment),
    );
    let count = |m: Mode| if m == mode { n as usize } else { 1 };
    let mut uniform_bytes = vec![0u8; stride as usize * count(Mode::DynamicOffsets)];
    for (i, o) in objects.iter().take(count(Mode::DynamicOffsets)).enumerate() {
        let at = i * stride as usize;
        uniform_bytes[at..at + object_size as usize].copy_from_slice(bytemuck::bytes_of(o));
    }
    let uniforms = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("draw-calls.objects.uniform"),
        contents: &uniform_bytes,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let storage_objects = if matches!(mode, Mode::Instanced | Mode::Indirect) {
        &objects[..]
    } else {
        &objects[..1]
    };
    let storage = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("draw-calls.objects.storage"),
        contents: bytemuck::cast_slice(storage_objects),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let bind_group = d.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("draw-calls.set0"),
        layout: &sh.bind_group_layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &uniforms,
                    offset: 0,
                    size: wgpu::BufferSize::new(object_size),
                }),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: storage.as_entire_binding(),
            },
        ],
    });
    let index_count = cube_indices.len() as u32;
    let indirect = (mode == Mode::Indirect).then(|| {
        let mut bytes = Vec::with_capacity(n as usize * 20);
        for i in 0..n {
            let cmd = wgpu::util::DrawIndexedIndirectArgs {
                index_count,
                instance_count: 1,
                first_index: 0,
                base_vertex: 0,
                first_instance: i,
            };
            bytes.extend_from_slice(cmd.as_bytes());
        }
        d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("draw-calls.commands"),
            contents: &bytes,
            usage: wgpu::BufferUsages::INDIRECT,
        })
    });
    Scene {
        mode,
        objects,
        pipeline,
        bind_group,
        vertices,
        indices,
        index_count,
        stride: u32::try_from(stride).expect("uniform alignment fits u32"),
        indirect,
        color_view: sh.color.create_view(&Default::default()),
        depth_view: sh.depth.create_view(&Default::default()),
        color: sh.color.clone(),
    }
}

/// Records one frame: what ashlar's `DrawCalls::record` records.
fn record(gpu: &Gpu, s: &Scene) -> wgpu::CommandBuffer {
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("draw-calls"),
        });
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("draws"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &s.color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(CLEAR),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &s.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&s.pipeline);
        pass.set_vertex_buffer(0, s.vertices.slice(..));
        pass.set_index_buffer(s.indices.slice(..), wgpu::IndexFormat::Uint32);
        let n = s.objects.len() as u32;
        let idx = 0..s.index_count;
        if s.mode != Mode::PushConstants {
            // As ashlar: the layout declares the push-constant block for every mode.
            pass.set_immediates(0, bytemuck::bytes_of(&s.objects[0]));
        }
        match s.mode {
            Mode::PushConstants => {
                pass.set_bind_group(0, &s.bind_group, &[0]);
                for o in &s.objects {
                    pass.set_immediates(0, bytemuck::bytes_of(o));
                    pass.draw_indexed(idx.clone(), 0, 0..1);
                }
            }
            Mode::DynamicOffsets => {
                for i in 0..n {
                    pass.set_bind_group(0, &s.bind_group, &[i * s.stride]);
                    pass.draw_indexed(idx.clone(), 0, 0..1);
                }
            }
            Mode::Instanced => {
                pass.set_bind_group(0, &s.bind_group, &[0]);
                pass.draw_indexed(idx, 0, 0..n);
            }
            Mode::Indirect => {
                pass.set_bind_group(0, &s.bind_group, &[0]);
                let buf = s.indirect.as_ref().expect("indirect mode has its commands");
                pass.multi_draw_indexed_indirect(buf, 0, n);
            }
        }
    }
    encoder.finish()
}

fn wait(gpu: &Gpu) -> Result<(), String> {
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map(|_| ())
        .map_err(|e| format!("poll: {e}"))
}

/// Copies the colour target to the host and writes it as an 8-bit sRGB PNG.
fn write_png(gpu: &Gpu, s: &Scene, width: u32, height: u32, path: &str) -> Result<(), String> {
    let row = width * 4;
    let padded = align_up(
        u64::from(row),
        u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT),
    ) as u32;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("draw-calls.readback"),
        size: u64::from(padded) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &s.color,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    wait(gpu)?;
    rx.recv()
        .map_err(|e| format!("map: {e}"))?
        .map_err(|e| format!("map: {e}"))?;
    let mut pixels = Vec::with_capacity((row * height) as usize);
    {
        let view = buffer
            .get_mapped_range(..)
            .map_err(|e| format!("map: {e:?}"))?;
        for y in 0..height as usize {
            let at = y * padded as usize;
            pixels.extend_from_slice(&view[at..at + row as usize]);
        }
    }
    buffer.unmap();
    image::save_buffer(
        path,
        &pixels,
        width,
        height,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| format!("{path}: {e}"))
}

/// `path` for a single mode; `stem-MODE.ext` for each mode of `--mode all`.
fn png_path(path: &str, mode: Mode, all: bool) -> String {
    if !all {
        return path.to_string();
    }
    let p = std::path::Path::new(path);
    let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("frame");
    let ext = p.extension().and_then(|s| s.to_str()).unwrap_or("png");
    let name = format!("{stem}-{}.{ext}", mode.name());
    p.with_file_name(name).to_string_lossy().into_owned()
}

struct Report {
    mode: Mode,
    record_ms: (f64, f64),
    us_per_draw: f64,
    frame_ms: f64,
}

fn run(args: &Args) -> Result<(), String> {
    let gpu = open_gpu()?;
    let sh = shared(&gpu, args.width, args.height);
    let driver = if gpu.info.driver_info.is_empty() {
        gpu.info.driver.clone()
    } else {
        format!("{} {}", gpu.info.driver, gpu.info.driver_info)
    };
    eprintln!(
        "wgpu-draw-calls: {} ({:?}), driver {driver}; {} draws, {}x{}, {} frames after {} warm-up; indirect validation {}",
        gpu.info.name,
        gpu.info.backend,
        args.draws,
        args.width,
        args.height,
        args.frames,
        args.warmup,
        if gpu.indirect_validation { "on" } else { "off" },
    );
    let mut reports = Vec::new();
    for &mode in &args.modes {
        let s = scene(&gpu, &sh, mode, args);
        // A validation error goes to wgpu's default uncaptured-error handler, which panics.
        let mut record_ms = Vec::with_capacity(args.frames as usize);
        let mut frame_ms = Vec::with_capacity(args.frames as usize);
        for f in 0..args.warmup + args.frames {
            let t0 = Instant::now();
            let cmd = record(&gpu, &s);
            let t1 = Instant::now();
            gpu.queue.submit([cmd]);
            wait(&gpu)?;
            let t2 = Instant::now();
            if f >= args.warmup {
                record_ms.push((t1 - t0).as_secs_f64() * 1e3);
                frame_ms.push((t2 - t0).as_secs_f64() * 1e3);
            }
        }
        if let Some(path) = &args.png {
            let path = png_path(path, mode, args.all);
            write_png(&gpu, &s, args.width, args.height, &path)?;
            eprintln!("wrote {path}");
        }
        let rec = summary(&record_ms);
        let (frame, _) = summary(&frame_ms);
        let r = Report {
            mode,
            record_ms: rec,
            us_per_draw: rec.0 * 1e3 / f64::from(args.draws),
            frame_ms: frame,
        };
        println!(
            "json: {{\"mode\":{},\"draws\":{},\"width\":{},\"height\":{},\"frames\":{},\"record_ms_median\":{:.6},\"record_ms_p95\":{:.6},\"record_us_per_draw\":{:.6},\"frame_ms_median\":{:.6},\"adapter\":{},\"driver\":{},\"wgpu\":\"31\",\"indirect_validation\":{}}}",
            json_string(mode.name()),
            args.draws,
            args.width,
            args.height,
            args.frames,
            r.record_ms.0,
            r.record_ms.1,
            r.us_per_draw,
            r.frame_ms,
            json_string(&gpu.info.name),
            json_string(&driver),
            gpu.indirect_validation,
        );
        reports.push(r);
    }
    println!();
    println!(
        "{:<16} {:>7} {:>14} {:>11} {:>11} {:>15}",
        "mode", "draws", "record ms med", "record p95", "µs/draw", "frame ms med"
    );
    for r in &reports {
        println!(
            "{:<16} {:>7} {:>14.3} {:>11.3} {:>11.4} {:>15.3}",
            r.mode.name(),
            args.draws,
            r.record_ms.0,
            r.record_ms.1,
            r.us_per_draw,
            r.frame_ms
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = match parse_args(&argv) {
        Ok(a) => a,
        Err(e) if e.is_empty() => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("wgpu-draw-calls: {e}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("wgpu-draw-calls: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cube_has_ashlars_shape() {
        let (v, i) = unit_cube();
        assert_eq!((v.len(), i.len()), (24, 36));
        // First face (+x): centre (1, 0.5, 0.5) - 0.5 → x = 0.5; tangent y, binormal z.
        assert_eq!(v[0].pos, [0.5, -0.5, -0.5]);
        assert_eq!(v[2].pos, [0.5, 0.5, 0.5]);
        assert_eq!(v[0].binormal, [0.0, 0.0, 1.0]);
    }

    #[test]
    fn args() {
        let s = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let a = parse_args(&s(&[
            "--draws",
            "100",
            "--mode=indirect",
            "--size",
            "64x32",
        ]))
        .unwrap();
        assert_eq!(
            (a.draws, a.modes.clone(), a.width, a.height),
            (100, vec![Mode::Indirect], 64, 32)
        );
        assert!(parse_args(&s(&["--draws", "0"])).is_err());
        assert!(parse_args(&s(&["--mode", "immediate"])).is_err());
        assert!(parse_args(&s(&["--size", "64"])).is_err());
        assert!(parse_args(&s(&["--frames"])).is_err());
        assert!(parse_args(&s(&["--bogus"])).is_err());
        assert_eq!(
            png_path("/tmp/a.png", Mode::Instanced, true),
            "/tmp/a-instanced.png"
        );
    }
}
