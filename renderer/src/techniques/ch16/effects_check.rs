//! `effects-check` (16.2, 16.4, 16.5, 16.7, 16.8, 16.11): the GLSL functions the chapter-16
//! techniques shade with (ch16/perez.glsl, bump.glsl, refraction.glsl, parallax.glsl, fog.glsl,
//! tonemap.glsl), run by a compute shader on host-chosen inputs and checked against their f64
//! twins in `renderer::effects`: the Perez sky at sample directions, the tangent-space light
//! and view vectors of bump mapping, refraction directions against Snell's law, the five
//! parallax methods against the CPU methods (POM and cone step also against a fine CPU ray
//! march), the fog distance (16.1) and the tone curves.
//!
//! The Vulkan code: one compute pipeline per function (a specialization constant), storage
//! buffers in and out, the height field and its cone map as R32_SFLOAT textures read with
//! texelFetch (uploads assumed shader-readable, then a derived fragment → compute seam), and a
//! copy back to the host.
use crate::effects::{bump, fog, parallax, refraction, sky, tonemap};
use crate::error::Result;
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::{
    assume_uploaded, dispatch, groups, storage, upload, HostCopy,
};
use crate::techniques::kit::nearest_sampler;
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Buffer, Pass, Pipeline, Sampler};
use glam::{DVec2, DVec3, Vec4};

pub const FUNCTIONS: [&str; 6] = [
    "perez",
    "tangent",
    "refraction",
    "parallax",
    "fog",
    "tonemap",
];
/// Inputs and outputs (vec4) per case of ch16/effects-check.comp.
const IN: usize = 8;
const OUT: usize = 4;
/// The height field of the parallax cases and of the `parallax` technique.
pub const RELIEF: (u32, u32) = (64, 3);

struct EffectsCheck {
    function: usize,
    pipeline: Pipeline,
    sets: DescriptorSets,
    inputs: Buffer,
    outputs: Buffer,
    host: HostCopy,
    cases: Vec<[Vec4; IN]>,
    relief: parallax::HeightField,
    cones: parallax::HeightField,
    textures: [Texture; 2],
    _sampler: Sampler,
    uploaded: bool,
}

/// A deterministic generator of the cases.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            if let Some(u) = (v.length() > 0.1).then(|| v.normalize()) {
                return u;
            }
        }
    }
}

