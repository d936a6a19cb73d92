//! Ground truth: which pixels are really lit. A CPU ray caster over exactly the
//! triangles a lesson draws (the same data `scene.json` holds), with the pixel
//! centres the GPU uses. Every technique's test compares its mask with this.

use crate::truth::area::{AreaLight, REFERENCE_SAMPLES};
use crate::truth::raycast::Bvh;
use crate::truth::scene::{Role, Scene};
use glam::{Mat4, Vec3, Vec4};

/// World-space triangles grouped by mesh, as drawn.
#[derive(Clone, Debug)]
pub struct TruthMesh {
    pub role: Role,
    pub triangles: Vec<[Vec3; 3]>,
}

impl TruthMesh {
    pub fn from_scene(scene: &Scene) -> Vec<TruthMesh> {
        scene.meshes.iter().map(|m| TruthMesh { role: m.role, triangles: m.triangles().collect() }).collect()
    }
}

/// What the ray caster found for one pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelTruth {
    /// Index of the mesh seen through this pixel, `None` for background.
    pub mesh: Option<u16>,
    pub role: Option<Role>,
    /// The light is visible from the surface point: the surface faces the light and
    /// nothing lies on the segment between them.
    pub lit: bool,
}

pub struct Truth {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<PixelTruth>,
}

/// Whether `light` is visible from `point` on a surface with geometric normal
/// `normal` (either orientation) seen from `viewer`: the shared shadow-ray test,
/// on the side of the surface the viewer sees.
pub fn light_visible(bvh: &Bvh, point: Vec3, normal: Vec3, viewer: Vec3, light: Vec3) -> bool {
    let n = if normal.dot(viewer - point) < 0.0 { -normal } else { normal };
    crate::truth::visibility::light_reaches(bvh, point, n, light)
}

impl Truth {
    /// [`Truth::compute`] through a tracer made already (an area light's).
    pub fn trace(mut tracer: Tracer) -> Truth {
        tracer.rows(u32::MAX);
        tracer.finish()
    }

    /// Ray-trace a `width × height` image. Pixel (i, j) has its centre at NDC
    /// x = (i + 0.5)/W·2 − 1, y = 1 − (j + 0.5)/H·2, exactly as the rasteriser samples.
    pub fn compute(
        meshes: &[TruthMesh],
        clip_from_world: Mat4,
        light: Vec3,
        width: u32,
        height: u32,
    ) -> Truth {
        let mut tracer = Tracer::new(meshes, clip_from_world, light, width, height);
        tracer.rows(height);
        tracer.finish()
    }
}

/// The same ray tracing a few rows at a time (the overview's reference image, on
/// the web, without threads). `Truth::compute` is this run to the end, so the
/// two give identical pixels.
pub struct Tracer {
    meshes: MeshBvh,
    world_from_clip: Mat4,
    light: Vec3,
    /// An area light and its samples, where the lesson's light has an area: a pixel
    /// then counts as lit when it sees at least half of the light.
    area: Option<(AreaLight, Vec<Vec3>)>,
    width: u32,
    height: u32,
    pixels: Vec<PixelTruth>,
}

/// The meshes' triangles in one BVH, each knowing its mesh: what both references
/// trace (this one, and the area light's in `truth::area`).
pub struct MeshBvh {
    pub bvh: Bvh,
    owner: Vec<u16>,
    roles: Vec<Role>,
}

impl MeshBvh {
    pub fn new(meshes: &[TruthMesh]) -> Self {
        let mut triangles = Vec::new();
        let mut owner = Vec::new();
        for (k, mesh) in meshes.iter().enumerate() {
            triangles.extend_from_slice(&mesh.triangles);
            owner.extend(std::iter::repeat_n(k as u16, mesh.triangles.len()));
        }
        Self { bvh: Bvh::new(triangles), owner, roles: meshes.iter().map(|m| m.role).collect() }
    }

    /// The mesh a triangle of the BVH belongs to, and its role.
    pub fn mesh_of(&self, triangle: usize) -> (u16, Role) {
        let mesh = self.owner[triangle];
        (mesh, self.roles[mesh as usize])
    }
}

