//! Sutherland–Hodgman clipping of a convex polygon against one plane ("Reentrant
//! polygon clipping", 1974): keep the part where `distance ≥ 0`. Used for shadow
//! slabs (3D points) and for view clipping in homogeneous coordinates (4D).

use std::ops::{Add, Mul, Sub};

pub fn clip_polygon<T>(poly: &[T], distance: impl Fn(T) -> f32) -> Vec<T>
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f32, Output = T>,
{
    let mut out = Vec::with_capacity(poly.len() + 2);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (dp, dq) = (distance(p), distance(q));
        if dp >= 0.0 {
            out.push(p);
        }
        if (dp >= 0.0) != (dq >= 0.0) {
            out.push(p + (q - p) * (dp / (dp - dq)));
        }
    }
    out
}

/// A small deterministic generator (xorshift) for the unit tests: no `rand`.
#[cfg(test)]
pub(crate) struct TestRng(pub u64);

#[cfg(test)]
impl TestRng {
    /// Uniform in [−1, 1).
    pub fn f(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
    }

    pub fn v(&mut self, scale: f32) -> glam::Vec3 {
        glam::Vec3::new(self.f(), self.f(), self.f()) * scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn a_triangle_cut_in_half() {
        let tri = [Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.0)];
        let below = clip_polygon(&tri, |p| 1.0 - p.y);
        assert_eq!(below.len(), 4); // a trapezoid
        assert!(below.iter().all(|p| p.y <= 1.0 + 1e-6));
        assert!(clip_polygon(&tri, |p| p.y - 5.0).is_empty());
        assert_eq!(clip_polygon(&tri, |p| p.y + 5.0).len(), 3);
    }
}