fn v4(v: DVec3, w: f64) -> Vec4 {
    Vec4::new(v.x as f32, v.y as f32, v.z as f32, w as f32)
}
fn d3(v: Vec4) -> DVec3 {
    DVec3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

fn make_cases(function: usize, n: usize) -> Vec<[Vec4; IN]> {
    let mut r = Lcg(0xEFFEC7 + function as u64);
    (0..n)
        .map(|k| {
            let mut c = [Vec4::ZERO; IN];
            match function {
                0 => {
                    let mut view = r.unit();
                    view.z = view.z.abs();
                    let hour = r.range(6.5, 17.5);
                    c[0] = v4(view, 0.0);
                    c[1] = v4(sky::sun_direction(hour, 45.0, 172.0), r.range(2.0, 8.0));
                }
                1 => {
                    let f = bump::gram_schmidt(r.unit(), r.unit(), r.unit());
                    let p = DVec3::new(r.range(-2.0, 2.0), r.range(-2.0, 2.0), r.range(-8.0, -3.0));
                    c[0] = v4(p, 0.0);
                    c[1] = v4(
                        DVec3::new(r.range(-5.0, 5.0), r.range(2.0, 6.0), r.range(-2.0, 2.0)),
                        0.0,
                    );
                    c[2] = v4(DVec3::ZERO, 0.0);
                    c[3] = v4(f.t, 0.0);
                    c[4] = v4(f.b, 0.0);
                    c[5] = v4(f.n, 0.0);
                    let mut m = r.unit();
                    m.z = m.z.abs() + 0.3;
                    c[6] = v4(bump::encode_normal(m.normalize()), r.range(4.0, 60.0));
                    c[7] = v4(DVec3::new(r.next(), r.next(), r.next()), 0.0);
                }
                2 => {
                    let n = r.unit();
                    let mut i = r.unit();
                    if i.dot(n) > 0.0 {
                        i = -i;
                    }
                    c[0] = v4(i, 0.0);
                    c[1] = v4(n, 0.0);
                    // The book's three indices, or into and out of water and glass.
                    let eta = match k % 3 {
                        0 => DVec3::from(refraction::CHROMATIC_ETA),
                        1 => DVec3::new(1.0 / 1.33, 1.0 / 1.5, 1.0 / 2.42),
                        _ => DVec3::new(1.33, 1.5, 1.1),
                    };
                    c[2] = v4(eta, 0.0);
                }
                3 => {
                    let a = r.range(0.0, std::f64::consts::TAU);
                    let tilt = r.range(0.1, 1.6);
                    let v = DVec3::new(tilt * a.cos(), tilt * a.sin(), 1.0).normalize();
                    c[0] = Vec4::new(r.next() as f32, r.next() as f32, 0.0, 0.0);
                    c[1] = v4(v, 0.0);
                    let steps = [10.0, 16.0, 32.0][k % 3];
                    c[2] = Vec4::new(
                        r.range(0.02, 0.1) as f32,
                        r.range(-0.02, 0.0) as f32,
                        steps,
                        (k % 5) as f32,
                    );
                }
                4 => {
                    let a =
                        DVec3::new(r.range(-3.0, 3.0), r.range(-3.0, 3.0), r.range(-20.0, -0.5));
                    c[0] = v4(a, 0.0);
                    // A scene depth behind A: between A's own depth and the far plane.
                    let (near, far) = (0.1, 100.0);
                    let bz = r.range(a.z - 20.0, a.z).max(-far + 1.0);
                    let d = (far / (near - far) * bz + near * far / (near - far)) / -bz;
                    c[1] = Vec4::new(
                        d as f32,
                        near as f32,
                        far as f32,
                        r.range(0.005, 0.15) as f32,
                    );
                }
                _ => {
                    c[0] = Vec4::new(
                        r.range(0.0, 20.0) as f32,
                        r.range(0.2, 3.0) as f32,
                        (k % 4) as f32,
                        0.0,
                    );
                }
            }
            c
        })
        .collect()
}

/// An R32_SFLOAT texture of a height field (or cone map), read with texelFetch.
pub fn field_texture(
    ctx: &crate::vk::Context,
    f: &parallax::HeightField,
    name: &str,
) -> Result<Texture> {
    Texture::from_texels(
        ctx,
        crate::vk::ImageDesc::new_2d(
            f.w,
            f.h,
            ash::vk::Format::R32_SFLOAT,
            ash::vk::ImageUsageFlags::SAMPLED,
        ),
        bytemuck::cast_slice(&f.data),
        name,
    )
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let ctx = setup.ctx;
    let name = "effects-check";
    let function = FUNCTIONS
        .iter()
        .position(|f| *f == setup.params.text("function"))
        .unwrap_or(0);
    let n = setup.params.int("cases") as usize;
    let cases = make_cases(function, n);
    let pipeline = Pipeline::compute_specialized(
        ctx,
        name,
        "ch16/effects-check.comp",
        &[(0, function as u32)],
    )?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    let flat: Vec<Vec4> = cases.iter().flatten().copied().collect();
    let inputs = upload(ctx, &format!("{name}.inputs"), &flat)?;
    let out_bytes = (n * OUT * 16) as u64;
    let outputs = storage(ctx, &format!("{name}.outputs"), out_bytes)?;
    let relief = parallax::HeightField::bumps(RELIEF.0, RELIEF.1);
    let cones = parallax::cone_map(&relief);
    let textures = [
        field_texture(ctx, &relief, &format!("{name}.heights"))?,
        field_texture(ctx, &cones, &format!("{name}.cones"))?,
    ];
    let sampler = nearest_sampler(ctx, name)?;
    let ds = sets.first()?;
    pipeline.layout.write_buffer(ds, 0, 0, &inputs)?;
    pipeline.layout.write_buffer(ds, 0, 1, &outputs)?;
    for (k, t) in textures.iter().enumerate() {
        pipeline.layout.write_image(
            ds,
            0,
            2 + k as u32,
            t.image.view(),
            Some(&sampler),
            ash::vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
    }
    Ok(Box::new(EffectsCheck {
        function,
        host: HostCopy::new(ctx, &format!("{name}.outputs"), out_bytes)?,
        pipeline,
        sets,
        inputs,
        outputs,
        cases,
        relief,
        cones,
        textures,
        _sampler: sampler,
        uploaded: false,
    }))
}

/// The CPU twin of one case: the same outputs, f64.
fn reference(
    function: usize,
    c: &[Vec4; IN],
    relief: &parallax::HeightField,
    cones: &parallax::HeightField,
) -> [DVec3; OUT] {
    let mut o = [DVec3::ZERO; OUT];
    match function {
        0 => {
            let t = f64::from(c[1].w);
            let (view, sun) = (d3(c[0]).normalize(), d3(c[1]).normalize());
            o[0] = sky::sky_rgb(t, view, sun);
            o[1] = DVec3::from(sky::sky_yxy(t, view, sun));
        }
        1 => {
            let f = bump::Frame {
                t: d3(c[3]),
                b: d3(c[4]),
                n: d3(c[5]),
            };
            let (l, v) = bump::tangent_light_view(d3(c[0]), d3(c[1]), d3(c[2]), &f);
            o[0] = l;
            o[1] = v;
            o[2] = bump::shade(d3(c[6]), d3(c[7]), l, v, f64::from(c[6].w));
        }
        2 => {
            let (i, n) = (d3(c[0]).normalize(), d3(c[1]).normalize());
            let eta = d3(c[2]);
            // Snell's law by angles: independent of refract's algebra (zero on TIR, as GLSL).
            for k in 0..3 {
                o[k] = refraction::snell(i, n, eta[k]).unwrap_or(DVec3::ZERO);
            }
            o[3] = refraction::reflect(i, n);
        }
        3 => {
            let tex = DVec2::new(f64::from(c[0].x), f64::from(c[0].y));
            let v = d3(c[1]);
            let (scale, bias, steps) = (f64::from(c[2].x), f64::from(c[2].y), c[2].z as u32);
            let hit = match c[2].w as u32 {
                0 => parallax::parallax(relief, tex, v, scale, bias),
                1 => parallax::offset_limited(relief, tex, v, scale, bias),
                2 => parallax::steep(relief, tex, v, scale, steps),
                3 => parallax::pom(relief, tex, v, scale, steps),
                _ => parallax::cone_step(relief, cones, tex, v, scale, steps),
            };
            o[0] = DVec3::new(hit.uv.x, hit.uv.y, hit.height);
        }
        4 => {
            let a = d3(c[0]);
            let z = fog::eye_z(f64::from(c[1].x), f64::from(c[1].y), f64::from(c[1].z));
            let dist = fog::fog_distance(a, z);
            let k = f64::from(c[1].w);
            o[0] = DVec3::new(z, dist, fog::alpha(fog::Law::Linear, dist, k));
            o[1] = DVec3::splat(fog::alpha(fog::Law::Exp, dist, k));
        }
        _ => {
            let op = match c[0].z as u32 {
                0 => tonemap::Operator::Reinhard,
                1 => tonemap::Operator::Exp,
                2 => tonemap::Operator::Filmic,
                _ => tonemap::Operator::Aces,
            };
            o[0] = DVec3::splat(tonemap::tonemap(op, f64::from(c[0].x), f64::from(c[0].y)));
        }
    }
    o
}

/// The worst error of a case (absolute, or relative to the value's size for the sky's Yxy and
/// the fog's eye z and distance) and the bound a float evaluation must stay within.
fn case_error(function: usize, got: &[Vec4], want: &[DVec3; OUT], c: &[Vec4; IN]) -> (f64, f64) {
    let g = |k: usize| d3(got[k]);
    match function {
        0 => {
            let rgb = (g(0) - want[0]).abs().max_element();
            let yxy =
                ((g(1) - want[1]).abs() / want[1].abs().max(DVec3::splat(1e-3))).max_element();
            (rgb.max(yxy), 1e-3)
        }
        1 => (
            (0..3)
                .map(|k| (g(k) - want[k]).abs().max_element())
                .fold(0.0, f64::max),
            1e-4,
        ),
        2 => {
            let e = (0..4)
                .map(|k| (g(k) - want[k]).abs().max_element())
                .fold(0.0, f64::max);
            let f = refraction::fresnel_book(-d3(c[0]).normalize(), d3(c[1]).normalize());
            (e.max((f64::from(got[3].w) - f).abs()), 1e-5)
        }
        3 => ((g(0) - want[0]).abs().max_element(), 1e-3),
        4 => {
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1.0);
            let e = rel(f64::from(got[0].x), want[0].x)
                .max(rel(f64::from(got[0].y), want[0].y))
                .max((f64::from(got[0].z) - want[0].z).abs())
                .max((f64::from(got[0].w) - want[1].x).abs());
            (e, 1e-3)
        }
        _ => ((f64::from(got[0].x) - want[0].x).abs(), 1e-5),
    }
}

impl Kernel for EffectsCheck {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        if !self.uploaded {
            for t in &self.textures {
                frame
                    .tracker()
                    .assume_image(&t.image, Access::FragmentShaderRead);
            }
        }
        assume_uploaded(frame, &[&self.inputs], &mut self.uploaded);
        let n = self.cases.len() as u64;
        let g = groups(frame.ctx, "effects-check", n, 64, 0)?;
        frame.begin(
            Pass::new("effects-check")
                .buffer(&self.inputs, Access::ComputeShaderRead)
                .buffer(&self.outputs, Access::ComputeShaderWrite)
                .image(&self.textures[0].image, Access::ComputeShaderRead)
                .image(&self.textures[1].image, Access::ComputeShaderRead),
        )?;
        dispatch(
            frame,
            &self.pipeline,
            &self.sets.sets,
            &(n as u32),
            [g, 1, 1],
        )?;
        frame.end_pass();
        self.host.record(frame, &self.outputs, n * OUT as u64 * 16)
    }

    fn work(&self) -> Work {
        Work {
            flops: 0.0,
            bytes: (self.cases.len() * (IN + OUT) * 16) as f64,
        }
    }

    fn check(&mut self) -> Result<Check> {
        let got: Vec<Vec4> = self.host.read(self.cases.len() * OUT)?;
        let mut worst = (0.0f64, 0usize);
        let mut off = 0usize;
        for (k, c) in self.cases.iter().enumerate() {
            let want = reference(self.function, c, &self.relief, &self.cones);
            let (e, bound) = case_error(self.function, &got[k * OUT..(k + 1) * OUT], &want, c);
            if e.is_nan() || e > bound {
                off += 1;
            }
            if e.is_nan() || e / bound > worst.0 {
                worst = (e / bound, k);
            }
        }
        let name = FUNCTIONS[self.function];
        // Steep parallax and POM compare heights with layers: a float rounding can move a
        // case by one layer (≈ 1 in 10⁴ comparisons); at most 1% of the cases may.
        let allowed = if self.function == 3 {
            self.cases.len() / 100
        } else {
            0
        };
        Ok(Check::within(
            format!("{name}: cases off their f64 twin by more than the float bound"),
            off as f64,
            allowed as f64,
            format!(
                "{} cases; worst case {} at {:.3} of its bound",
                self.cases.len(),
                worst.1,
                worst.0
            ),
        ))
    }

    fn results(&self) -> serde_json::Value {
        let got: Vec<Vec4> = self
            .host
            .read(self.cases.len().min(4) * OUT)
            .unwrap_or_default();
        serde_json::json!({
            "function": FUNCTIONS[self.function],
            "first_outputs": got.iter().map(|v| v.to_array()).collect::<Vec<_>>(),
        })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "effects-check",
    section: "16.2-16.11",
    description: "the GLSL functions of the ch. 16 techniques (Perez sky, tangent space, refraction, parallax methods, fog, tone curves) against their f64 CPU twins",
    params: &[
        ParamSpec {
            name: "function",
            kind: ParamKind::Choice(&FUNCTIONS),
            default: "perez",
            help: "which shader function to check",
        },
        ParamSpec {
            name: "cases",
            kind: ParamKind::Int { min: 1, max: 1 << 20 },
            default: "4096",
            help: "inputs checked",
        },
    ],
    features: &[],
    create,
};