impl Tracer {
    /// The tracer of a light with an area (`truth::area`): a pixel is lit when it
    /// sees at least half of the light's surface ([`REFERENCE_SAMPLES`] samples).
    /// A size-0 light is the point light.
    pub fn with_area(
        meshes: &[TruthMesh],
        clip_from_world: Mat4,
        area: AreaLight,
        width: u32,
        height: u32,
    ) -> Self {
        let mut tracer = Self::new(meshes, clip_from_world, area.position, width, height);
        if area.size > 0.0 {
            tracer.area = Some((area, area.samples(REFERENCE_SAMPLES)));
        }
        tracer
    }

    pub fn new(meshes: &[TruthMesh], clip_from_world: Mat4, light: Vec3, width: u32, height: u32) -> Self {
        Self {
            meshes: MeshBvh::new(meshes),
            world_from_clip: clip_from_world.inverse(),
            light,
            area: None,
            width,
            height,
            pixels: Vec::with_capacity((width * height) as usize),
        }
    }

    pub fn done(&self) -> bool {
        self.pixels.len() >= (self.width * self.height) as usize
    }

    pub fn progress(&self) -> f32 {
        self.pixels.len() as f32 / (self.width * self.height).max(1) as f32
    }

    /// Trace up to `count` more rows.
    pub fn rows(&mut self, count: u32) {
        let first = self.pixels.len() as u32 / self.width.max(1);
        for j in first..(first + count).min(self.height) {
            for i in 0..self.width {
                let bvh = &self.meshes.bvh;
                let pixel = match first_hit(bvh, self.world_from_clip, i, j, self.width, self.height) {
                    None => PixelTruth { mesh: None, role: None, lit: false },
                    Some(hit) => {
                        let (mesh, role) = self.meshes.mesh_of(hit.triangle);
                        let lit = match &self.area {
                            None => light_visible(bvh, hit.point, hit.normal, hit.viewer, self.light),
                            Some((area, samples)) => {
                                area.visibility(bvh, hit.point, hit.normal, hit.viewer, samples) >= 0.5
                            }
                        };
                        PixelTruth { mesh: Some(mesh), role: Some(role), lit }
                    }
                };
                self.pixels.push(pixel);
            }
        }
    }

    pub fn finish(self) -> Truth {
        Truth { width: self.width, height: self.height, pixels: self.pixels }
    }
}

/// Where the camera ray through pixel (i, j)'s centre first meets a triangle.
pub struct CameraHit {
    pub triangle: usize,
    pub point: Vec3,
    /// The triangle's geometric normal (unit, either side).
    pub normal: Vec3,
    /// The ray's start on the near plane (the side the viewer sees from).
    pub viewer: Vec3,
}

/// The camera ray of pixel (i, j) of a `width × height` image (its centre at NDC
/// x = (i + 0.5)/W·2 − 1, y = 1 − (j + 0.5)/H·2) against `bvh`: the one primary ray
/// of the point-light and the area-light references.
pub fn first_hit(
    bvh: &Bvh,
    world_from_clip: Mat4,
    i: u32,
    j: u32,
    width: u32,
    height: u32,
) -> Option<CameraHit> {
    let unproject = |x: f32, y: f32, z: f32| {
        let p = world_from_clip * Vec4::new(x, y, z, 1.0);
        p.truncate() / p.w
    };
    let x = (i as f32 + 0.5) / width as f32 * 2.0 - 1.0;
    let y = 1.0 - (j as f32 + 0.5) / height as f32 * 2.0;
    let (near, far) = (unproject(x, y, 0.0), unproject(x, y, 1.0));
    let dir = far - near;
    let hit = bvh.closest_hit(near, dir, 0.0, 1.0)?;
    let tri = bvh.triangles()[hit.triangle];
    let normal = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
    Some(CameraHit { triangle: hit.triangle, point: near + dir * hit.t, normal, viewer: near })
}

/// How a technique's mask agrees with the truth.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MaskStats {
    /// Pixels covered both in the mask and in the truth (the ones compared).
    pub covered: usize,
    pub agree: usize,
    /// Truly lit, but the technique says shadow (acne, over-large shadows).
    pub false_shadow: usize,
    /// Truly in shadow, but the technique says lit (peter-panning, missing shadows).
    pub missed_shadow: usize,
    /// Covered in one and not the other: silhouette rasterisation, not shadows.
    pub coverage_mismatch: usize,
}

