//! The lighting models of chapter 13 (sec. 13.1-13.11, 13.13-13.15) and the shaders of 14.1,
//! on the CPU: one function per model, the Fresnel approximations (13.9) and distance
//! attenuation (13.8), the 16 selectable [`Model`]s, their single parameter block
//! [`ModelParams`] (std140, identical to `struct ModelParams` of
//! `shaders-glsl/common/lighting.glsl`) and the dispatch [`shade_model`].
//!
//! This file is the twin of `common/lighting.glsl`: every function has the same name, the same
//! parameter order and the same f32 operations in the same order, so a render of the GLSL and
//! [`shade_model`] agree to float rounding. Inputs are unit vectors: `n` the normal, `v` towards
//! the eye, `l` towards the light, `t` the tangent and `b` the binormal (13.23). No function
//! returns NaN or infinity for unit inputs (degenerate half vectors, grazing angles and zero
//! denominators are guarded; `pow` never sees a negative base or 0^0).
//!
//! Conventions of [`shade_model`]: `I = k_a I_a + f_att(d) I_l * direct(model)`, where
//! `direct` is the model's diffuse + specular radiance per unit light colour as the book's
//! equation for that model writes it. The models the book prints without an ambient term
//! (Strauss, Oren-Nayar, Cook-Torrance, Ashikhmin-Shirley) default to `k_a = 0`; the default
//! attenuation (a_c = 1, a_l = a_q = 0) is 1, which is (13.15) reduced to the plain model.
use bytemuck::{Pod, Zeroable};
use glam::{IVec4, Vec2, Vec3, Vec4};

const PI: f32 = std::f32::consts::PI;

/// Strauss constant k of (13.21).
pub const STRAUSS_K: f32 = 0.1;
/// Strauss Fresnel constant k_f of (13.22).
pub const STRAUSS_KF: f32 = 1.12;
/// Strauss shadow constant k_s of (13.22).
pub const STRAUSS_KS: f32 = 1.01;
/// Ashikhmin-Shirley diffuse constant 28/(23 pi) of (13.54).
pub const ASHIKHMIN_SHIRLEY_DIFFUSE: f32 = 28.0 / (23.0 * PI);

/// Errors of model selection and parameter setting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LightingError {
    #[error("unknown lighting model '{0}' (known: {list})", list = Model::NAMES.join(", "))]
    UnknownModel(String),
    #[error("unknown lighting model id {0}")]
    UnknownModelId(u32),
    #[error("unknown lighting parameter '{0}'")]
    UnknownParam(String),
    #[error("lighting parameter '{name}' = {value} is outside [{min}, {max}]")]
    OutOfRange {
        name: String,
        value: f32,
        min: f32,
        max: f32,
    },
}

/// The selectable lighting models; `model as u32` is the GLSL model id (`MODEL_*`).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Model {
    Lambert = 0,
    LambertWrap = 1,
    Phong = 2,
    BlinnPhong = 3,
    PhongNormalized = 4,
    BlinnPhongNormalized = 5,
    Ward = 6,
    WardAnisotropic = 7,
    Minnaert = 8,
    LommelSeeliger = 9,
    Rim = 10,
    Strauss = 11,
    Anisotropic = 12,
    OrenNayar = 13,
    CookTorrance = 14,
    AshikhminShirley = 15,
}

impl Model {
    /// Every model in id order.
    pub const ALL: [Model; 16] = [
        Model::Lambert,
        Model::LambertWrap,
        Model::Phong,
        Model::BlinnPhong,
        Model::PhongNormalized,
        Model::BlinnPhongNormalized,
        Model::Ward,
        Model::WardAnisotropic,
        Model::Minnaert,
        Model::LommelSeeliger,
        Model::Rim,
        Model::Strauss,
        Model::Anisotropic,
        Model::OrenNayar,
        Model::CookTorrance,
        Model::AshikhminShirley,
    ];
    /// Kebab-case names in id order.
    pub const NAMES: [&'static str; 16] = [
        "lambert",
        "lambert-wrap",
        "phong",
        "blinn-phong",
        "phong-normalized",
        "blinn-phong-normalized",
        "ward",
        "ward-anisotropic",
        "minnaert",
        "lommel-seeliger",
        "rim",
        "strauss",
        "anisotropic",
        "oren-nayar",
        "cook-torrance",
        "ashikhmin-shirley",
    ];

    /// The model's kebab-case name.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// The model called `name` (exact kebab-case).
    pub fn from_name(name: &str) -> Result<Model, LightingError> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
            .ok_or_else(|| LightingError::UnknownModel(name.to_string()))
    }

    /// The GLSL model id.
    pub fn id(self) -> u32 {
        self as u32
    }

    /// The model with GLSL id `id`.
    pub fn from_id(id: u32) -> Result<Model, LightingError> {
        Self::ALL
            .get(id as usize)
            .copied()
            .ok_or(LightingError::UnknownModelId(id))
    }

    /// The range `set("roughness", ..)` accepts for this model (its meaning differs per model).
    pub fn roughness_range(self) -> (f32, f32) {
        match self {
            Model::Ward => (0.0, 1000.0),       // k of (13.9)
            Model::Minnaert => (0.0, 1.0),      // k of (13.11), keeps 1 - k >= 0
            Model::OrenNayar => (0.0, 10.0),    // sigma (radians) of (13.41)
            Model::CookTorrance => (0.01, 1.0), // Beckmann m of (13.47)
            _ => (0.0, 1000.0),                 // unused
        }
    }
}

/// The one parameter block of every model (std140: vec4/ivec4 members only, 176 bytes).
/// Identical to `struct ModelParams` of `common/lighting.glsl`. Unused lanes are 0.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ModelParams {
    /// offset 0: x = model id ([`Model`] as u32); y, z, w unused.
    pub model: IVec4,
    /// offset 16: rgb = surface colour C (C_d of Ashikhmin-Shirley, c of Strauss).
    pub surface: Vec4,
    /// offset 32: rgb = specular colour C_s (C_rim for `rim`, the specular tint of Strauss).
    pub specular: Vec4,
    /// offset 48: rgb = ambient colour I_a.
    pub ambient: Vec4,
    /// offset 64: rgb = light colour I_l.
    pub light: Vec4,
    /// offset 80: x = k_a, y = k_d, z = k_s (k_rim for `rim`), w = specular exponent p.
    pub k: Vec4,
    /// offset 96: x = roughness (Ward k, Minnaert k, Oren-Nayar sigma, Cook-Torrance m),
    /// y = wrap bias b, z = rim bias b, w = rim power p.
    pub shape: Vec4,
    /// offset 112: x = Ward k_t, y = Ward k_b, z = Ashikhmin-Shirley e_t, w = e_b.
    pub aniso: Vec4,
    /// offset 128: x = Strauss smoothness s, y = metalness m, z = transparency t; w unused.
    pub strauss: Vec4,
    /// offset 144: rgb = F0, Schlick reflectance at normal incidence (Cook-Torrance F0,
    /// Ashikhmin-Shirley R_s, the book's "C_s" of (13.54)).
    pub f0: Vec4,
    /// offset 160: x = a_c, y = a_l, z = a_q of (13.14), w = light distance d.
    pub atten: Vec4,
}

/// Every settable parameter: (name, min, max, help). "roughness" is further limited by
/// [`Model::roughness_range`]; colour components are `<colour>-r/-g/-b`.
pub const PARAMS: &[(&str, f32, f32, &str)] = &[
    ("ka", 0.0, 1.0, "ambient weight k_a"),
    ("kd", 0.0, 1.0, "diffuse weight k_d"),
    ("ks", 0.0, 1.0, "specular weight k_s (k_rim for rim)"),
    ("p", 1.0, 10000.0, "specular exponent p"),
    (
        "roughness",
        0.0,
        1000.0,
        "Ward k [0,1000], Minnaert k [0,1], Oren-Nayar sigma [0,10], Cook-Torrance m [0.01,1]",
    ),
    ("wrap", 0.0, 1.0, "wrap-around bias b (13.4)"),
    ("rim-bias", 0.0, 1.0, "rim bias b (13.13)"),
    ("rim-power", 0.1, 64.0, "rim sharpness p (13.13)"),
    ("kt", 0.0, 10000.0, "Ward anisotropic k_t (along t)"),
    ("kb", 0.0, 10000.0, "Ward anisotropic k_b (along b)"),
    ("et", 0.0, 10000.0, "Ashikhmin-Shirley e_t (along t)"),
    ("eb", 0.0, 10000.0, "Ashikhmin-Shirley e_b (along b)"),
    ("smoothness", 0.0, 1.0, "Strauss s (0 rough, 1 mirror)"),
    ("metalness", 0.0, 1.0, "Strauss m"),
    ("transparency", 0.0, 1.0, "Strauss t"),
    ("f0", 0.0, 1.0, "F0, all three channels"),
    ("f0-r", 0.0, 1.0, "F0 red"),
    ("f0-g", 0.0, 1.0, "F0 green"),
    ("f0-b", 0.0, 1.0, "F0 blue"),
    ("color-r", 0.0, 1.0, "surface colour C red"),
    ("color-g", 0.0, 1.0, "surface colour C green"),
    ("color-b", 0.0, 1.0, "surface colour C blue"),
    ("specular-r", 0.0, 1.0, "specular colour C_s red"),
    ("specular-g", 0.0, 1.0, "specular colour C_s green"),
    ("specular-b", 0.0, 1.0, "specular colour C_s blue"),
    ("ambient-r", 0.0, 1.0, "ambient colour I_a red"),
    ("ambient-g", 0.0, 1.0, "ambient colour I_a green"),
    ("ambient-b", 0.0, 1.0, "ambient colour I_a blue"),
    ("light-r", 0.0, 100.0, "light colour I_l red"),
    ("light-g", 0.0, 100.0, "light colour I_l green"),
    ("light-b", 0.0, 100.0, "light colour I_l blue"),
    ("ac", 0.0, 100.0, "constant attenuation a_c (13.14)"),
    ("al", 0.0, 100.0, "linear attenuation a_l"),
    ("aq", 0.0, 100.0, "quadratic attenuation a_q"),
    ("distance", 0.0, 10000.0, "light distance d"),
];

