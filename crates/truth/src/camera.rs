//! The orbit camera: drag to orbit, wheel to zoom. Pure math (glam), wgpu clip space
//! (right-handed world, depth 0..1).

use glam::{Mat4, Vec3};

/// The eye of a perspective `clip_from_world`: the one point whose clip x, y and w
/// are all zero. `None` for a projection without one (orthographic).
pub fn eye_of(clip_from_world: Mat4) -> Option<Vec3> {
    let row = |r: usize| {
        glam::Vec4::new(
            clip_from_world.x_axis[r],
            clip_from_world.y_axis[r],
            clip_from_world.z_axis[r],
            clip_from_world.w_axis[r],
        )
    };
    let rows = [row(0), row(1), row(3)];
    let a = glam::Mat3::from_cols(rows[0].truncate(), rows[1].truncate(), rows[2].truncate()).transpose();
    if a.determinant().abs() < 1e-12 {
        return None;
    }
    let eye = a.inverse() * -Vec3::new(rows[0].w, rows[1].w, rows[2].w);
    eye.is_finite().then_some(eye)
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    /// Angle around +Y, radians; 0 looks from +Z.
    pub yaw: f32,
    /// Elevation above the XZ plane, radians.
    pub pitch: f32,
    pub distance: f32,
    pub fov_y: f32,
}

pub const MIN_DISTANCE: f32 = 2.0;
pub const MAX_DISTANCE: f32 = 60.0;
const MAX_PITCH: f32 = 1.55; // just short of straight down, where look_at degenerates
const MIN_PITCH: f32 = -1.2;
pub const NEAR: f32 = 0.05;
const FAR: f32 = 200.0;

impl Default for OrbitCamera {
    fn default() -> Self {
        Self::looking_at(Vec3::new(5.5, 6.0, 9.0), Vec3::new(0.0, 0.7, 0.0))
    }
}

impl OrbitCamera {
    /// A camera at `eye` looking at `target`; `None` when they coincide.
    pub fn from_eye(eye: Vec3, target: Vec3) -> Option<Self> {
        let offset = eye - target;
        let distance = offset.length();
        // NaN distances fail this too.
        if distance.is_nan() || distance <= 1e-4 || !eye.is_finite() {
            return None;
        }
        Some(Self::looking_at(eye, target))
    }

