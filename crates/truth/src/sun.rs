//! The sun: a directional light, the large scene's (the cascades lesson's). Its
//! rays are parallel, so every point asks the same direction, and the shadow ray
//! runs to infinity instead of stopping at a light's position. Pure glam.

use crate::raycast::Bvh;
use crate::visibility::EPSILON;
use glam::Vec3;

/// Where the sun stands: `azimuth` in degrees around the vertical, 0 toward +X and
/// 90 toward +Z; `elevation` in degrees above the horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sun {
    pub azimuth: f32,
    pub elevation: f32,
}

/// The elevations the lesson allows: a sun on the horizon casts shadows of infinite
/// length (none of the techniques, nor the reference, can bound them), and one at
/// the zenith casts none that the view could see from the side.
pub const ELEVATION_RANGE: (f32, f32) = (5.0, 89.0);

impl Sun {
    /// Unit vector from the ground toward the sun: the direction every shadow ray
    /// takes. The elevation is clamped to [`ELEVATION_RANGE`].
    pub fn toward(&self) -> Vec3 {
        let e = self.elevation.clamp(ELEVATION_RANGE.0, ELEVATION_RANGE.1).to_radians();
        let a = self.azimuth.to_radians();
        Vec3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin())
    }
}

/// Whether the sun (unit `toward`) reaches `point` on a surface with outward
/// `normal`: the surface faces it and nothing in `bvh` lies along the ray from the
/// point toward it, however far. The directional twin of
/// [`crate::visibility::light_reaches`], with the same offset off the surface.
pub fn sun_reaches(bvh: &Bvh, point: Vec3, normal: Vec3, toward: Vec3) -> bool {
    if normal.dot(toward) <= 0.0 {
        return false; // the surface faces away from the sun: attached shadow
    }
    let origin = point + normal * EPSILON;
    !bvh.any_hit(origin, toward, 0.0, f32::INFINITY)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_direction_follows_azimuth_and_elevation() {
        let east = Sun { azimuth: 0.0, elevation: 45.0 }.toward();
        assert!((east - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6, "{east}");
        let south = Sun { azimuth: 90.0, elevation: 30.0 }.toward();
        assert!((south - Vec3::new(0.0, 0.5, 0.75f32.sqrt())).length() < 1e-6, "{south}");
        // Clamped: the horizon and below cast unbounded shadows.
        let low = Sun { azimuth: 0.0, elevation: -20.0 }.toward();
        assert!((low.y - 5f32.to_radians().sin()).abs() < 1e-6);
        for a in [0.0, 33.0, 180.0, 271.0] {
            assert!((Sun { azimuth: a, elevation: 40.0 }.toward().length() - 1.0).abs() < 1e-6);
        }
    }

    /// A wall of height h casts, under a sun at elevation e, a shadow h / tan(e)
    /// long on flat ground, however far the sun is: parallel rays.
    #[test]
    fn a_wall_casts_a_shadow_of_height_over_tan_elevation() {
        // A wall in the plane x = 0, 4 m tall, 100 m wide; the sun toward −X.
        let (h, w) = (4.0, 50.0);
        let bvh = Bvh::new(vec![
            [Vec3::new(0.0, 0.0, -w), Vec3::new(0.0, h, -w), Vec3::new(0.0, h, w)],
            [Vec3::new(0.0, 0.0, -w), Vec3::new(0.0, h, w), Vec3::new(0.0, 0.0, w)],
        ]);
        let sun = Sun { azimuth: 180.0, elevation: 30.0 };
        let length = h / 30f32.to_radians().tan();
        let toward = sun.toward();
        for x in [0.1, 0.5 * length, length - 0.05] {
            assert!(!sun_reaches(&bvh, Vec3::new(x, 0.0, 3.0), Vec3::Y, toward), "x = {x} is shadowed");
        }
        for x in [length + 0.05, 2.0 * length, -1.0] {
            assert!(sun_reaches(&bvh, Vec3::new(x, 0.0, 3.0), Vec3::Y, toward), "x = {x} is lit");
        }
        // A ground facing away from the sun is in its attached shadow.
        assert!(!sun_reaches(&bvh, Vec3::new(30.0, 0.0, 0.0), -Vec3::Y, toward));
    }
}