impl ModelParams {
    /// The book's (14.1 shaders') defaults for `model`; values the book leaves open are noted.
    pub fn defaults(model: Model) -> ModelParams {
        // 14.1.1-14.1.3: clr (0.7, 0.1, 0.1), ka 0.2, kd 0.8, ks 0.5, p 50, white highlight.
        let clr = Vec4::new(0.7, 0.1, 0.1, 1.0);
        let mut p = ModelParams {
            model: IVec4::new(model as i32, 0, 0, 0),
            surface: clr,
            specular: Vec4::new(1.0, 1.0, 1.0, 1.0),
            ambient: clr, // k_a I_a = k_a clr, as the shaders' (ka + kd diff) clr
            light: Vec4::new(1.0, 1.0, 1.0, 1.0),
            k: Vec4::new(0.2, 0.8, 0.5, 50.0),
            // Book gives no wrap, rim or Ward defaults: wrap 0.5, rim bias 0.1, power 4.
            shape: Vec4::new(0.0, 0.5, 0.1, 4.0),
            // Ward k_t 10, k_b 40; Ashikhmin-Shirley e_t 10, e_b 100 (14.1.8 has no values).
            aniso: Vec4::new(10.0, 40.0, 10.0, 100.0),
            // 14.1.4: smooth 0.5, metal 1.0, transp 0.3.
            strauss: Vec4::new(0.5, 1.0, 0.3, 0.0),
            // 14.1.7: r0 = (1.0, 0.92, 0.23) (fact 26).
            f0: Vec4::new(1.0, 0.92, 0.23, 0.0),
            atten: Vec4::new(1.0, 0.0, 0.0, 0.0),
        };
        match model {
            // exp(-k tan^2) ~ cos^p for k = p/2: k = 25 matches the p = 50 highlight.
            Model::Ward => p.shape.x = 25.0,
            Model::Minnaert => p.shape.x = 0.5, // no book value
            Model::OrenNayar => {
                // 14.1.6: roughness 3.0, colour = max(nl, 0) clr (A + B ...).
                p.shape.x = 3.0;
                p.k = Vec4::new(0.0, 1.0, 0.0, 50.0);
            }
            Model::CookTorrance => {
                // 14.1.7: m 0.09, colour = diff clr + 0.5 ct.
                p.shape.x = 0.09;
                p.k = Vec4::new(0.0, 1.0, 0.5, 50.0);
            }
            Model::Strauss => {
                // 14.1.4: diffColor (1, 0, 0), specColor (1, 1, 0), no ambient.
                p.surface = Vec4::new(1.0, 0.0, 0.0, 1.0);
                p.ambient = p.surface;
                p.specular = Vec4::new(1.0, 1.0, 0.0, 1.0);
                p.k.x = 0.0;
            }
            Model::AshikhminShirley => {
                // (13.53) has no weights or ambient; R_s = 0.05 (dielectric-like, no book value).
                p.k = Vec4::new(0.0, 1.0, 1.0, 50.0);
                p.f0 = Vec4::new(0.05, 0.05, 0.05, 0.0);
            }
            _ => {}
        }
        p
    }

    /// The selected model.
    pub fn model(&self) -> Result<Model, LightingError> {
        Model::from_id(self.model.x as u32)
    }

    fn slot(&mut self, name: &str) -> Option<&mut f32> {
        Some(match name {
            "ka" => &mut self.k.x,
            "kd" => &mut self.k.y,
            "ks" => &mut self.k.z,
            "p" => &mut self.k.w,
            "roughness" => &mut self.shape.x,
            "wrap" => &mut self.shape.y,
            "rim-bias" => &mut self.shape.z,
            "rim-power" => &mut self.shape.w,
            "kt" => &mut self.aniso.x,
            "kb" => &mut self.aniso.y,
            "et" => &mut self.aniso.z,
            "eb" => &mut self.aniso.w,
            "smoothness" => &mut self.strauss.x,
            "metalness" => &mut self.strauss.y,
            "transparency" => &mut self.strauss.z,
            "f0" | "f0-r" => &mut self.f0.x,
            "f0-g" => &mut self.f0.y,
            "f0-b" => &mut self.f0.z,
            "color-r" => &mut self.surface.x,
            "color-g" => &mut self.surface.y,
            "color-b" => &mut self.surface.z,
            "specular-r" => &mut self.specular.x,
            "specular-g" => &mut self.specular.y,
            "specular-b" => &mut self.specular.z,
            "ambient-r" => &mut self.ambient.x,
            "ambient-g" => &mut self.ambient.y,
            "ambient-b" => &mut self.ambient.z,
            "light-r" => &mut self.light.x,
            "light-g" => &mut self.light.y,
            "light-b" => &mut self.light.z,
            "ac" => &mut self.atten.x,
            "al" => &mut self.atten.y,
            "aq" => &mut self.atten.z,
            "distance" => &mut self.atten.w,
            _ => return None,
        })
    }

    /// The range `set(name, ..)` accepts for the current model.
    pub fn range(&self, name: &str) -> Result<(f32, f32), LightingError> {
        let &(_, lo, hi, _) = PARAMS
            .iter()
            .find(|e| e.0 == name)
            .ok_or_else(|| LightingError::UnknownParam(name.to_string()))?;
        if name == "roughness" {
            if let Ok(m) = self.model() {
                return Ok(m.roughness_range());
            }
        }
        Ok((lo, hi))
    }

    /// Sets parameter `name` (see [`PARAMS`]) after checking its range (NaN is out of range).
    pub fn set(&mut self, name: &str, value: f32) -> Result<(), LightingError> {
        let (min, max) = self.range(name)?;
        if !(value >= min && value <= max) {
            return Err(LightingError::OutOfRange {
                name: name.to_string(),
                value,
                min,
                max,
            });
        }
        if name == "f0" {
            self.f0 = Vec4::new(value, value, value, self.f0.w);
            return Ok(());
        }
        let slot = self
            .slot(name)
            .ok_or_else(|| LightingError::UnknownParam(name.to_string()))?;
        *slot = value;
        Ok(())
    }

    /// The value of parameter `name` ("f0" reads the red channel).
    pub fn get(&self, name: &str) -> Result<f32, LightingError> {
        let mut copy = *self;
        copy.slot(name)
            .map(|s| *s)
            .ok_or_else(|| LightingError::UnknownParam(name.to_string()))
    }
}

// ---- helpers --------------------------------------------------------------------------------

/// x^y with the cases GLSL leaves undefined made explicit: y == 0 gives 1, x <= 0 gives 0.
pub fn pow_safe(x: f32, y: f32) -> f32 {
    if y == 0.0 {
        1.0
    } else if x <= 0.0 {
        0.0
    } else {
        x.powf(y)
    }
}

fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    x2 * x2 * x
}

/// Unit halfway vector (13.8) h = (l + v)/|l + v|; zero when l = -v (no highlight then).
pub fn halfway(v: Vec3, l: Vec3) -> Vec3 {
    let s = l + v;
    let d = s.dot(s);
    if d > 1e-12 {
        s * (1.0 / d.sqrt())
    } else {
        Vec3::ZERO
    }
}

/// Reflected light direction (13.6) r = 2n(n,l) - l (unit for unit n, l).
pub fn reflect_light(n: Vec3, l: Vec3) -> Vec3 {
    n * (2.0 * n.dot(l)) - l
}

// ---- 13.1-13.8 ------------------------------------------------------------------------------

