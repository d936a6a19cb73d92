//! `scene.json`: what `shadowlab render --scene` writes, so anyone can recompute the
//! ground truth independently: the exact triangles drawn, the camera and the light.

use crate::course::lesson::State;
use crate::state::params::Value;
use crate::truth::area::{AreaLight, LightShape};
use crate::truth::reference::TruthMesh;
use crate::truth::scene::{Role, Scene};
use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct SceneJson {
    pub lesson: String,
    pub width: u32,
    pub height: u32,
    /// Column-major, wgpu clip space (depth 0..1).
    pub clip_from_world: [f32; 16],
    /// The first light's position (the point light, or the area light's centre).
    pub light_position: [f32; 3],
    /// Every active light, whole: what the truth is traced against (absent from
    /// files written before 2026-12-23).
    #[serde(default)]
    pub lights: Vec<LightJson>,
    /// The camera `clip_from_world` stands for, for a page that takes a camera's
    /// position and aim instead of a matrix (the three.js peers); absent for a
    /// projection without an eye, and from files written before 2026-12-24.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraJson>,
    pub meshes: Vec<MeshJson>,
}

/// A perspective camera: eye, a point it looks at, vertical field of view
/// (degrees), near and far plane distances.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct CameraJson {
    pub eye: [f32; 3],
    pub target: [f32; 3],
    pub fov_y_degrees: f32,
    pub near: f32,
    pub far: f32,
}

impl CameraJson {
    /// The camera of a perspective `clip_from_world` (wgpu's depth 0..1).
    pub fn from_clip(clip_from_world: Mat4) -> Option<Self> {
        let eye = crate::truth::camera::eye_of(clip_from_world)?;
        let inverse = clip_from_world.inverse();
        let (near, far) = (inverse.project_point3(Vec3::ZERO), inverse.project_point3(Vec3::Z));
        let forward = (far - near).try_normalize()?;
        // Clip y over view depth is 1 / tan(fov / 2): the length of the y row's
        // spatial part (the view's rotation keeps lengths).
        let row = Vec3::new(clip_from_world.x_axis.y, clip_from_world.y_axis.y, clip_from_world.z_axis.y);
        let fov = 2.0 * (1.0 / row.length()).atan();
        Some(Self {
            eye: eye.to_array(),
            target: (eye + forward * 10.0).to_array(),
            fov_y_degrees: fov.to_degrees(),
            near: (near - eye).dot(forward),
            far: (far - eye).dot(forward),
        })
    }
}

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct LightJson {
    /// "point", "disc", "square" or "directional" (the sun).
    pub kind: String,
    pub position: [f32; 3],
    /// The unit direction an area light faces (emits into); a point light's is the
    /// shadow map's axis toward the scene's centre, as for the area lights.
    pub facing: [f32; 3],
    /// The disc's diameter or the square's side, world units; 0 for a point.
    pub size: f32,
    /// A directional light's unit direction of travel (from the sun toward the
    /// ground); its `position` is then only a stand-in far along the opposite way.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f32; 3]>,
}

impl LightJson {
    fn point(position: Vec3, scene: &Scene) -> Self {
        let facing = crate::truth::area::facing_points(position, &scene_points(scene));
        Self {
            kind: "point".into(),
            position: position.to_array(),
            facing: facing.to_array(),
            size: 0.0,
            direction: None,
        }
    }

    /// The sun, shining along `-toward`.
    fn sun(toward: Vec3) -> Self {
        let light = crate::truth::area::SampledLight::sun(toward);
        let travel = -light.sun.unwrap_or(Vec3::Y);
        Self {
            kind: "directional".into(),
            position: light.light.position.to_array(),
            facing: travel.to_array(),
            size: 0.0,
            direction: Some(travel.to_array()),
        }
    }