    /// [`OrbitCamera::from_eye`] for points known to differ.
    fn looking_at(eye: Vec3, target: Vec3) -> Self {
        let offset = eye - target;
        let distance = offset.length();
        let mut camera = Self {
            target,
            yaw: offset.x.atan2(offset.z),
            pitch: (offset.y / distance).asin(),
            distance,
            fov_y: 45f32.to_radians(),
        };
        camera.clamp();
        camera
    }

    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + Vec3::new(sy * cp, sp, cy * cp) * self.distance
    }

    /// The vertical field of view for an image of `aspect`: `fov_y` from square to
    /// wide, and on a portrait image (a phone held upright) wider, so that it shows
    /// as much of the scene across as a square one would (up to 110°).
    pub fn fov_for(&self, aspect: f32) -> f32 {
        if aspect >= 1.0 || !aspect.is_finite() {
            return self.fov_y;
        }
        let half = ((self.fov_y * 0.5).tan() / aspect.max(1e-3)).atan();
        (2.0 * half).min(110f32.to_radians())
    }

    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let clip_from_view = Mat4::perspective_rh(self.fov_for(aspect), aspect.max(1e-3), NEAR, FAR);
        clip_from_view * Mat4::look_at_rh(self.eye(), self.target, Vec3::Y)
    }

    /// The same view with the far plane at infinity (the same pixels, other depths):
    /// shadow volumes extruded to infinity stay inside it.
    pub fn clip_from_world_infinite(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_infinite_rh(self.fov_for(aspect), aspect.max(1e-3), NEAR)
            * Mat4::look_at_rh(self.eye(), self.target, Vec3::Y)
    }

    /// Drag by (dx, dy) in radians.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx;
        self.pitch += dy;
        self.clamp();
    }

    /// Multiply the distance by `factor` (> 1 moves away).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance *= factor;
            self.clamp();
        }
    }

    /// Where `p` appears in a view of aspect `aspect`, as a fraction of the view
    /// (0,0 top left, 1,1 bottom right); `None` when it is behind the eye.
    pub fn project(&self, p: Vec3, aspect: f32) -> Option<glam::Vec2> {
        let clip = self.clip_from_world(aspect) * p.extend(1.0);
        if clip.w <= NEAR {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(glam::Vec2::new(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5))
    }

    /// The ray from the eye through the view's point `at` (fractions as in
    /// [`OrbitCamera::project`]): origin and unit direction.
    pub fn ray(&self, at: glam::Vec2, aspect: f32) -> (Vec3, Vec3) {
        let inverse = self.clip_from_world(aspect).inverse();
        let ndc = glam::Vec2::new(at.x * 2.0 - 1.0, 1.0 - at.y * 2.0);
        let near = inverse.project_point3(ndc.extend(0.0));
        let far = inverse.project_point3(ndc.extend(1.0));
        (self.eye(), (far - near).normalize())
    }

    /// Where the ray through `at` meets the horizontal plane y = `height`, within
    /// `reach` of the origin along x and z: how a light is dragged across the
    /// view at its height. `None` when the ray runs away from the plane or along it.
    pub fn point_at_height(&self, at: glam::Vec2, aspect: f32, height: f32, reach: f32) -> Option<Vec3> {
        let (origin, dir) = self.ray(at, aspect);
        if dir.y.abs() < 1e-4 {
            return None;
        }
        let t = (height - origin.y) / dir.y;
        if !(t > 0.0 && t.is_finite()) {
            return None;
        }
        let p = origin + dir * t;
        Some(Vec3::new(p.x.clamp(-reach, reach), height, p.z.clamp(-reach, reach)))
    }

    fn clamp(&mut self) {
        self.pitch = self.pitch.clamp(MIN_PITCH, MAX_PITCH);
        self.distance = self.distance.clamp(MIN_DISTANCE, MAX_DISTANCE);
        self.yaw = self.yaw.rem_euclid(std::f32::consts::TAU);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_eye_of_a_projection_is_the_camera_s() {
        let camera = OrbitCamera::from_eye(Vec3::new(3.0, 4.0, -5.0), Vec3::new(0.5, 0.0, 1.0)).unwrap();
        let eye = eye_of(camera.clip_from_world(1.7)).unwrap();
        assert!((eye - camera.eye()).length() < 1e-3, "{eye} vs {}", camera.eye());
        assert_eq!(eye_of(Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, 0.1, 10.0)), None);
    }

    #[test]
    fn from_eye_round_trips() {
        let eye = Vec3::new(3.0, 4.0, -5.0);
        let camera = OrbitCamera::from_eye(eye, Vec3::ZERO).unwrap();
        assert!((camera.eye() - eye).length() < 1e-4);
        assert!(OrbitCamera::from_eye(Vec3::ONE, Vec3::ONE).is_none());
    }

    #[test]
    fn target_projects_to_the_centre_in_depth_range() {
        let camera = OrbitCamera::default();
        let clip = camera.clip_from_world(16.0 / 9.0) * camera.target.extend(1.0);
        let ndc = clip.truncate() / clip.w;
        assert!(ndc.x.abs() < 1e-5 && ndc.y.abs() < 1e-5);
        assert!(ndc.z > 0.0 && ndc.z < 1.0);
    }

    #[test]
    fn a_projected_point_is_found_again_at_its_height() {
        let camera = OrbitCamera::default();
        let light = Vec3::new(2.5, 3.0, -1.0);
        let at = camera.project(light, 1.5).unwrap();
        assert!((0.0..=1.0).contains(&at.x) && (0.0..=1.0).contains(&at.y), "{at}");
        let back = camera.point_at_height(at, 1.5, light.y, 100.0).unwrap();
        assert!((back - light).length() < 1e-3, "{back} vs {light}");
        // Clamped to the reach; behind the eye there is nothing to show.
        let far = camera.point_at_height(glam::Vec2::new(0.5, 0.45), 1.5, 0.0, 3.0).unwrap();
        assert!(far.x.abs() <= 3.0 && far.z.abs() <= 3.0);
        assert!(camera.project(camera.eye() * 2.0, 1.5).is_none());
        // The centre's ray goes down: it never meets a plane above the eye.
        assert!(camera.point_at_height(glam::Vec2::new(0.5, 0.5), 1.5, 50.0, 100.0).is_none());
    }

    #[test]
    fn a_portrait_view_is_as_wide_as_a_square_one() {
        let camera = OrbitCamera::default();
        // A point at the right edge of a square view is at the right edge upright too.
        let (origin, dir) = camera.ray(glam::Vec2::new(1.0, 0.5), 1.0);
        let edge = origin + dir * camera.distance;
        for aspect in [1.0, 0.6, 0.45] {
            let at = camera.project(edge, aspect).unwrap();
            assert!((at.x - 1.0).abs() < 1e-3, "aspect {aspect}: {at}");
        }
        assert_eq!(camera.fov_for(1.8), camera.fov_y);
        assert!(camera.fov_for(0.01) <= 110f32.to_radians());
    }

    #[test]
    fn orbit_and_zoom_stay_in_range() {
        let mut camera = OrbitCamera::default();
        camera.orbit(0.0, 100.0);
        assert!(camera.pitch <= MAX_PITCH);
        camera.zoom(1e9);
        assert_eq!(camera.distance, MAX_DISTANCE);
        camera.zoom(f32::NAN);
        assert_eq!(camera.distance, MAX_DISTANCE);
    }
}
