//! The orbit camera: drag to orbit, wheel to zoom. Pure math (glam), wgpu clip space
//! (right-handed world, depth 0..1).

use glam::{Mat4, Vec3};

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
const NEAR: f32 = 0.05;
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

    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let clip_from_view = Mat4::perspective_rh(self.fov_y, aspect.max(1e-3), NEAR, FAR);
        clip_from_view * Mat4::look_at_rh(self.eye(), self.target, Vec3::Y)
    }

    /// The same view with the far plane at infinity (the same pixels, other depths):
    /// shadow volumes extruded to infinity stay inside it.
    pub fn clip_from_world_infinite(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_infinite_rh(self.fov_y, aspect.max(1e-3), NEAR)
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