/// Lambert cosine (13.2): max((n,l), 0).
pub fn lambert(n: Vec3, l: Vec3) -> f32 {
    n.dot(l).max(0.0)
}

/// Wrap-around Lambert (13.4): max((n,l) + b, 0)/(1 + b).
pub fn lambert_wrap(n: Vec3, l: Vec3, b: f32) -> f32 {
    (n.dot(l) + b).max(0.0) / (1.0 + b)
}

/// Phong specular lobe (13.5): max((r,v), 0)^p.
pub fn phong(n: Vec3, v: Vec3, l: Vec3, p: f32) -> f32 {
    // ERRATUM (14.1.2): printed shader dots r with n; used (r,v) of (13.5).
    pow_safe(reflect_light(n, l).dot(v).max(0.0), p)
}

/// Blinn-Phong specular lobe (13.7): max((n,h), 0)^p.
pub fn blinn_phong(n: Vec3, v: Vec3, l: Vec3, p: f32) -> f32 {
    pow_safe(n.dot(halfway(v, l)).max(0.0), p)
}

/// Normalized Phong lobe (14.1): (p+1)/(2 pi) max((r,v), 0)^p.
pub fn phong_normalized(n: Vec3, v: Vec3, l: Vec3, p: f32) -> f32 {
    // ERRATUM (14.1.5): printed (n+1)/(2pi) with n the exponent; used (p+1)/(2pi).
    (p + 1.0) / (2.0 * PI) * phong(n, v, l, p)
}

/// Normalized Blinn-Phong lobe (14.2): (p+8)/(8 pi) max((n,h), 0)^p.
pub fn blinn_phong_normalized(n: Vec3, v: Vec3, l: Vec3, p: f32) -> f32 {
    // ERRATUM (14.1.5): printed (n+8)/(8pi) with n the exponent; used (p+8)/(8pi).
    (p + 8.0) / (8.0 * PI) * blinn_phong(n, v, l, p)
}

/// Ward isotropic specular as the book gives it (13.10): exp(-k (1 - (n,h)^2)/(n,h)^2).
pub fn ward(n: Vec3, v: Vec3, l: Vec3, k: f32) -> f32 {
    let nh = n.dot(halfway(v, l));
    if nh <= 0.0 {
        return 0.0;
    }
    let nh2 = nh * nh;
    (-k * ((1.0 - nh2).max(0.0) / nh2.max(1e-8))).exp()
}

/// Ward anisotropic specular (13.32 corrected): exp(-(k_t (h,t)^2 + k_b (h,b)^2)/(n,h)^2).
pub fn ward_anisotropic(n: Vec3, v: Vec3, l: Vec3, t: Vec3, b: Vec3, kt: f32, kb: f32) -> f32 {
    // ERRATUM (13.11.1): printed exp -(k_t(h,t)^2) - (k_b(h,b)^2) (misplaced bracket, no
    // 1/(n,h)^2, no I_l); used exp(-(k_t(h,t)^2 + k_b(h,b)^2)/(n,h)^2) of Ward 1992
    // (tan^2 delta (cos^2 phi/a_x^2 + sin^2 phi/a_y^2)), which is (13.10) for k_t = k_b.
    let h = halfway(v, l);
    let nh = n.dot(h);
    if nh <= 0.0 {
        return 0.0;
    }
    let ht = h.dot(t);
    let hb = h.dot(b);
    (-((kt * (ht * ht) + kb * (hb * hb)) / (nh * nh).max(1e-8))).exp()
}

/// Minnaert (13.11) as printed: (n,l)^(1+k) (1 - (n,v))^(1-k), k in [0, 1].
pub fn minnaert(n: Vec3, v: Vec3, l: Vec3, k: f32) -> f32 {
    // The book's velvet variant of Minnaert 1941 ((n,l)^k (n,v)^(k-1)); kept as printed.
    let nl = n.dot(l).max(0.0);
    let nv = n.dot(v).clamp(0.0, 1.0);
    pow_safe(nl, 1.0 + k) * pow_safe(1.0 - nv, 1.0 - k)
}

/// Lommel-Seeliger (13.12): max((n,l),0)/(max((n,l),0) + max((n,v),0)); 0 when both are 0.
pub fn lommel_seeliger(n: Vec3, v: Vec3, l: Vec3) -> f32 {
    let nl = n.dot(l).max(0.0);
    let nv = n.dot(v).max(0.0);
    let d = nl + nv;
    if d > 0.0 {
        nl / d
    } else {
        0.0
    }
}

/// Rim term (13.13) without its weights: (1 + bias - max((n,v), 0))^power.
pub fn rim(n: Vec3, v: Vec3, bias: f32, power: f32) -> f32 {
    pow_safe(1.0 + bias - n.dot(v).max(0.0), power)
}

/// Distance attenuation (13.14) min(1, 1/(a_c + a_l d + a_q d^2)), written 1/max(1, denom)
/// (identical for a positive denominator, 1 for a zero one).
pub fn attenuation(d: f32, ac: f32, al: f32, aq: f32) -> f32 {
    1.0 / (ac + al * d + aq * d * d).max(1.0)
}

// ---- 13.9 Fresnel ---------------------------------------------------------------------------

/// Fresnel approximation (13.16): 1 - cos(theta), cos clamped to [0, 1].
pub fn fresnel_linear(cos_theta: f32) -> f32 {
    1.0 - cos_theta.clamp(0.0, 1.0)
}

/// Fresnel approximation (13.17): 1/(1 + cos(theta))^5, cos clamped to [0, 1].
pub fn fresnel_inverse_pow5(cos_theta: f32) -> f32 {
    1.0 / pow5(1.0 + cos_theta.clamp(0.0, 1.0))
}

/// Schlick (13.18): F0 + (1 - F0)(1 - cos(theta))^5, cos clamped to [0, 1].
pub fn fresnel_schlick(f0: Vec3, cos_theta: f32) -> Vec3 {
    f0 + (Vec3::ONE - f0) * pow5(1.0 - cos_theta.clamp(0.0, 1.0))
}

// ---- 13.10 Strauss --------------------------------------------------------------------------

/// Strauss fresnel(x) of (13.22), x in [0, 1] (0 = normal incidence).
pub fn strauss_fresnel(x: f32) -> f32 {
    let dx = x - STRAUSS_KF;
    let d1 = 1.0 - STRAUSS_KF;
    let kf2 = STRAUSS_KF * STRAUSS_KF;
    (1.0 / (dx * dx) - 1.0 / kf2) / (1.0 / (d1 * d1) - 1.0 / kf2)
}

/// Strauss shadow(x) of (13.22), x in [0, 1] (0 = normal incidence).
pub fn strauss_shadow(x: f32) -> f32 {
    let dx = x - STRAUSS_KS;
    let d1 = 1.0 - STRAUSS_KS;
    let ks2 = STRAUSS_KS * STRAUSS_KS;
    (1.0 / (d1 * d1) - 1.0 / (dx * dx)) / (1.0 / (d1 * d1) - 1.0 / ks2)
}

/// Angle to the normal as a fraction of pi/2: acos(clamp(c, 0, 1)) * 2/pi.
pub fn angle_fraction(cos_theta: f32) -> f32 {
    cos_theta.clamp(0.0, 1.0).acos() * (2.0 / PI)
}

/// Strauss model (13.19)-(13.22): D + S * tint, colour c, smoothness s, metalness m,
/// transparency t (the tint is the 14.1.4 shader's specColor).
#[allow(clippy::too_many_arguments)]
pub fn strauss(n: Vec3, v: Vec3, l: Vec3, c: Vec3, tint: Vec3, s: f32, m: f32, t: f32) -> Vec3 {
    let nl = n.dot(l);
    let nv = n.dot(v);
    // ERRATUM (13.10): printed fresnel((n,l)), shadow((n,l)), shadow((n,v)); Strauss 1990
    // takes the angle over pi/2 (fresnel 0 and shadow 1 at normal incidence); used that.
    let xl = angle_fraction(nl);
    let xv = angle_fraction(nv);
    let f = strauss_fresnel(xl);
    let s3 = s * s * s;
    let rd = (1.0 - s3) * (1.0 - t);
    let diff = c * (nl.max(0.0) * (1.0 - m * s) * rd);
    let r = (1.0 - t) - rd;
    let j = f * strauss_shadow(xl) * strauss_shadow(xv);
    let refl = (r + j * (r + STRAUSS_K)).min(1.0);
    let cs = Vec3::ONE + (c - Vec3::ONE) * (m * (1.0 - f));
    // ERRATUM (13.20): printed -(h,v) with h the halfway vector; the shader's and Strauss'
    // h is reflect(l, n) = -r, so used max((r,v), 0)^(3/(1-s)) (1 - s >= 1e-3).
    let rv = reflect_light(n, l).dot(v).max(0.0);
    let spec = cs * (refl * pow_safe(rv, 3.0 / (1.0 - s).max(1e-3)));
    diff.max(Vec3::ZERO) + spec.max(Vec3::ZERO) * tint
}

