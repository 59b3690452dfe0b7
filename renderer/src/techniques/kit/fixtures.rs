//! Book fixtures several chapters use: the running example's torus (ch. 1) and the knot of 9.9
//! with their cameras (9.7-9.8), the object rotation every mesh technique animates with, and the
//! `mesh` / `texture` parameters that replace the built-in mesh or texture with the user's file.
use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{ParamKind, ParamSpec, Setup};
use crate::texture::Texture;
use glam::Mat4;

/// The running example's torus: tube radius 0.5, ring radius 1.5.
pub fn book_torus() -> Mesh {
    Mesh::torus(0.5, 1.5, 64, 32)
}

/// 9.8's camera: eye (3,3,3), 60°, near 0.5, far 15, z up.
pub fn torus_camera() -> Camera {
    Camera::book(3.0, 0.5, 15.0)
}

/// The book's knot: createKnot(1, 4, 120, 30).
pub fn book_knot() -> Mesh {
    Mesh::knot(1.0, 4.0, 120, 30)
}

/// 9.9's camera: eye (5,5,5), 60°, near 0.5, far 20, z up.
pub fn knot_camera() -> Camera {
    Camera::book(5.0, 0.5, 20.0)
}

pub const MESH_PARAM: ParamSpec = ParamSpec {
    name: "mesh",
    kind: ParamKind::Path,
    default: "",
    help: "OBJ file drawn instead of the built-in mesh",
};
pub const TEXTURE_PARAM: ParamSpec = ParamSpec {
    name: "texture",
    kind: ParamKind::Path,
    default: "",
    help: "image file used instead of the procedural fieldstone",
};
pub const MESH_TEXTURE_PARAMS: [ParamSpec; 2] = [MESH_PARAM, TEXTURE_PARAM];
pub const FRAME_PARAM: ParamSpec = ParamSpec {
    name: "frame",
    kind: ParamKind::Bool,
    default: "true",
    help: "centre and scale a --set mesh= OBJ to the built-in mesh's bounding sphere (false: raw coordinates)",
};
pub const UP_PARAM: ParamSpec = ParamSpec {
    name: "up",
    kind: ParamKind::Choice(&["y", "z"]),
    default: "y",
    help: "the OBJ's up axis: y (the OBJ convention; turned to the book's z up) or z",
};
/// `mesh` and how a loaded OBJ is placed: every technique with `mesh=` has all three.
pub const MESH_PARAMS: [ParamSpec; 3] = [MESH_PARAM, FRAME_PARAM, UP_PARAM];

/// The mesh a technique draws: `--set mesh=file.obj` replaces the built-in one. The OBJ is
/// turned z-up (`up=y`, the default) and framed like the built-in mesh: its bounding sphere
/// becomes the built-in's, so the technique's camera sees it whole and centred wherever its
/// file put it and whatever its units (`frame=false` keeps the file's coordinates).
pub fn mesh_or_obj(setup: &Setup, builtin: impl FnOnce() -> Mesh) -> Result<Mesh> {
    let path = setup.params.text("mesh");
    let mesh = if path.is_empty() {
        builtin()
    } else {
        let mut mesh = Mesh::from_obj(std::path::Path::new(path))?;
        if setup.params.text("up") == "y" {
            mesh.y_up_to_z_up();
        }
        if setup.params.bool("frame") {
            let (center, radius) = builtin().bounding_sphere();
            mesh.fit_to_sphere(center, radius);
        }
        mesh
    };
    mesh.validate()?;
    Ok(mesh)
}

/// The texture a technique samples: `--set texture=file` replaces the procedural fieldstone.
pub fn texture_or_file(setup: &Setup) -> Result<Texture> {
    let path = setup.params.text("texture");
    if path.is_empty() {
        let img = crate::texture::procedural::fieldstone(256, 256, 7);
        Texture::from_rgba8(setup.ctx, &img, true, "fieldstone")
    } else {
        Texture::load(setup.ctx, std::path::Path::new(path), true)
    }
}

/// The object's rotation at `time` seconds: 1 rad/s about x (as 9.12's rotateX(getTime())),
/// and 0.5 rad/s about z so every side comes into view.
pub fn model_at(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.5 * time) * Mat4::from_rotation_x(time)
}
