//! `gooch` (19.3): Gooch shading for technical illustration, (19.1)–(19.2) with the book's
//! constants — surface c = 0.6 grey, α = β = 0.45 (so c_cool = (0.6, 0.6, 1.05) and
//! c_warm = (1.05, 1.05, 0.6)), highlight exponent 70 — n, l, v, h in eye space. The book's
//! formula weights the cool colour by (1 + n·l)/2, so the cool tone faces the light; Gooch et
//! al. (1998) do the opposite, `model=1998`. Values above 1 (c_cool's blue) are kept in a
//! float capture and clamp in an 8-bit one.
//!
//! The Vulkan code: the kit's mesh pass, the model chosen by a specialization constant, the
//! constants in a uniform block.
use super::{float, npr_scene, PAPER};
use crate::error::Result;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{MeshScene, SceneOptions, MESH_PARAMS};

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let (mesh, camera, light) = npr_scene(setup)?;
    let p = setup.params;
    let c = p.f32("surface");
    let material: [f32; 12] = [
        light.x,
        light.y,
        light.z,
        1.0,
        c,
        c,
        c,
        p.f32("spec-power"),
        p.f32("alpha"),
        p.f32("beta"),
        0.0,
        0.0,
    ];
    let opts = SceneOptions {
        specialization: vec![(0, u32::from(p.text("model") == "1998"))],
        clear: PAPER,
        ..SceneOptions::default()
    };
    Ok(Box::new(MeshScene::with_options(
        "gooch",
        setup,
        (&mesh).into(),
        camera,
        "ch19/gooch.frag",
        bytemuck::cast_slice(&material),
        None,
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "gooch",
    section: "19.3",
    description: "Gooch shading (19.1)-(19.2): cool and warm tones c + a(0,0,1), c + b(1,1,0) blended by n.l, plus the highlight; the book's weighting or the 1998 paper's",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        float("surface", 0.0, 1.0, "0.6", "the surface grey c"),
        float("alpha", 0.0, 1.0, "0.45", "the cool blue's weight alpha"),
        float("beta", 0.0, 1.0, "0.45", "the warm yellow's weight beta"),
        float("spec-power", 1.0, 512.0, "70", "the highlight's exponent"),
        ParamSpec {
            name: "model",
            kind: ParamKind::Choice(&["book", "1998"]),
            default: "book",
            help: "book: cool toward the light, as (19.1) is printed; 1998: warm toward the light (Gooch et al.)",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