// ---- 13.11 anisotropic ----------------------------------------------------------------------

/// Fibre ("hair") model (13.31): (sqrt(1 - (l,t)^2), (1 - (h,t)^2)^(p/2)) = (diffuse, specular).
pub fn anisotropic(v: Vec3, l: Vec3, t: Vec3, p: f32) -> Vec2 {
    let lt = l.dot(t);
    let h = halfway(v, l);
    let ht = h.dot(t);
    let diff = (1.0 - lt * lt).max(0.0).sqrt();
    let spec = if h.dot(h) > 0.5 {
        pow_safe((1.0 - ht * ht).max(0.0), 0.5 * p)
    } else {
        0.0
    };
    Vec2::new(diff, spec)
}

// ---- 13.13 Oren-Nayar -----------------------------------------------------------------------

/// Oren-Nayar A and B of (13.41) for roughness sigma.
pub fn oren_nayar_ab(sigma: f32) -> Vec2 {
    let r2 = sigma * sigma;
    Vec2::new(1.0 - 0.5 * r2 / (r2 + 0.33), 0.45 * r2 / (r2 + 0.09))
}

/// Simplified Oren-Nayar (13.40): max((n,l),0) (A + B max(0, cos(phi_v - phi_l)) sin a tan b).
pub fn oren_nayar(n: Vec3, v: Vec3, l: Vec3, sigma: f32) -> f32 {
    // ERRATUM (13.40): printed (A + B max(0, cos)) sin a tan b (bracket closes early); used
    // A + B max(0, cos) sin a tan b of Oren-Nayar 1994.
    let nl = n.dot(l);
    let nv = n.dot(v);
    // cos(phi_l - phi_v) by (13.44); 0 when l or v lies on n (sin a = 0 then anyway).
    let den = (1.0 - nv * nv) * (1.0 - nl * nl);
    let cx = if den > 1e-12 {
        ((v.dot(l) - nl * nv) / den.sqrt()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let ca = nl.max(nv).clamp(0.0, 1.0);
    let cb = nl.min(nv).clamp(0.0, 1.0);
    let ca2 = ca * ca;
    let cb2 = cb * cb;
    // sin a tan b by (14.5) with the 14.1.6 shader's +0.001, keeping grazing views finite.
    let dx = ((1.0 - ca2) * (1.0 - cb2) / (cb2 + 0.001)).sqrt();
    let ab = oren_nayar_ab(sigma);
    nl.max(0.0) * (ab.x + ab.y * cx * dx)
}

// ---- 13.14 Cook-Torrance --------------------------------------------------------------------

/// Beckmann distribution as the book prints it (13.49): exp(-(1-nh^2)/(nh^2 m^2))/(m^2 nh^4).
pub fn beckmann(nh: f32, m: f32) -> f32 {
    if nh <= 1e-4 {
        return 0.0;
    }
    let r2 = m * m;
    let nh2 = nh * nh;
    (-(1.0 - nh2) / (nh2 * r2)).exp() / (r2 * nh2 * nh2)
}

/// Cook-Torrance geometry term (13.46) min(1, 2(n,h)(n,v)/(v,h), 2(n,h)(n,l)/(v,h)).
pub fn cook_torrance_g(n: Vec3, v: Vec3, l: Vec3) -> f32 {
    let h = halfway(v, l);
    let vh = v.dot(h);
    if vh <= 1e-6 {
        return 0.0;
    }
    let x = 2.0 * n.dot(h).max(0.0) / vh;
    1.0f32.min((x * n.dot(l).max(0.0)).min(x * n.dot(v).max(0.0)))
}

/// Cook-Torrance specular (13.50): max(0,(n,l)) F G D/((n,l)(n,v)), Schlick F with F0.
pub fn cook_torrance(n: Vec3, v: Vec3, l: Vec3, m: f32, f0: Vec3) -> Vec3 {
    let nl = n.dot(l);
    let nv = n.dot(v);
    let h = halfway(v, l);
    let vh = v.dot(h);
    if nl <= 0.0 || nv <= 1e-6 || vh <= 1e-6 {
        return Vec3::ZERO;
    }
    let nh = n.dot(h);
    let d = beckmann(nh, m);
    let x = 2.0 * nh / vh;
    let g = 1.0f32.min((x * nl).min(x * nv));
    // ERRATUM (14.1.7): printed Schlick at (n,v); Cook-Torrance 1982 evaluates F at (v,h)
    // (reciprocal); used (v,h). max(0,(n,l))/(n,l) = 1 for nl > 0.
    fresnel_schlick(f0, vh) * (d * g / nv)
}

// ---- 13.15 Ashikhmin-Shirley ----------------------------------------------------------------

/// Ashikhmin-Shirley (13.53): max(0,(n,l)) (I_d + I_s), diffuse colour cd, R_s = rs (F0).
#[allow(clippy::too_many_arguments)]
pub fn ashikhmin_shirley(
    n: Vec3,
    v: Vec3,
    l: Vec3,
    t: Vec3,
    b: Vec3,
    cd: Vec3,
    rs: Vec3,
    et: f32,
    eb: f32,
) -> Vec3 {
    let nl = n.dot(l).max(0.0);
    let nv = n.dot(v).max(0.0);
    if nl <= 0.0 {
        return Vec3::ZERO;
    }
    let h = halfway(v, l);
    let nh = n.dot(h).max(0.0);
    let hl = h.dot(l).max(0.0);
    let rd = cd
        * (Vec3::ONE - rs)
        * (ASHIKHMIN_SHIRLEY_DIFFUSE * (1.0 - pow5(1.0 - 0.5 * nv)) * (1.0 - pow5(1.0 - 0.5 * nl)));
    let mut is = Vec3::ZERO;
    if nh > 0.0 && hl > 1e-6 {
        let ht = h.dot(t);
        let hb = h.dot(b);
        // (13.52) exponent; (h,t)^2 + (h,b)^2 = 1 - (n,h)^2 for an orthonormal frame, and this
        // form stays in [e_t, e_b] when h -> n. (The 14.1.8 shader pairs its mx with (h,b).)
        let w = ht * ht + hb * hb;
        let e = if w > 1e-12 {
            (et * (ht * ht) + eb * (hb * hb)) / w
        } else {
            0.5 * (et + eb)
        };
        // ERRATUM (14.1.8): printed A = sqrt((e_t+1)(e_b+1)/(8pi)); used
        // sqrt((e_t+1)(e_b+1))/(8pi) of (13.54) and Ashikhmin-Shirley 2000.
        let d = ((et + 1.0) * (eb + 1.0)).sqrt() * pow_safe(nh, e);
        is = fresnel_schlick(rs, hl) * (d / (8.0 * PI) / (hl * nl.max(nv)));
    }
    (rd + is) * nl
}

// ---- dispatch -------------------------------------------------------------------------------

/// Full radiance of the model selected by `p.model.x`: k_a I_a + f_att I_l direct(model);
/// black for an unknown id.
pub fn shade_model(p: &ModelParams, n: Vec3, v: Vec3, l: Vec3, t: Vec3, b: Vec3) -> Vec3 {
    let c = p.surface.truncate();
    let cs = p.specular.truncate();
    let ka = p.k.x;
    let kd = p.k.y;
    let ks = p.k.z;
    let e = p.k.w;
    let rough = p.shape.x;
    let Ok(model) = Model::from_id(p.model.x as u32) else {
        return Vec3::ZERO;
    };
    let direct = match model {
        Model::Lambert => c * (kd * lambert(n, l)),
        Model::LambertWrap => c * (kd * lambert_wrap(n, l, p.shape.y)),
        Model::Phong => c * (kd * lambert(n, l)) + cs * (ks * phong(n, v, l, e)),
        Model::BlinnPhong => c * (kd * lambert(n, l)) + cs * (ks * blinn_phong(n, v, l, e)),
        Model::PhongNormalized => {
            c * (kd * lambert(n, l)) + cs * (ks * phong_normalized(n, v, l, e))
        }
        Model::BlinnPhongNormalized => {
            c * (kd * lambert(n, l)) + cs * (ks * blinn_phong_normalized(n, v, l, e))
        }
        Model::Ward => c * (kd * lambert(n, l)) + cs * (ks * ward(n, v, l, rough)),
        Model::WardAnisotropic => {
            let w = ward_anisotropic(n, v, l, t, b, p.aniso.x, p.aniso.y);
            c * (kd * lambert(n, l)) + cs * (ks * w)
        }
        Model::Minnaert => c * (kd * minnaert(n, v, l, rough)),
        Model::LommelSeeliger => c * (kd * lommel_seeliger(n, v, l)),
        Model::Rim => c * (kd * lambert(n, l)) + cs * (ks * rim(n, v, p.shape.z, p.shape.w)),
        Model::Strauss => strauss(n, v, l, c, cs, p.strauss.x, p.strauss.y, p.strauss.z),
        Model::Anisotropic => {
            let a = anisotropic(v, l, t, e);
            c * (kd * a.x) + cs * (ks * a.y)
        }
        Model::OrenNayar => c * (kd * oren_nayar(n, v, l, rough)),
        Model::CookTorrance => {
            c * (kd * lambert(n, l)) + cs * ks * cook_torrance(n, v, l, rough, p.f0.truncate())
        }
        Model::AshikhminShirley => {
            ashikhmin_shirley(n, v, l, t, b, c, p.f0.truncate(), p.aniso.z, p.aniso.w)
        }
    };
    let att = attenuation(p.atten.w, p.atten.x, p.atten.y, p.atten.z);
    p.ambient.truncate() * ka + (p.light.truncate() * att) * direct
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const D2R: f64 = std::f64::consts::PI / 180.0;

    /// Unit direction at polar angle theta, azimuth phi (degrees) about n = +z, t = +x.
    fn dir(theta: f64, phi: f64) -> Vec3 {
        let (t, p) = (theta * D2R, phi * D2R);
        Vec3::new(
            (t.sin() * p.cos()) as f32,
            (t.sin() * p.sin()) as f32,
            t.cos() as f32,
        )
    }

    fn c(deg: f64) -> f64 {
        (deg * D2R).cos()
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-6)
    }

    fn assert_close(a: f32, b: f64, rel: f64) {
        assert!(close(f64::from(a), b, rel), "{a} vs {b}");
    }

    const N: Vec3 = Vec3::Z;
    const T: Vec3 = Vec3::X;
    // b = [t, n] (13.23) = x cross z = -y.
    const B: Vec3 = Vec3::NEG_Y;

    #[test]
    fn fact20_lambert_wrap_lommel_seeliger() {
        assert_eq!(lambert(N, Vec3::X), 0.0);
        for th in [90.5, 100.0, 150.0, 180.0] {
            assert_eq!(lambert(N, dir(th, 30.0)), 0.0);
        }
        for th in [0.0, 20.0, 45.0, 89.0, 120.0] {
            let l = dir(th, 10.0);
            assert_eq!(lambert_wrap(N, l, 0.0), lambert(N, l));
        }
        // (13.4) with b = 0.5: (cos 100 + 0.5)/1.5, and 0 past acos(-0.5).
        assert_close(
            lambert_wrap(N, dir(100.0, 0.0), 0.5),
            (c(100.0) + 0.5) / 1.5,
            1e-5,
        );
        assert_eq!(lambert_wrap(N, dir(130.0, 0.0), 0.5), 0.0);
        // Lommel-Seeliger with (n,l) = (n,v) > 0: k_d C I_l / 2 + k_a I_a.
        let p = ModelParams::defaults(Model::LommelSeeliger);
        let (l, v) = (dir(40.0, 0.0), dir(40.0, 120.0));
        assert_close(lommel_seeliger(N, v, l), 0.5, 1e-6);
        let got = shade_model(&p, N, v, l, T, B);
        for i in 0..3 {
            let want = p.k.x * p.ambient[i] + p.k.y * p.surface[i] * p.light[i] / 2.0;
            assert_close(got[i], f64::from(want), 1e-5);
        }
        // Lommel-Seeliger hand value: cos30/(cos30 + cos50).
        let want = c(30.0) / (c(30.0) + c(50.0));
        assert_close(
            lommel_seeliger(N, dir(50.0, 90.0), dir(30.0, 0.0)),
            want,
            1e-5,
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn fact21_reflection(th in 0.0f64..180.0, ph in 0.0f64..360.0) {
            let l = dir(th, ph);
            let r = reflect_light(N, l);
            prop_assert!((r.length() - 1.0).abs() < 1e-5);
            prop_assert!((r.dot(N) - l.dot(N)).abs() < 1e-6);
        }
    }

    #[test]
    fn fact22_normalization_factors() {
        // v = r makes both lobes 1 (Phong: (r,v) = 1; Blinn-Phong: l = v = n gives h = n).
        let l = dir(30.0, 0.0);
        let v = reflect_light(N, l);
        let pn = phong_normalized(N, v, l, 50.0);
        let bn = blinn_phong_normalized(N, N, N, 50.0);
        assert_close(pn, 51.0 / (2.0 * std::f64::consts::PI), 1e-5);
        assert_close(bn, 58.0 / (8.0 * std::f64::consts::PI), 1e-5);
        assert!((pn - 8.1169).abs() < 1e-4 && (bn - 2.3077).abs() < 1e-4);
    }

    #[test]
    fn fact23_schlick_and_attenuation() {
        let f0 = Vec3::new(0.04, 0.5, 0.9);
        assert!((fresnel_schlick(f0, 1.0) - f0).abs().max_element() < 1e-7);
        assert!((fresnel_schlick(f0, 0.0) - Vec3::ONE).abs().max_element() < 1e-7);
        // Monotone non-decreasing in theta on [0, pi/2].
        let mut prev = fresnel_schlick(f0, 1.0);
        for i in 1..=1000 {
            let th = i as f64 / 1000.0 * std::f64::consts::FRAC_PI_2;
            let f = fresnel_schlick(f0, th.cos() as f32);
            assert!(f.cmpge(prev).all(), "not monotone at {th}");
            prev = f;
        }
        // (13.18) at 60 deg: F0 + (1 - F0) 0.5^5.
        assert_close(fresnel_schlick(f0, 0.5).y, 0.5 + 0.5 / 32.0, 1e-6);
        // (13.16), (13.17).
        assert_close(fresnel_linear(0.5), 0.5, 1e-7);
        assert_close(fresnel_inverse_pow5(0.5), 1.0 / 1.5f64.powi(5), 1e-6);
        assert_close(fresnel_inverse_pow5(0.0), 1.0, 1e-7);
        // Attenuation never exceeds 1; 1 for a_c = 1, a_l = a_q = 0.
        for d in [0.0, 0.5, 1.0, 10.0, 1000.0] {
            assert_eq!(attenuation(d, 1.0, 0.0, 0.0), 1.0);
            for (ac, al, aq) in [(0.0, 0.0, 0.0), (0.1, 0.1, 0.1), (0.5, 1.0, 2.0)] {
                let a = attenuation(d, ac, al, aq);
                assert!(a <= 1.0 && a > 0.0);
            }
        }
        // 1/(0.5 + 0.25*2 + 0.125*4) = 1/1.5.
        assert_close(attenuation(2.0, 0.5, 0.25, 0.125), 1.0 / 1.5, 1e-6);
    }

    fn strauss_f(x: f64) -> f64 {
        let kf = 1.12f64;
        (1.0 / (x - kf).powi(2) - 1.0 / (kf * kf)) / (1.0 / (1.0 - kf).powi(2) - 1.0 / (kf * kf))
    }
    fn strauss_g(x: f64) -> f64 {
        let ks = 1.01f64;
        (1.0 / (1.0 - ks).powi(2) - 1.0 / (x - ks).powi(2))
            / (1.0 / (1.0 - ks).powi(2) - 1.0 / (ks * ks))
    }

    #[test]
    fn fact24_strauss_helpers() {
        assert!(strauss_fresnel(0.0).abs() < 1e-6);
        assert!((strauss_fresnel(1.0) - 1.0).abs() < 1e-5);
        assert!((strauss_shadow(0.0) - 1.0).abs() < 1e-5);
        assert!(strauss_shadow(1.0).abs() < 1e-5);
        assert_eq!((STRAUSS_K, STRAUSS_KF, STRAUSS_KS), (0.1, 1.12, 1.01));
        for x in [0.1, 0.5, 0.9] {
            assert_close(strauss_fresnel(x as f32), strauss_f(x), 1e-4);
            assert_close(strauss_shadow(x as f32), strauss_g(x), 1e-3);
        }
    }

    #[test]
    fn strauss_hand_values() {
        // l = v = n: x = 0, fresnel 0, shadow 1, j = 0; defaults s .5, m 1, t .3, C red.
        let p = ModelParams::defaults(Model::Strauss);
        let got = shade_model(&p, N, N, N, T, B);
        let (s, m, t) = (0.5f64, 1.0f64, 0.3f64);
        let rd = (1.0 - s * s * s) * (1.0 - t);
        let diff = (1.0 - m * s) * rd;
        let r = (1.0 - t) - rd;
        // C_s = 1 + m (C - 1) = C for m = 1: red only; tint (1, 1, 0).
        assert_close(got.x, diff + r.min(1.0), 1e-5);
        assert!(got.y.abs() < 1e-6 && got.z.abs() < 1e-6);
        assert_close(got.x, 0.39375, 1e-5);
        // Mirror pair at 60 deg, m = 0.5: (r,v) = 1, x = 2/3 for light and view.
        let (s, m, t) = (0.4f64, 0.5f64, 0.2f64);
        let col = Vec3::new(0.2, 0.6, 1.0);
        let got = strauss(
            N,
            dir(60.0, 180.0),
            dir(60.0, 0.0),
            col,
            Vec3::ONE,
            0.4,
            0.5,
            0.2,
        );
        let x = 2.0 / 3.0;
        let f = strauss_f(x);
        let j = f * strauss_g(x) * strauss_g(x);
        let rd = (1.0 - s * s * s) * (1.0 - t);
        let r = (1.0 - t) - rd;
        let refl = (r + j * (r + 0.1)).min(1.0);
        for i in 0..3 {
            let ci = f64::from(col[i]);
            let cs = 1.0 + m * (1.0 - f) * (ci - 1.0);
            let want = ci * 0.5 * (1.0 - m * s) * rd + cs * refl;
            assert_close(got[i], want, 1e-4);
        }
    }

    #[test]
    fn fact25_oren_nayar_ab() {
        let ab = oren_nayar_ab(0.0);
        assert_eq!((ab.x, ab.y), (1.0, 0.0));
        let ab = oren_nayar_ab(3.0);
        assert!((ab.x - 0.517685).abs() < 1e-6 && (ab.y - 0.445545).abs() < 1e-6);
        // sigma = 0 is Lambert.
        for (tl, tv, ph) in [(30.0, 60.0, 0.0), (70.0, 10.0, 45.0), (0.0, 80.0, 180.0)] {
            let (l, v) = (dir(tl, 0.0), dir(tv, ph));
            assert_close(oren_nayar(N, v, l, 0.0), c(tl), 1e-6);
        }
    }

    #[test]
    fn oren_nayar_hand_values() {
        let sigma = 0.5f64;
        let r2 = sigma * sigma;
        let (a, b) = (1.0 - 0.5 * r2 / (r2 + 0.33), 0.45 * r2 / (r2 + 0.09));
        // Same azimuth: cos(dphi) = 1, alpha = 30, beta = 60; tan with the shader's +0.001.
        let sa_tb = (30.0 * D2R).sin() * (60.0 * D2R).sin() / (c(60.0).powi(2) + 0.001).sqrt();
        let got = oren_nayar(N, dir(60.0, 0.0), dir(30.0, 0.0), 0.5);
        assert_close(got, c(30.0) * (a + b * sa_tb), 1e-5);
        // Perpendicular and opposite azimuths: cos(dphi) <= 0, only A remains.
        assert_close(
            oren_nayar(N, dir(60.0, 90.0), dir(30.0, 0.0), 0.5),
            c(30.0) * a,
            1e-5,
        );
        assert_close(
            oren_nayar(N, dir(60.0, 180.0), dir(30.0, 0.0), 0.5),
            c(30.0) * a,
            1e-5,
        );
        // Azimuth 60 deg apart: cos = 0.5; alpha = 20 (view), beta = 50 (light).
        let sa_tb = (20.0 * D2R).sin() * (50.0 * D2R).sin() / (c(50.0).powi(2) + 0.001).sqrt();
        let got = oren_nayar(N, dir(20.0, 60.0), dir(50.0, 0.0), 0.5);
        assert_close(got, c(50.0) * (a + b * 0.5 * sa_tb), 1e-5);
    }

    #[test]
    fn fact26_cook_torrance() {
        assert_eq!(cook_torrance_g(N, N, N), 1.0);
        let p = ModelParams::defaults(Model::CookTorrance);
        assert_eq!(p.shape.x, 0.09);
        assert_eq!(p.f0.truncate(), Vec3::new(1.0, 0.92, 0.23));
        // n = h = l = v: D = 1/m^2, G = 1, F = F0, so F0/m^2.
        let f0 = Vec3::new(0.9, 0.5, 0.1);
        let got = cook_torrance(N, N, N, 0.3, f0);
        for i in 0..3 {
            assert_close(got[i], f64::from(f0[i]) / 0.09, 1e-5);
        }
        // Mirror pair at 30 deg: h = n, (v,h) = cos30, G = 1, F = Schlick(cos30).
        let got = cook_torrance(N, dir(30.0, 180.0), dir(30.0, 0.0), 0.3, f0);
        let fs = 0.5 + 0.5 * (1.0 - c(30.0)).powi(5);
        assert_close(got.y, fs / 0.09 / c(30.0), 1e-5);
        // l = v at 40 deg: h = l, (n,h) = cos40, (v,h) = 1, G = min(1, 2cos^2 40) = 1.
        let m = 0.5f64;
        let tan2 = (40.0 * D2R).tan().powi(2);
        let d = (-tan2 / (m * m)).exp() / (m * m * c(40.0).powi(4));
        let got = cook_torrance(N, dir(40.0, 0.0), dir(40.0, 0.0), 0.5, f0);
        assert_close(got.x, 0.9 * d / c(40.0), 1e-5);
        // l = v at 80 deg: G = 2 cos^2 80 < 1 (masking).
        assert_close(
            cook_torrance_g(N, dir(80.0, 0.0), dir(80.0, 0.0)),
            2.0 * c(80.0).powi(2),
            1e-5,
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn fact26_g_in_unit_interval(
            tl in 0.0f64..90.0, pl in 0.0f64..360.0, tv in 0.0f64..90.0, pv in 0.0f64..360.0
        ) {
            let g = cook_torrance_g(N, dir(tv, pv), dir(tl, pl));
            prop_assert!((0.0..=1.0).contains(&g));
        }
    }

    fn frame(tn: f64, pn: f64, psi: f64) -> (Vec3, Vec3, Vec3) {
        let n = dir(tn, pn);
        let (t0, b0) = n.any_orthonormal_pair();
        let (s, c) = ((psi * D2R) as f32).sin_cos();
        let t = (t0 * c + b0 * s).normalize();
        (n, t, t.cross(n))
    }

    fn local(n: Vec3, t: Vec3, b: Vec3, theta: f64, phi: f64) -> Vec3 {
        let d = dir(theta, phi);
        (t * d.x + b * d.y + n * d.z).normalize()
    }

    #[test]
    fn fact27_ashikhmin_shirley() {
        assert!((ASHIKHMIN_SHIRLEY_DIFFUSE - 0.387508).abs() < 1e-6);
        let (cd, rs) = (Vec3::new(0.7, 0.1, 0.1), Vec3::splat(0.05));
        // l = v = n: D = sqrt((et+1)(eb+1)), F = R_s, I_s = D/(8pi) R_s; I_d with (1 - 1/32)^2.
        let got = ashikhmin_shirley(N, N, N, T, B, cd, rs, 10.0, 100.0);
        let pi = std::f64::consts::PI;
        let is = (11.0f64 * 101.0).sqrt() / (8.0 * pi) * 0.05;
        let id = 28.0 / (23.0 * pi) * 0.7 * 0.95 * (1.0 - 0.5f64.powi(5)).powi(2);
        assert_close(got.x, id + is, 1e-5);
        // l = v at 40 deg along t: h = l, exponent e_t; along b (phi = 90): exponent e_b.
        for (phi, e) in [(0.0, 10), (90.0, 100)] {
            let l = dir(40.0, phi);
            let got = ashikhmin_shirley(N, l, l, T, B, cd, rs, 10.0, 100.0);
            let d = (11.0f64 * 101.0).sqrt() * c(40.0).powi(e);
            let is = d / (8.0 * pi) * 0.05 / c(40.0);
            let id =
                28.0 / (23.0 * pi) * 0.7 * 0.95 * (1.0 - (1.0 - c(40.0) / 2.0).powi(5)).powi(2);
            assert_close(got.x, c(40.0) * (id + is), 1e-4);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Fact 27: e_t = e_b is invariant under rotating (t, b) about n; also the fibre
        /// model's e_t = e_b analogue, Ward k_t = k_b, equals Ward isotropic (13.10).
        #[test]
        fn isotropic_limits(
            tn in 0.0f64..180.0, pn in 0.0f64..360.0, psi in 0.0f64..360.0, rot in 0.0f64..360.0,
            tl in 0.0f64..89.0, pl in 0.0f64..360.0, tv in 0.0f64..89.0, pv in 0.0f64..360.0,
            e in 1.0f32..500.0,
        ) {
            let (n, t, b) = frame(tn, pn, psi);
            let (l, v) = (local(n, t, b, tl, pl), local(n, t, b, tv, pv));
            let (_, t2, b2) = frame(tn, pn, psi + rot);
            let (cd, rs) = (Vec3::new(0.7, 0.1, 0.1), Vec3::splat(0.2));
            let a = ashikhmin_shirley(n, v, l, t, b, cd, rs, e, e);
            let a2 = ashikhmin_shirley(n, v, l, t2, b2, cd, rs, e, e);
            prop_assert!((a - a2).abs().max_element() <= 1e-4 * a.max_element().max(1e-3));
            let w = ward_anisotropic(n, v, l, t, b, e * 0.1, e * 0.1);
            let wi = ward(n, v, l, e * 0.1);
            prop_assert!((w - wi).abs() <= 1e-4 * wi.max(1e-3), "{} vs {}", w, wi);
        }
    }

    #[test]
    fn specular_hand_values() {
        let p = 50.0f32;
        let cos10p = c(10.0).powi(50);
        // Phong: r at (30, 180), v at (20, 180): 10 deg apart.
        assert_close(phong(N, dir(20.0, 180.0), dir(30.0, 0.0), p), cos10p, 1e-4);
        // Blinn-Phong: l (30, 0), v (50, 180): h 10 deg from n.
        let (l, v) = (dir(30.0, 0.0), dir(50.0, 180.0));
        assert_close(blinn_phong(N, v, l, p), cos10p, 1e-4);
        // Ward: exp(-k tan^2 10).
        let tan2 = (10.0 * D2R).tan().powi(2);
        assert_close(ward(N, v, l, 25.0), (-25.0 * tan2).exp(), 1e-5);
        // Ward anisotropic: h in the t-n plane sees k_t only, in the b-n plane k_b only.
        assert_close(
            ward_anisotropic(N, v, l, T, B, 7.0, 70.0),
            (-7.0 * tan2).exp(),
            1e-5,
        );
        let (l2, v2) = (dir(30.0, 90.0), dir(50.0, 270.0));
        assert_close(
            ward_anisotropic(N, v2, l2, T, B, 7.0, 70.0),
            (-70.0 * tan2).exp(),
            1e-4,
        );
        // Fibre model: (l,t) = sin30; h = n gives (h,t) = 0; h 10 deg off n in the t-n plane.
        let a = anisotropic(dir(30.0, 180.0), l, T, p);
        assert_close(a.x, 0.75f64.sqrt(), 1e-6);
        assert_close(a.y, 1.0, 1e-6);
        assert_close(anisotropic(v, l, T, p).y, cos10p, 1e-4);
        // Minnaert: cos30^(1+k) (1 - cos50)^(1-k).
        let want = c(30.0).powf(1.3) * (1.0 - c(50.0)).powf(0.7);
        assert_close(minnaert(N, v, l, 0.3), want, 1e-5);
        // Rim: (1 + b - cos50)^p.
        assert_close(rim(N, v, 0.1, 3.0), (1.1 - c(50.0)).powi(3), 1e-5);
    }

    #[test]
    fn shade_model_composes_blinn_phong_with_attenuation() {
        // (13.15): k_a I_a + f_att I_l (k_d C max(nl,0) + k_s C_s max(nh,0)^p).
        let mut p = ModelParams::defaults(Model::BlinnPhong);
        for (k, x) in [
            ("al", 0.5),
            ("distance", 2.0),
            ("light-g", 0.5),
            ("light-b", 0.25),
        ] {
            p.set(k, x).unwrap();
        }
        let (l, v) = (dir(30.0, 0.0), dir(50.0, 180.0));
        let got = shade_model(&p, N, v, l, T, B);
        let il = [1.0, 0.5, 0.25];
        let cc = [0.7, 0.1, 0.1];
        for i in 0..3 {
            let want = 0.2 * cc[i] + 0.5 * il[i] * (0.8 * cc[i] * c(30.0) + 0.5 * c(10.0).powi(50));
            assert_close(got[i], want, 1e-4);
        }
        // Unknown model id: black.
        p.model.x = 99;
        assert_eq!(shade_model(&p, N, v, l, T, B), Vec3::ZERO);
    }

    /// Every arm of shade_model against a hand-computed value. The mirror geometry (l and v at
    /// 30 degrees either side of n, t in their plane) makes r = v and h = n, so each lobe has a
    /// closed form: Phong, Blinn-Phong, Ward (both), the anisotropic specular are 1, the
    /// normalized lobes (p+1)/(2 pi) and (p+8)/(8 pi), Cook-Torrance F(cos 30)/(m^2 cos 30)
    /// (D = 1/m^2, G = 1), Oren-Nayar cos 30 A (the B term needs cos(phi) > 0). Every weight
    /// differs (k_a, k_d, k_s, C, C_s, I_a, I_l, f_att = 1/3), so a `*` turned `+` anywhere in
    /// an arm, or a swapped weight, moves the result.
    #[test]
    fn every_arm_of_shade_model_matches_a_hand_value() {
        let (l, v) = (dir(30.0, 0.0), dir(30.0, 180.0));
        let c30 = c(30.0);
        for m in Model::ALL {
            let mut p = ModelParams::defaults(m);
            p.k = Vec4::new(0.15, 0.6, 0.35, p.k.w);
            p.surface = Vec4::new(0.7, 0.4, 0.2, 1.0);
            p.specular = Vec4::new(0.9, 0.8, 0.5, 1.0);
            p.ambient = Vec4::new(0.3, 0.2, 0.1, 1.0);
            p.light = Vec4::new(1.0, 0.8, 0.6, 1.0);
            // 1/(a_c + a_l d + a_q d^2) = 1/(1 + 0.5*2 + 0.25*4) = 1/3.
            p.atten = Vec4::new(1.0, 0.5, 0.25, 2.0);
            let (e, rough) = (f64::from(p.k.w), f64::from(p.shape.x));
            let (wrap, bias, power) = (
                f64::from(p.shape.y),
                f64::from(p.shape.z),
                f64::from(p.shape.w),
            );
            let pi = std::f64::consts::PI;
            // (diffuse factor, specular factor per channel) of I = k_d C f_d + k_s C_s f_s.
            let one = [1.0; 3];
            let (fd, fs): (f64, [f64; 3]) = match m {
                Model::Lambert => (c30, [0.0; 3]),
                Model::LambertWrap => ((c30 + wrap) / (1.0 + wrap), [0.0; 3]),
                Model::Phong | Model::BlinnPhong | Model::Ward | Model::WardAnisotropic => {
                    (c30, one)
                }
                Model::PhongNormalized => (c30, [(e + 1.0) / (2.0 * pi); 3]),
                Model::BlinnPhongNormalized => (c30, [(e + 8.0) / (8.0 * pi); 3]),
                Model::Minnaert => (
                    c30.powf(1.0 + rough) * (1.0 - c30).powf(1.0 - rough),
                    [0.0; 3],
                ),
                Model::LommelSeeliger => (0.5, [0.0; 3]),
                Model::Rim => (c30, [(1.0 + bias - c30).powf(power); 3]),
                // sqrt(1 - (l,t)^2) = cos 30; (1 - (h,t)^2)^(p/2) = 1.
                Model::Anisotropic => (c30, one),
                Model::OrenNayar => {
                    let s2 = rough * rough;
                    (c30 * (1.0 - 0.5 * s2 / (s2 + 0.33)), [0.0; 3])
                }
                Model::CookTorrance => {
                    let f0 = p.f0.truncate().as_dvec3();
                    let f = f0 + (glam::DVec3::ONE - f0) * (1.0 - c30).powi(5);
                    let ct = f / (rough * rough * c30);
                    (c30, ct.to_array())
                }
                // Their own closed forms (tested by value above): the arm only passes them on.
                Model::Strauss | Model::AshikhminShirley => (f64::NAN, [f64::NAN; 3]),
            };
            let got = shade_model(&p, N, v, l, T, B);
            let direct: [f64; 3] = match m {
                Model::Strauss => {
                    let s = &p.strauss;
                    strauss(
                        N,
                        v,
                        l,
                        p.surface.truncate(),
                        p.specular.truncate(),
                        s.x,
                        s.y,
                        s.z,
                    )
                    .as_dvec3()
                    .to_array()
                }
                Model::AshikhminShirley => ashikhmin_shirley(
                    N,
                    v,
                    l,
                    T,
                    B,
                    p.surface.truncate(),
                    p.f0.truncate(),
                    p.aniso.z,
                    p.aniso.w,
                )
                .as_dvec3()
                .to_array(),
                _ => std::array::from_fn(|i| {
                    0.6 * f64::from(p.surface[i]) * fd + 0.35 * f64::from(p.specular[i]) * fs[i]
                }),
            };
            for i in 0..3 {
                let want = 0.15 * f64::from(p.ambient[i]) + f64::from(p.light[i]) / 3.0 * direct[i];
                assert!(
                    close(f64::from(got[i]), want, 2e-4),
                    "{} channel {i}: {} vs {want}",
                    m.name(),
                    got[i]
                );
            }
        }
    }

    fn all_finite_nonneg(p: &ModelParams, n: Vec3, v: Vec3, l: Vec3, t: Vec3, b: Vec3) -> bool {
        let c = shade_model(p, n, v, l, t, b);
        c.is_finite() && c.min_element() >= -1e-6
    }

    #[test]
    fn degenerate_configurations_are_finite() {
        let h = dir(90.0, 0.0);
        let cases = [
            (N, N),
            (N, h),
            (h, N),
            (h, dir(90.0, 180.0)), // l = -v: no halfway vector
            (h, h),
            (dir(90.0, 90.0), h),
        ];
        for m in Model::ALL {
            for mut p in [ModelParams::defaults(m), ModelParams::defaults(m)] {
                for (v, l) in cases {
                    for (t, b) in [(T, B), (N, B), (Vec3::ZERO, Vec3::ZERO)] {
                        assert!(all_finite_nonneg(&p, N, v, l, t, b), "{}", m.name());
                    }
                }
                // Extremes of every range.
                for &(name, _, _, _) in PARAMS {
                    let (lo, hi) = p.range(name).unwrap();
                    for x in [lo, hi] {
                        p.set(name, x).unwrap();
                        for (v, l) in cases {
                            assert!(all_finite_nonneg(&p, N, v, l, T, B), "{} {name}", m.name());
                        }
                    }
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn no_nan_or_inf_on_the_hemisphere(
            tn in 0.0f64..180.0, pn in 0.0f64..360.0, psi in 0.0f64..360.0,
            tl in 0.0f64..=90.0, pl in 0.0f64..360.0, tv in 0.0f64..=90.0, pv in 0.0f64..360.0,
            u in proptest::collection::vec(0.0f32..=1.0, PARAMS.len()),
        ) {
            let (n, t, b) = frame(tn, pn, psi);
            let (l, v) = (local(n, t, b, tl, pl), local(n, t, b, tv, pv));
            for m in Model::ALL {
                let p = ModelParams::defaults(m);
                prop_assert!(all_finite_nonneg(&p, n, v, l, t, b), "{} defaults", m.name());
                // Random parameters anywhere in their ranges.
                let mut q = p;
                for (&(name, _, _, _), &f) in PARAMS.iter().zip(&u) {
                    let (lo, hi) = q.range(name).unwrap();
                    q.set(name, lo + (hi - lo) * f).unwrap();
                }
                prop_assert!(all_finite_nonneg(&q, n, v, l, t, b), "{} random", m.name());
            }
        }
    }

    #[test]
    fn model_names_round_trip() {
        assert_eq!(Model::NAMES.len(), 16);
        for (i, m) in Model::ALL.iter().enumerate() {
            assert_eq!(m.id(), i as u32);
            assert_eq!(Model::from_name(m.name()), Ok(*m));
            assert_eq!(Model::from_id(i as u32), Ok(*m));
            assert_eq!(ModelParams::defaults(*m).model(), Ok(*m));
        }
        assert_eq!(
            Model::from_name("Phong"),
            Err(LightingError::UnknownModel("Phong".into()))
        );
        assert_eq!(Model::from_id(16), Err(LightingError::UnknownModelId(16)));
    }

    #[test]
    fn params_settable_and_checked() {
        for m in Model::ALL {
            let mut p = ModelParams::defaults(m);
            for &(name, lo, hi, help) in PARAMS {
                assert!(!help.is_empty());
                let (a, b) = p.range(name).unwrap();
                assert!(a >= lo && b <= hi);
                let x = a + 0.37 * (b - a);
                p.set(name, x).unwrap();
                assert_eq!(p.get(name).unwrap(), x, "{name}");
                for bad in [
                    a - 1e-3 * (b - a).max(1.0),
                    b + 1e-3 * (b - a).max(1.0),
                    f32::NAN,
                ] {
                    assert!(matches!(
                        p.set(name, bad),
                        Err(LightingError::OutOfRange { .. })
                    ));
                }
                // The defaults themselves are in range.
                let d = ModelParams::defaults(m).get(name).unwrap();
                assert!(d >= a && d <= b, "{} default {name} = {d}", m.name());
            }
            p.set("f0", 0.25).unwrap();
            assert_eq!(p.f0.truncate(), Vec3::splat(0.25));
            assert_eq!(
                p.set("gloss", 1.0),
                Err(LightingError::UnknownParam("gloss".into()))
            );
            assert!(p.get("gloss").is_err());
        }
        assert_eq!(
            ModelParams::defaults(Model::CookTorrance).range("roughness"),
            Ok((0.01, 1.0))
        );
    }

    #[test]
    fn layout_is_std140() {
        use std::mem::{offset_of, size_of};
        assert_eq!(size_of::<ModelParams>(), 176);
        let offs = [
            offset_of!(ModelParams, model),
            offset_of!(ModelParams, surface),
            offset_of!(ModelParams, specular),
            offset_of!(ModelParams, ambient),
            offset_of!(ModelParams, light),
            offset_of!(ModelParams, k),
            offset_of!(ModelParams, shape),
            offset_of!(ModelParams, aniso),
            offset_of!(ModelParams, strauss),
            offset_of!(ModelParams, f0),
            offset_of!(ModelParams, atten),
        ];
        for (i, o) in offs.iter().enumerate() {
            assert_eq!(*o, 16 * i);
        }
        let p = ModelParams::defaults(Model::Ward);
        let bytes = bytemuck::bytes_of(&p);
        assert_eq!(&bytes[0..4], &6i32.to_ne_bytes());
        assert_eq!(&bytes[96..100], &25.0f32.to_ne_bytes());
    }

    /// The GLSL twin declares the same model ids, block members and functions.
    #[test]
    fn glsl_twin_matches() {
        let src = include_str!("../../../shaders-glsl/common/lighting.glsl");
        assert!(
            src.is_ascii() && !src.contains("#version") && src.contains("#ifndef LIGHTING_GLSL")
        );
        for m in Model::ALL {
            let def = format!(
                "#define MODEL_{} {}\n",
                m.name().to_uppercase().replace('-', "_"),
                m.id()
            );
            assert!(src.contains(&def), "{def}");
        }
        let members = [
            "ivec4 model;",
            "vec4 surface;",
            "vec4 specular;",
            "vec4 ambient;",
            "vec4 light;",
            "vec4 k;",
            "vec4 shape;",
            "vec4 aniso;",
            "vec4 strauss;",
            "vec4 f0;",
            "vec4 atten;",
        ];
        let body = &src[src.find("struct ModelParams").unwrap()..];
        let mut at = 0;
        for mem in members {
            let i = body[at..].find(mem).unwrap_or_else(|| panic!("{mem}"));
            at += i;
        }
        for f in [
            "float lambert(vec3 n, vec3 l)",
            "float lambert_wrap(vec3 n, vec3 l, float b)",
            "float phong(vec3 n, vec3 v, vec3 l, float p)",
            "float blinn_phong(vec3 n, vec3 v, vec3 l, float p)",
            "float phong_normalized(vec3 n, vec3 v, vec3 l, float p)",
            "float blinn_phong_normalized(vec3 n, vec3 v, vec3 l, float p)",
            "float ward(vec3 n, vec3 v, vec3 l, float k)",
            "float ward_anisotropic(vec3 n, vec3 v, vec3 l, vec3 t, vec3 b, float kt, float kb)",
            "float minnaert(vec3 n, vec3 v, vec3 l, float k)",
            "float lommel_seeliger(vec3 n, vec3 v, vec3 l)",
            "float rim(vec3 n, vec3 v, float bias, float power)",
            "float attenuation(float d, float ac, float al, float aq)",
            "float fresnel_linear(float cosTheta)",
            "float fresnel_inverse_pow5(float cosTheta)",
            "vec3 fresnel_schlick(vec3 f0, float cosTheta)",
            "float strauss_fresnel(float x)",
            "float strauss_shadow(float x)",
            "vec3 strauss(vec3 n, vec3 v, vec3 l, vec3 c, vec3 tint, float s, float m, float t)",
            "vec2 anisotropic(vec3 v, vec3 l, vec3 t, float p)",
            "vec2 oren_nayar_ab(float sigma)",
            "float oren_nayar(vec3 n, vec3 v, vec3 l, float sigma)",
            "float beckmann(float nh, float m)",
            "float cook_torrance_g(vec3 n, vec3 v, vec3 l)",
            "vec3 cook_torrance(vec3 n, vec3 v, vec3 l, float m, vec3 f0)",
            "vec3 ashikhmin_shirley(vec3 n, vec3 v, vec3 l, vec3 t, vec3 b, vec3 cd, vec3 rs,",
            "vec3 shade_model(ModelParams p, vec3 n, vec3 v, vec3 l, vec3 t, vec3 b)",
        ] {
            assert!(src.contains(f), "{f}");
        }
        assert_eq!(src.matches("ERRATUM").count(), 9);
    }
}
