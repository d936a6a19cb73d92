//! Pure math and the truth: the scene, the camera, the lights, the planar
//! projection, silhouettes and clipping, and the CPU ray caster that says which
//! points are really in shadow. No GPU, no state, no UI.

pub mod area;
pub mod camera;
pub mod cascades;
pub mod clip;
pub mod depth_map;
pub mod large_scene;
pub mod light_frustum;
pub mod lights;
pub mod mesh;
pub mod model;
pub mod projection;
pub mod raycast;
pub mod reference;
pub mod scene;
pub mod silhouette;
pub mod sun;
pub mod visibility;