    /// The light as the reference traces it: a sun, or an area light counted over
    /// [`crate::truth::area::REFERENCE_SAMPLES`] (a point is one sample).
    pub fn to_sampled(&self) -> crate::truth::area::SampledLight {
        use crate::truth::area::{SampledLight, REFERENCE_SAMPLES};
        match self.direction {
            Some(d) if self.kind == "directional" => SampledLight::sun(-Vec3::from_array(d)),
            _ => SampledLight::new(self.to_area(), REFERENCE_SAMPLES),
        }
    }

    fn area(a: AreaLight) -> Self {
        let kind = if a.size <= 0.0 {
            "point"
        } else {
            match a.shape {
                LightShape::Disc => "disc",
                LightShape::Square => "square",
            }
        };
        Self {
            kind: kind.into(),
            position: a.position.to_array(),
            facing: a.facing.to_array(),
            size: a.size,
            direction: None,
        }
    }

    /// The light as the area-light reference takes it (a point is size 0).
    pub fn to_area(&self) -> AreaLight {
        AreaLight {
            shape: if self.kind == "square" { LightShape::Square } else { LightShape::Disc },
            position: Vec3::from_array(self.position),
            facing: Vec3::from_array(self.facing),
            size: if self.kind == "point" { 0.0 } else { self.size },
        }
    }
}

fn scene_points(scene: &Scene) -> Vec<Vec3> {
    scene.meshes.iter().flat_map(|m| m.positions.iter().copied()).collect()
}

/// The lights a state's truth sees: the first light (a point, or the lesson's area
/// light) unless it is switched off (`light1-on=0`), and the second light where the
/// lesson has one switched on (`light2-on`, `light2`).
pub fn lights(state: &State, scene: &Scene) -> Vec<LightJson> {
    let mut out = Vec::new();
    if state.value("light1-on") != Some(Value::Bool(false)) {
        out.push(match (state.desc().sun, state.desc().area_light) {
            (Some(sun), _) => LightJson::sun(sun(state)),
            (None, Some(area)) => LightJson::area(area(state, scene)),
            (None, None) => LightJson::point(state.common.light, scene),
        });
    }
    if let (Some(Value::Bool(true)), Some(Value::Point(p))) =
        (state.value("light2-on"), state.value("light2"))
    {
        out.push(LightJson::point(p, scene));
    }
    out
}

#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct MeshJson {
    pub name: String,
    /// "receiver" or "occluder".
    pub role: String,
    pub positions: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
}

impl SceneJson {
    pub fn new(
        lesson: &str,
        scene: &Scene,
        clip_from_world: Mat4,
        light: Vec3,
        lights: Vec<LightJson>,
        (width, height): (u32, u32),
    ) -> Self {
        Self {
            lesson: lesson.into(),
            width,
            height,
            clip_from_world: clip_from_world.to_cols_array(),
            light_position: light.to_array(),
            lights,
            camera: CameraJson::from_clip(clip_from_world),
            meshes: scene
                .meshes
                .iter()
                .map(|m| MeshJson {
                    name: m.name.into(),
                    role: m.role.as_str().into(),
                    positions: m.positions.iter().map(|p| p.to_array()).collect(),
                    indices: m.indices.clone(),
                })
                .collect(),
        }
    }

    /// The triangles, for [`crate::truth::reference::Truth::compute`].
    pub fn truth_meshes(&self) -> Vec<TruthMesh> {
        self.meshes
            .iter()
            .map(|m| TruthMesh {
                role: if m.role == "receiver" { Role::Receiver } else { Role::Occluder },
                triangles: m
                    .indices
                    .chunks_exact(3)
                    .map(|t| [0, 1, 2].map(|k| Vec3::from_array(m.positions[t[k] as usize])))
                    .collect(),
            })
            .collect()
    }
}

