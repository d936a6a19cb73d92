//! Ground truth: which pixels are really lit. A CPU ray caster over exactly the
//! triangles a lesson draws (the same data `scene.json` holds), with the pixel
//! centres the GPU uses. Every technique's test compares its mask with this.

use crate::area::{SampledLight, LIT_AT};
use crate::raycast::{Bvh, BvhBuild};
use crate::scene::{Role, Scene};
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
    /// The share of the light each pixel's point sees (0 or 1 for a point light;
    /// 0 for the background): what a soft mask is compared with ([`SoftStats`]).
    pub visibility: Vec<f32>,
}

/// Whether `light` is visible from `point` on a surface with geometric normal
/// `normal` (either orientation) seen from `viewer`: the shared shadow-ray test,
/// on the side of the surface the viewer sees.
pub fn light_visible(bvh: &Bvh, point: Vec3, normal: Vec3, viewer: Vec3, light: Vec3) -> bool {
    let n = crate::visibility::facing_viewer(normal, point, viewer);
    crate::visibility::light_reaches(bvh, point, n, light)
}

impl Truth {
    /// [`Truth::compute`] through a tracer made already (an area light's).
    pub fn trace(mut tracer: Tracer) -> Truth {
        while !tracer.done() {
            tracer.rows(u32::MAX);
        }
        tracer.finish()
    }

    /// Ray-trace a `width × height` image under the point light `light`. Pixel
    /// (i, j) has its centre at NDC x = (i + 0.5)/W·2 − 1, y = 1 − (j + 0.5)/H·2,
    /// exactly as the rasteriser samples.
    pub fn compute(
        meshes: &[TruthMesh],
        clip_from_world: Mat4,
        light: Vec3,
        width: u32,
        height: u32,
    ) -> Truth {
        Self::trace(Tracer::new(meshes, clip_from_world, SampledLight::point(light), width, height))
    }
}

/// The same ray tracing a few rows at a time (the overview's reference image and
/// the Shader tab's probe, on the web, without threads), its BVH built a slice at a
/// time first, so that a large model's build is spread over frames as the rows are.
/// `Truth::compute` is this run to the end, so the two give identical pixels.
pub struct Tracer {
    /// The BVH while it is built (with each triangle's mesh and each mesh's role);
    /// then `meshes`.
    building: Option<(BvhBuild, Vec<u16>, Vec<Role>)>,
    meshes: Option<MeshBvh>,
    world_from_clip: Mat4,
    light: SampledLight,
    width: u32,
    height: u32,
    pixels: Vec<PixelTruth>,
    visibility: Vec<f32>,
}

/// The meshes' triangles in one BVH, each knowing its mesh.
pub struct MeshBvh {
    pub bvh: Bvh,
    owner: Vec<u16>,
    roles: Vec<Role>,
}

impl MeshBvh {
    pub fn new(meshes: &[TruthMesh]) -> Self {
        let (build, owner, roles) = Self::parts(meshes);
        Self { bvh: build.finish(), owner, roles }
    }

    /// The BVH's build, not yet begun, and each triangle's mesh and each mesh's role.
    fn parts(meshes: &[TruthMesh]) -> (BvhBuild, Vec<u16>, Vec<Role>) {
        let mut triangles = Vec::new();
        let mut owner = Vec::new();
        for (k, mesh) in meshes.iter().enumerate() {
            triangles.extend_from_slice(&mesh.triangles);
            owner.extend(std::iter::repeat_n(k as u16, mesh.triangles.len()));
        }
        (BvhBuild::new(triangles), owner, meshes.iter().map(|m| m.role).collect())
    }

    /// The mesh a triangle of the BVH belongs to, and its role.
    pub fn mesh_of(&self, triangle: usize) -> (u16, Role) {
        let mesh = self.owner[triangle];
        (mesh, self.roles[mesh as usize])
    }
}

/// The triangles a step of the tracer's BVH build goes over per row asked for
/// ([`Tracer::rows`]; the probe asks for 4 rows a call, between its budget checks).
pub const BUILD_WORK_PER_ROW: usize = 16_384;

/// The share of [`Tracer::progress`] the BVH's build takes.
const BUILD_SHARE: f32 = 0.1;