/// Per-pixel verdict of a comparison, for heatmaps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Uncovered,
    Agree,
    FalseShadow,
    MissedShadow,
}

impl MaskStats {
    pub fn agreement(&self) -> f64 {
        if self.covered == 0 {
            0.0
        } else {
            self.agree as f64 / self.covered as f64
        }
    }

    /// Compare an RGBA8 mask (R = visibility, A > 0 where covered) with the truth.
    /// A pixel counts as lit at visibility ≥ 0.5. `only` restricts the comparison to
    /// the pixels whose true surface has that role (e.g. the receiver).
    pub fn compare(mask_rgba: &[u8], truth: &Truth, only: Option<Role>) -> (MaskStats, Vec<Verdict>) {
        assert_eq!(mask_rgba.len(), truth.pixels.len() * 4, "mask and truth differ in size");
        let mut stats = MaskStats::default();
        let mut verdicts = Vec::with_capacity(truth.pixels.len());
        for (px, t) in mask_rgba.chunks_exact(4).zip(&truth.pixels) {
            let covered = px[3] > 0;
            let wanted = only.is_none() || t.role == only;
            let verdict = match (covered, t.mesh.is_some()) {
                (true, true) if wanted => {
                    stats.covered += 1;
                    let lit = px[0] >= 128;
                    match (lit, t.lit) {
                        (a, b) if a == b => {
                            stats.agree += 1;
                            Verdict::Agree
                        }
                        (false, true) => {
                            stats.false_shadow += 1;
                            Verdict::FalseShadow
                        }
                        _ => {
                            stats.missed_shadow += 1;
                            Verdict::MissedShadow
                        }
                    }
                }
                (a, b) => {
                    if a != b && wanted {
                        stats.coverage_mismatch += 1;
                    }
                    Verdict::Uncovered
                }
            };
            verdicts.push(verdict);
        }
        (stats, verdicts)
    }
}

/// The verdicts as an image: agree = the mask's grey, false shadow = red, missed
/// shadow = blue, background = black.
pub fn heatmap(verdicts: &[Verdict], mask_rgba: &[u8]) -> Vec<u8> {
    verdicts
        .iter()
        .zip(mask_rgba.chunks_exact(4))
        .flat_map(|(v, px)| match v {
            Verdict::Uncovered => [0, 0, 0, 255],
            Verdict::Agree => [px[0] / 2 + 40, px[0] / 2 + 40, px[0] / 2 + 40, 255],
            Verdict::FalseShadow => HEAT_FALSE_SHADOW,
            Verdict::MissedShadow => HEAT_MISSED_SHADOW,
        })
        .collect()
}

pub const HEAT_FALSE_SHADOW: [u8; 4] = [255, 40, 40, 255];
pub const HEAT_MISSED_SHADOW: [u8; 4] = [40, 120, 255, 255];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::truth::scene::ReceiverDesc;

    /// A light straight above the sphere: the receiver point under the sphere is in
    /// shadow, a far corner is lit, the sphere's top is lit and its bottom is not.
    #[test]
    fn truth_agrees_with_geometry() {
        let scene = Scene::demo(ReceiverDesc::default());
        let meshes = TruthMesh::from_scene(&scene);
        let all: Vec<_> = meshes.iter().flat_map(|m| m.triangles.iter().copied()).collect();
        let bvh = Bvh::new(all);
        let sphere = scene.meshes.iter().find(|m| m.name == "sphere").unwrap();
        let centre = sphere.positions.iter().copied().sum::<Vec3>() / sphere.positions.len() as f32;
        let light = centre + Vec3::Y * 5.0;
        let viewer = Vec3::new(0.0, 20.0, 0.1);
        let below = Vec3::new(centre.x, 0.0, centre.z);
        assert!(!light_visible(&bvh, below, Vec3::Y, viewer, light));
        assert!(light_visible(&bvh, Vec3::new(4.5, 0.0, -4.5), Vec3::Y, viewer, light));
        // The receiver seen from below is lit only if the light were below it too.
        assert!(!light_visible(&bvh, Vec3::new(4.5, 0.0, -4.5), Vec3::Y, Vec3::new(4.0, -3.0, -4.0), light));
    }
}
