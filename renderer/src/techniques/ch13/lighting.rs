//! `lighting` (14.1, figs 14.1-14.6): the book's knot lit by one model of ch. 13, chosen by
//! `--set model=<name>` (the GLSL of common/lighting.glsl, twin of `renderer::lighting`), with the
//! model's own parameters settable. The Vulkan code: the mesh pass of the kit with a vertex stage
//! that passes the mesh's whole tangent frame in eye space (the anisotropic models need t and b);
//! one uniform block carries the model's parameters, and the model itself is a specialization
//! constant (a uniform that chooses a branch makes lavapipe recompile the shader every frame).
use super::{lighting_err, model_params};
use crate::error::Result;
use crate::lighting::models::{Model, ModelParams};
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{MeshScene, SceneOptions};
use glam::Vec4;

/// The uniform block of ch13/lighting.frag.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Shading {
    params: ModelParams,
    light_eye: Vec4,
}

fn create_lighting(setup: &Setup) -> Result<Box<dyn Technique>> {
    let model = Model::from_name(setup.params.text("model")).map_err(lighting_err)?;
    let params = model_params(model, setup.params)?;
    let mesh = crate::techniques::kit::book_knot();
    let camera = crate::techniques::kit::knot_camera();
    let light = camera.view() * Vec4::new(4.0, 6.0, 8.0, 1.0);
    let shading = Shading {
        params,
        light_eye: light,
    };
    Ok(Box::new(MeshScene::with_options(
        "lighting",
        setup,
        crate::techniques::kit::Geometry {
            vert: "ch13/lighting.vert",
            ..(&mesh).into()
        },
        camera,
        "ch13/lighting.frag",
        bytemuck::bytes_of(&shading),
        None,
        SceneOptions {
            // constant_id 0 of lighting.frag: the model id (see shade_model_id).
            specialization: vec![(0, model.id())],
            ..SceneOptions::default()
        },
    )?))
}

const fn model_param(name: &'static str, min: f64, max: f64, help: &'static str) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Float { min, max },
        default: "",
        help,
    }
}

/// `--set` names of the model parameters: exactly `renderer::lighting::models::PARAMS` (a
/// test checks the two lists agree); unset ones take the model's own default.
const LIGHTING_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "model",
        kind: ParamKind::Choice(&Model::NAMES),
        default: "blinn-phong",
        help: "the lighting model",
    },
    model_param("ka", 0.0, 1.0, "ambient weight k_a"),
    model_param("kd", 0.0, 1.0, "diffuse weight k_d"),
    model_param("ks", 0.0, 1.0, "specular weight k_s (k_rim for rim)"),
    model_param("p", 1.0, 10000.0, "specular exponent p"),
    model_param(
        "roughness",
        0.0,
        1000.0,
        "Ward k [0,1000], Minnaert k [0,1], Oren-Nayar sigma [0,10], Cook-Torrance m [0.01,1]",
    ),
    model_param("wrap", 0.0, 1.0, "wrap-around bias b (13.4)"),
    model_param("rim-bias", 0.0, 1.0, "rim bias b (13.13)"),
    model_param("rim-power", 0.1, 64.0, "rim sharpness p (13.13)"),
    model_param("kt", 0.0, 10000.0, "Ward anisotropic k_t (along t)"),
    model_param("kb", 0.0, 10000.0, "Ward anisotropic k_b (along b)"),
    model_param("et", 0.0, 10000.0, "Ashikhmin-Shirley e_t (along t)"),
    model_param("eb", 0.0, 10000.0, "Ashikhmin-Shirley e_b (along b)"),
    model_param("smoothness", 0.0, 1.0, "Strauss s (0 rough, 1 mirror)"),
    model_param("metalness", 0.0, 1.0, "Strauss m"),
    model_param("transparency", 0.0, 1.0, "Strauss t"),
    model_param("f0", 0.0, 1.0, "F0, all three channels"),
    model_param("f0-r", 0.0, 1.0, "F0 red"),
    model_param("f0-g", 0.0, 1.0, "F0 green"),
    model_param("f0-b", 0.0, 1.0, "F0 blue"),
    model_param("color-r", 0.0, 1.0, "surface colour C red"),
    model_param("color-g", 0.0, 1.0, "surface colour C green"),
    model_param("color-b", 0.0, 1.0, "surface colour C blue"),
    model_param("specular-r", 0.0, 1.0, "specular colour C_s red"),
    model_param("specular-g", 0.0, 1.0, "specular colour C_s green"),
    model_param("specular-b", 0.0, 1.0, "specular colour C_s blue"),
    model_param("ambient-r", 0.0, 1.0, "ambient colour I_a red"),
    model_param("ambient-g", 0.0, 1.0, "ambient colour I_a green"),
    model_param("ambient-b", 0.0, 1.0, "ambient colour I_a blue"),
    model_param("light-r", 0.0, 100.0, "light colour I_l red"),
    model_param("light-g", 0.0, 100.0, "light colour I_l green"),
    model_param("light-b", 0.0, 100.0, "light colour I_l blue"),
    model_param("ac", 0.0, 100.0, "constant attenuation a_c (13.14)"),
    model_param("al", 0.0, 100.0, "linear attenuation a_l"),
    model_param("aq", 0.0, 100.0, "quadratic attenuation a_q"),
    model_param("distance", 0.0, 10000.0, "light distance d"),
];

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "lighting",
    section: "14.1 (13.1-13.15)",
    description: "the book's knot lit by one lighting model of ch. 13 (--set model=...), each with its own parameters; time rotates it",
    params: LIGHTING_PARAMS,
    msaa: Msaa::Yes,
    features: &[],
    create: create_lighting,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lighting_params_are_exactly_the_model_params() {
        let specs: Vec<(&str, f32, f32)> = LIGHTING_PARAMS[1..]
            .iter()
            .map(|p| match p.kind {
                ParamKind::Float { min, max } => (p.name, min as f32, max as f32),
                _ => panic!("{} is not a number", p.name),
            })
            .collect();
        let models: Vec<(&str, f32, f32)> = crate::lighting::models::PARAMS
            .iter()
            .map(|&(n, a, b, _)| (n, a, b))
            .collect();
        assert_eq!(specs, models);
    }
}