impl Tracer {
    /// Trace `meshes` seen through `clip_from_world` under `light`: a point light
    /// ([`SampledLight::point`]) or an area light counted over its samples, where
    /// a pixel is lit when it sees at least half of it ([`LIT_AT`]).
    pub fn new(
        meshes: &[TruthMesh],
        clip_from_world: Mat4,
        light: SampledLight,
        width: u32,
        height: u32,
    ) -> Self {
        let n = (width * height) as usize;
        Self {
            building: Some(MeshBvh::parts(meshes)),
            meshes: None,
            world_from_clip: clip_from_world.inverse(),
            light,
            width,
            height,
            pixels: Vec::with_capacity(n),
            visibility: Vec::with_capacity(n),
        }
    }

    pub fn done(&self) -> bool {
        self.meshes.is_some() && self.pixels.len() >= (self.width * self.height) as usize
    }

    /// The share done, 0 to 1: the BVH's build its first tenth, the rows the rest.
    pub fn progress(&self) -> f32 {
        match &self.building {
            Some((build, ..)) => BUILD_SHARE * build.progress(),
            None => {
                BUILD_SHARE
                    + (1.0 - BUILD_SHARE) * self.pixels.len() as f32
                        / (self.width * self.height).max(1) as f32
            }
        }
    }

    /// Trace up to `count` more rows; while the BVH is being built, build about as
    /// much of it instead.
    pub fn rows(&mut self, count: u32) {
        if let Some((build, ..)) = &mut self.building {
            if !build.step(BUILD_WORK_PER_ROW.saturating_mul(count as usize)) {
                return;
            }
            if let Some((build, owner, roles)) = self.building.take() {
                self.meshes = Some(MeshBvh { bvh: build.finish(), owner, roles });
            }
            return;
        }
        let Some(meshes) = &self.meshes else { return };
        let first = self.pixels.len() as u32 / self.width.max(1);
        for j in first..first.saturating_add(count).min(self.height) {
            for i in 0..self.width {
                let bvh = &meshes.bvh;
                let (pixel, visibility) =
                    match first_hit(bvh, self.world_from_clip, i, j, self.width, self.height) {
                        None => (PixelTruth { mesh: None, role: None, lit: false }, 0.0),
                        Some(hit) => {
                            let (mesh, role) = meshes.mesh_of(hit.triangle);
                            let v = self.light.visibility(bvh, hit.point, hit.normal, hit.viewer);
                            (PixelTruth { mesh: Some(mesh), role: Some(role), lit: v >= LIT_AT }, v)
                        }
                    };
                self.pixels.push(pixel);
                self.visibility.push(visibility);
            }
        }
    }