/// `shadowlab render --glb FILE`: the scene of a `scene.json` as one GLB (glTF 2.0),
/// for a viewer or another renderer (the three.js models peer, `web/peers/models/`):
/// every mesh in world space under its own node, named as in `scene.json` with its
/// role in the mesh's `extras`; the camera as a perspective camera node at the
/// image's aspect; the first light as a `KHR_lights_punctual` light. glTF has no
/// area lights, and a point light's shadow in other renderers is a spot light's
/// (one shadow map, as here): a point light or an area light's centre becomes a
/// spot light along its `facing` whose cone holds every point of the scene, as the
/// shadow-maps lesson's frustum does; a sun stays a directional light.
pub fn scene_glb(scene: &SceneJson) -> Vec<u8> {
    use crate::truth::model::gltf::{document, pack, Primitive};
    let primitives: Vec<Primitive> = scene
        .meshes
        .iter()
        .map(|m| Primitive {
            positions: m.positions.iter().map(|p| Vec3::from_array(*p)).collect(),
            indices: Some(m.indices.clone()),
            mode: 4,
            matrix: Mat4::IDENTITY,
        })
        .collect();
    let (mut json, bin) = document(&primitives);
    for (i, m) in scene.meshes.iter().enumerate() {
        json["meshes"][i]["name"] = m.name.clone().into();
        json["meshes"][i]["extras"] = serde_json::json!({ "role": m.role });
        json["nodes"][i]["name"] = m.name.clone().into();
    }
    // glTF's cameras and lights look down their node's -Z, +Y up.
    let node_looking = |from: Vec3, along: Vec3| {
        let along = along.try_normalize().unwrap_or(-Vec3::Z);
        let up = if along.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
        Mat4::look_to_rh(from, along, up).inverse().to_cols_array()
    };
    let mut extra_nodes = Vec::new();
    if let Some(camera) = &scene.camera {
        let eye = Vec3::from_array(camera.eye);
        json["cameras"] = serde_json::json!([{ "type": "perspective", "perspective": {
            "yfov": camera.fov_y_degrees.to_radians(), "znear": camera.near, "zfar": camera.far,
            "aspectRatio": scene.width as f32 / scene.height.max(1) as f32 } }]);
        extra_nodes.push(serde_json::json!({ "name": "camera", "camera": 0,
            "matrix": node_looking(eye, Vec3::from_array(camera.target) - eye) }));
    }
    if let Some(light) = scene.lights.first() {
        let position = Vec3::from_array(light.position);
        let (kind, along) = match light.direction {
            Some(d) => ("directional", Vec3::from_array(d)),
            None => ("spot", Vec3::from_array(light.facing)),
        };
        let mut gltf_light = serde_json::json!({ "type": kind, "name": light.kind });
        if kind == "spot" {
            let axis = along.normalize_or_zero();
            let cone = scene
                .meshes
                .iter()
                .flat_map(|m| &m.positions)
                .filter_map(|p| (Vec3::from_array(*p) - position).try_normalize())
                .map(|d| d.dot(axis).clamp(-1.0, 1.0).acos())
                .fold(0.0f32, f32::max);
            // A sliver of margin at the rim, as the lesson's frustum has; glTF's
            // cone stops short of a half space.
            let outer = (cone * 1.02).clamp(1e-3, std::f32::consts::FRAC_PI_2 - 1e-3);
            gltf_light["spot"] = serde_json::json!({ "innerConeAngle": 0.0, "outerConeAngle": outer });
        }
        json["extensionsUsed"] = serde_json::json!(["KHR_lights_punctual"]);
        json["extensions"] = serde_json::json!({ "KHR_lights_punctual": { "lights": [gltf_light] } });
        extra_nodes.push(serde_json::json!({ "name": "light", "matrix": node_looking(position, along),
            "extensions": { "KHR_lights_punctual": { "light": 0 } } }));
    }
    let first = scene.meshes.len();
    let roots: Vec<serde_json::Value> = (first..first + extra_nodes.len()).map(Into::into).collect();
    if let Some(nodes) = json["nodes"].as_array_mut() {
        nodes.extend(extra_nodes);
    }
    if let Some(nodes) = json["scenes"][0]["nodes"].as_array_mut() {
        nodes.extend(roots);
    }
    pack(&json, &bin)
}
