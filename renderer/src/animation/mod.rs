//! Animation (book ch. 12): 12.1 coordinate interpolation and 12.2 orientation interpolation
//! ([`interpolate`]: linear, Catmull–Rom and natural splines over key times; slerp and squad
//! on the shortest arc), 12.3 key-frame tracks and clips ([`track`]) and whole-mesh key frames
//! (morph targets, [`morph`]), 12.4 skeletal animation
//! with CPU linear-blend skinning and the GPU vertex layout ([`skeleton`], demo asset in
//! [`demo`]), 12.5 path following with look-at, tangent, rotation-minimizing and Frenet frames
//! ([`path`]).
pub mod demo;
pub mod interpolate;
pub mod morph;
pub mod path;
pub mod skeleton;
pub mod track;

pub use interpolate::{KeyError, PositionSpline, RotationKind, RotationSpline, SplineKind};
pub use path::{
    frenet_frames, parallel_transport_frames, Aim, CameraFrame, MovingFrame, PathCamera, PathError,
};
pub use skeleton::{
    skin, validate_skin, Bone, GpuSkinVertex, Skeleton, SkeletonError, SkinVertex, Transform,
};
pub use track::{BoneTracks, Clip, Interpolation, Keyframe, Track, Wrap};