    pub fn finish(self) -> Truth {
        Truth { width: self.width, height: self.height, pixels: self.pixels, visibility: self.visibility }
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
/// x = (i + 0.5)/W·2 − 1, y = 1 − (j + 0.5)/H·2) against `bvh`: the reference's
/// primary ray.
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

/// A soft mask (R = the visibility the technique drew, 0..255; A > 0 where covered)
/// against the area light's truth, over the pixels whose true surface has role `only`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SoftStats {
    /// Pixels compared (covered in both).
    pub covered: usize,
    /// Mean |drawn − true| visibility over them.
    pub mean_error: f64,
    /// Pixels in the true penumbra (0 < truth < 1), and the mean error there.
    pub penumbra: usize,
    pub penumbra_error: f64,
    /// The mean signed error there (drawn − true): below 0 too dark, above too light.
    pub penumbra_bias: f64,
    /// True umbra (truth 0) pixels, and the share of them drawn lit (≥ 0.5) or
    /// brighter than 0.2 (light bleeding).
    pub umbra: usize,
    pub umbra_lit: f64,
    pub umbra_bright: f64,
    /// Fully lit (truth 1) pixels, and the share of them drawn dark (< 0.5).
    pub lit: usize,
    pub lit_dark: f64,
}

/// A truth sample counts as umbra or fully lit within this much (one sample in
/// 1 024 is 0.001).
const SURE: f32 = 1e-4;

impl SoftStats {
    pub fn compare(mask_rgba: &[u8], truth: &Truth, only: Option<Role>) -> SoftStats {
        assert_eq!(mask_rgba.len(), truth.pixels.len() * 4, "mask and truth differ in size");
        let mut s = SoftStats::default();
        let mut pen_bias = 0.0;
        let (mut err, mut pen_err, mut umbra_lit, mut umbra_bright, mut lit_dark) = (0.0, 0.0, 0, 0, 0);
        for ((px, t), &v) in mask_rgba.chunks_exact(4).zip(&truth.pixels).zip(&truth.visibility) {
            if px[3] == 0 || t.role.is_none() || (only.is_some() && t.role != only) {
                continue;
            }
            let drawn = px[0] as f32 / 255.0;
            let e = (drawn - v).abs() as f64;
            s.covered += 1;
            err += e;
            if v <= SURE {
                s.umbra += 1;
                umbra_lit += (drawn >= 0.5) as usize;
                umbra_bright += (drawn > 0.2) as usize;
            } else if v >= 1.0 - SURE {
                s.lit += 1;
                lit_dark += (drawn < 0.5) as usize;
            } else {
                s.penumbra += 1;
                pen_err += e;
                pen_bias += (drawn - v) as f64;
            }
        }
        let share = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
        s.mean_error = if s.covered == 0 { 0.0 } else { err / s.covered as f64 };
        s.penumbra_error = if s.penumbra == 0 { 0.0 } else { pen_err / s.penumbra as f64 };
        s.penumbra_bias = if s.penumbra == 0 { 0.0 } else { pen_bias / s.penumbra as f64 };
        s.umbra_lit = share(umbra_lit, s.umbra);
        s.umbra_bright = share(umbra_bright, s.umbra);
        s.lit_dark = share(lit_dark, s.lit);
        s
    }
}

/// The signed error as an image: drawn too dark in red, too light in blue, by how
/// much; agreement in the truth's grey; the background black.
pub fn soft_heatmap(mask_rgba: &[u8], truth: &Truth) -> Vec<u8> {
    mask_rgba
        .chunks_exact(4)
        .zip(&truth.pixels)
        .zip(&truth.visibility)
        .flat_map(|((px, t), &v)| {
            if px[3] == 0 || t.role.is_none() {
                return [0, 0, 0, 255];
            }
            let d = px[0] as f32 / 255.0 - v;
            let grey = (40.0 + v * 100.0) as u8;
            let k = (d.abs() * 2.0).min(1.0);
            let mix = |a: u8, b: u8| (a as f32 + (b as f32 - a as f32) * k) as u8;
            if d < -0.02 {
                [mix(grey, 255), mix(grey, 40), mix(grey, 40), 255]
            } else if d > 0.02 {
                [mix(grey, 40), mix(grey, 120), mix(grey, 255), 255]
            } else {
                [grey, grey, grey, 255]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ReceiverDesc;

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

    #[test]
    fn stats_split_umbra_penumbra_and_lit() {
        let px = |role, lit| PixelTruth { mesh: Some(0), role: Some(role), lit };
        let truth = Truth {
            width: 4,
            height: 1,
            pixels: vec![
                px(Role::Receiver, false),
                px(Role::Receiver, true),
                px(Role::Receiver, true),
                PixelTruth { mesh: None, role: None, lit: false },
            ],
            visibility: vec![0.0, 0.5, 1.0, 0.0],
        };
        let mask = [255, 0, 0, 255, 128, 0, 0, 255, 0, 0, 0, 255, 255, 0, 0, 255];
        let s = SoftStats::compare(&mask, &truth, Some(Role::Receiver));
        assert_eq!((s.covered, s.umbra, s.penumbra, s.lit), (3, 1, 1, 1));
        assert_eq!((s.umbra_lit, s.umbra_bright, s.lit_dark), (1.0, 1.0, 1.0));
        assert!((s.penumbra_error - (128.0 / 255.0 - 0.5)).abs() < 1e-6);
        assert!((s.mean_error - (1.0 + 1.0 + (128.0 / 255.0 - 0.5)) / 3.0).abs() < 1e-6);
    }
}
