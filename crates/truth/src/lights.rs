//! Lights shared by several lessons: the second light of vertex shadows and
//! light maps, and the samples that stand for an area light (projected shadows,
//! light maps). Pure glam.

use crate::scene::Plane;
use glam::Vec3;
use shadowlab_i18n::{tr, Tr};

/// Where the second light starts, in the lessons that have one.
pub const LIGHT2: Vec3 = Vec3::new(-4.0, 6.0, -1.5);
pub const LIGHT1_ON: Tr = tr("Light 1 on", "Источник 1 включён");
pub const LIGHT2_ON: Tr = tr("Light 2 on", "Источник 2 включён");
pub const LIGHT2_POSITION: Tr = tr("Light 2 position", "Положение источника 2");
pub const AREA_RADIUS: Tr = tr("Area-light radius", "Радиус протяжённого источника");

/// A point light that can be switched off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    pub position: Vec3,
    pub on: bool,
}

impl Light {
    /// As the shaders take it: xyz the position, w 1 when on, 0 when off.
    pub fn to_uniform(self) -> [f32; 4] {
        self.position.extend(if self.on { 1.0 } else { 0.0 }).to_array()
    }
}

/// The light samples: the point light itself, or N points of a disk of `radius`
/// parallel to the receiver (Vogel's golden-angle spiral: even, deterministic).
pub fn light_samples(light: Vec3, plane: &Plane, n: u32, radius: f32) -> Vec<Vec3> {
    if n <= 1 || radius <= 0.0 {
        return vec![light];
    }
    let (u, v) = plane.tangents();
    (0..n)
        .map(|k| {
            let r = radius * ((k as f32 + 0.5) / n as f32).sqrt();
            let a = k as f32 * 2.399_963; // the golden angle, radians
            light + (u * a.cos() + v * a.sin()) * r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_lie_on_the_disk_around_the_light() {
        let plane = Plane { point: Vec3::ZERO, normal: Vec3::Y };
        let light = Vec3::new(1.0, 5.0, 2.0);
        assert_eq!(light_samples(light, &plane, 1, 0.5), [light]);
        assert_eq!(light_samples(light, &plane, 8, 0.0), [light]);
        let samples = light_samples(light, &plane, 16, 0.5);
        assert_eq!(samples.len(), 16);
        for p in &samples {
            assert!((p.y - light.y).abs() < 1e-6, "parallel to the plane");
            assert!((*p - light).length() <= 0.5 + 1e-6);
        }
        let centre = samples.iter().copied().sum::<Vec3>() / 16.0;
        assert!((centre - light).length() < 0.1, "spread evenly around the light");
    }
}
