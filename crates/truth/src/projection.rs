//! Projected (planar) shadows, the math: a point A of an occluder is projected onto
//! the receiver plane along the ray from the light L. The lecture's three formulas,
//! the slide's erroneous second one (kept to show what goes wrong), and Blinn's 4×4
//! matrix (J. Blinn, "Me and my (fake) shadow", IEEE CG&A 1988). Pure glam.

use crate::scene::Plane;
use glam::{Mat4, Vec3, Vec4};

/// Which formula projects the points (the options of the projected-shadows
/// lesson's `formula`, which gives them their keys and labels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formula {
    /// Formula 3: onto the plane through C with normal N.
    /// B = L + (A − L)·(N·(C − L))/(N·(A − L)).
    General,
    /// Formula 2, corrected: onto a plane through the origin with normal N.
    /// B = L + (A − L)·t, t = −(N·L)/(N·(A − L)).
    Origin,
    /// Formula 1: onto the plane XZ. V = A − L, W = V·(h1 + h2)/h2, B = L + W.
    Xz,
    /// The same projection as one homogeneous 4×4 matrix: M = (P·L)·I − L·P^T.
    Matrix,
    /// Formula 2 as the slide prints it: W = (A − L)·(N·A)/|N|. Wrong: its points
    /// are not on the plane, and flipping N (the same plane) moves them. Shown to
    /// see what goes wrong.
    Slide,
}

/// Formula 1. `None` when A is not below L (h2 ≤ 0: the ray never comes down).
pub fn onto_xz(a: Vec3, l: Vec3) -> Option<Vec3> {
    let (h1, h1_plus_h2) = (a.y, l.y);
    let h2 = h1_plus_h2 - h1;
    if h2 <= 0.0 {
        return None;
    }
    let v = a - l;
    let w = v * (h1_plus_h2 / h2);
    Some(l + w)
}

/// Formula 2 (corrected). `None` when the ray is parallel to the plane or points away.
pub fn onto_plane_through_origin(a: Vec3, l: Vec3, n: Vec3) -> Option<Vec3> {
    let denom = n.dot(a - l);
    let t = -n.dot(l) / denom;
    (denom.abs() > 1e-9 && t > 0.0).then(|| l + (a - l) * t)
}

/// Formula 2 as the slide prints it (wrong; see the lecture's errata).
pub fn slide_formula(a: Vec3, l: Vec3, n: Vec3) -> Vec3 {
    l + (a - l) * (n.dot(a) / n.length())
}

/// Formula 3. `None` when the ray is parallel to the plane or points away from it.
pub fn onto_plane(a: Vec3, l: Vec3, c: Vec3, n: Vec3) -> Option<Vec3> {
    let denom = n.dot(a - l);
    let t = n.dot(c - l) / denom;
    (denom.abs() > 1e-9 && t > 0.0).then(|| l + (a - l) * t)
}

/// Blinn's shadow matrix for the plane P = (a, b, c, d) (points X with P·(X, 1) = 0)
/// and the homogeneous light L = (x, y, z, w) (w = 0: a directional light):
/// M = (P·L)·I − L·P^T. M·(A, 1) is B in homogeneous coordinates.
pub fn shadow_matrix(plane: Vec4, light: Vec4) -> Mat4 {
    let d = plane.dot(light);
    // Column j of L·P^T is L·P[j].
    let outer = Mat4::from_cols(light * plane.x, light * plane.y, light * plane.z, light * plane.w);
    Mat4::from_diagonal(Vec4::splat(d)) - outer
}

/// The plane as (N, −N·C).
pub fn plane_vector(plane: &Plane) -> Vec4 {
    plane.normal.extend(-plane.normal.dot(plane.point))
}

/// Project with the chosen formula. `None`: this point casts no shadow (the ray from
/// the light through it never reaches the plane).
pub fn project(formula: Formula, a: Vec3, l: Vec3, plane: &Plane) -> Option<Vec3> {
    match formula {
        Formula::Xz => onto_xz(a, l),
        Formula::Origin => onto_plane_through_origin(a, l, plane.normal),
        Formula::Slide => Some(slide_formula(a, l, plane.normal)),
        Formula::General => onto_plane(a, l, plane.point, plane.normal),
        Formula::Matrix => {
            let b = shadow_matrix(plane_vector(plane), l.extend(1.0)) * a.extend(1.0);
            (b.w > 1e-9).then(|| b.truncate() / b.w)
        }
    }
}

/// The part of triangle `tri` that can cast a shadow onto the plane: strictly
/// between the plane and the light's height above it (Sutherland–Hodgman against
/// two parallel planes). Parts above the light would project to "anti-shadows"
/// (t < 0); parts below the receiver are behind it. Returns a convex polygon
/// (0, 3, 4 or 5 corners).
pub fn clip_to_shadow_slab(tri: [Vec3; 3], plane: &Plane, light: Vec3, margin: f32) -> Vec<Vec3> {
    let top = plane.signed_distance(light) - margin;
    // Keep s(p) ≥ margin (above the receiver), then s(p) ≤ top (below the light).
    let above = crate::clip::clip_polygon(&tri, |p| plane.signed_distance(p) - margin);
    let poly = crate::clip::clip_polygon(&above, |p| top - plane.signed_distance(p));
    if poly.len() < 3 {
        Vec::new()
    } else {
        poly
    }
}

/// An independent ray–plane intersection for the tests: walk from L towards A
/// until the signed distance to the plane is zero.
#[cfg(test)]
fn ray_plane(l: Vec3, a: Vec3, plane: &Plane) -> Option<Vec3> {
    let (sl, sa) = (plane.signed_distance(l), plane.signed_distance(a));
    if sl.signum() == sa.signum() && sa.abs() >= sl.abs() {
        return None; // moving away from (or parallel to) the plane
    }
    if (sl - sa).abs() < 1e-9 {
        return None;
    }
    Some(l + (a - l) * (sl / (sl - sa)))
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::clip::TestRng as Rng;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() <= 1e-3 * (1.0 + a.length())
    }

    /// All formulas agree with a ray–plane intersection wherever they apply:
    /// random planes, lights and points, with the light and the point on the same side.
    #[test]
    fn formulas_match_ray_plane_intersection() {
        let mut rng = Rng(0x5eed);
        let mut checked = 0;
        for _ in 0..5000 {
            let n = rng.v(1.0);
            if n.length() < 0.1 {
                continue;
            }
            let c = rng.v(3.0);
            let plane = Plane { point: c, normal: n.normalize() };
            let l = c + plane.normal * (1.0 + 5.0 * rng.f().abs()) + rng.v(2.0);
            let a = l + (rng.v(1.0) - plane.normal * 2.0);
            let (sl, sa) = (plane.signed_distance(l), plane.signed_distance(a));
            if !(sl > 0.1 && sa > 0.05 && sa < sl - 0.05) {
                continue;
            }
            let truth = ray_plane(l, a, &plane).unwrap();
            assert!(close(onto_plane(a, l, c, n).unwrap(), truth), "general, unnormalised N");
            assert!(close(project(Formula::General, a, l, &plane).unwrap(), truth));
            assert!(close(project(Formula::Matrix, a, l, &plane).unwrap(), truth), "matrix");
            // Through the origin: move the plane there.
            let through_origin = Plane { point: Vec3::ZERO, ..plane };
            let l0 = l - c;
            let a0 = a - c;
            let truth0 = ray_plane(l0, a0, &through_origin).unwrap();
            assert!(close(onto_plane_through_origin(a0, l0, n).unwrap(), truth0), "origin");
            checked += 1;
        }
        assert!(checked > 500, "only {checked} cases");
    }

    #[test]
    fn formula_one_is_the_special_case_xz() {
        let xz = Plane { point: Vec3::ZERO, normal: Vec3::Y };
        let mut rng = Rng(99);
        for _ in 0..500 {
            let l = Vec3::new(rng.f() * 3.0, 4.0 + rng.f().abs() * 4.0, rng.f() * 3.0);
            let a = Vec3::new(rng.f() * 3.0, 0.1 + rng.f().abs() * 3.0, rng.f() * 3.0);
            let b = onto_xz(a, l).unwrap();
            assert!(b.y.abs() < 1e-4);
            assert!(close(b, ray_plane(l, a, &xz).unwrap()));
            assert!(close(b, onto_plane_through_origin(a, l, Vec3::Y).unwrap()));
        }
        assert!(onto_xz(Vec3::new(0.0, 5.0, 0.0), Vec3::new(1.0, 4.0, 0.0)).is_none(), "above the light");
    }

    /// The slide's version of formula 2 is wrong: it misses the plane, and the same
    /// plane described by −N gives another point. (Scaling N by a positive number
    /// happens to cancel in N·A/|N|; the errata's "not invariant to scaling" holds
    /// for a negative factor.)
    #[test]
    fn the_slide_formula_is_wrong() {
        let (a, l) = (Vec3::new(0.5, 1.0, 0.2), Vec3::new(1.0, 5.0, 1.0));
        let b1 = slide_formula(a, l, Vec3::Y);
        let b2 = slide_formula(a, l, -Vec3::Y);
        assert!(b1.y.abs() > 0.1, "not on the plane: {b1}");
        assert!((b1 - b2).length() > 0.1, "depends on the orientation of N");
        let right = onto_plane_through_origin(a, l, Vec3::Y).unwrap();
        assert!(
            (right - onto_plane_through_origin(a, l, -Vec3::Y * 3.0).unwrap()).length() < 1e-5,
            "the correct form does not care"
        );
    }

    #[test]
    fn degenerate_rays_cast_nothing() {
        let plane = Plane { point: Vec3::ZERO, normal: Vec3::Y };
        // Parallel: A at the light's height.
        assert!(
            project(Formula::General, Vec3::new(2.0, 3.0, 0.0), Vec3::new(0.0, 3.0, 0.0), &plane).is_none()
        );
        // Above the light: t < 0, an "anti-shadow".
        for f in [Formula::General, Formula::Origin, Formula::Matrix, Formula::Xz] {
            assert!(
                project(f, Vec3::new(0.5, 4.0, 0.0), Vec3::new(0.0, 3.0, 0.0), &plane).is_none(),
                "{f:?}"
            );
        }
    }

    #[test]
    fn matrix_is_blinns() {
        let plane = Vec4::new(0.0, 1.0, 0.0, 0.0);
        let light = Vec4::new(1.0, 4.0, 2.0, 1.0);
        let m = shadow_matrix(plane, light);
        // Points on the plane are fixed (up to scale); the light maps to zero.
        let p = m * Vec4::new(3.0, 0.0, -1.0, 1.0);
        assert!(close(p.truncate() / p.w, Vec3::new(3.0, 0.0, -1.0)));
        assert!((m * light).length() < 1e-5);
        // A directional light (w = 0) projects along its direction.
        let m = shadow_matrix(plane, Vec4::new(0.0, -1.0, 0.0, 0.0));
        let b = m * Vec4::new(2.0, 5.0, 3.0, 1.0);
        assert!(close(b.truncate() / b.w, Vec3::new(2.0, 0.0, 3.0)));
    }

    #[test]
    fn slab_clipping_keeps_only_what_casts() {
        let plane = Plane { point: Vec3::ZERO, normal: Vec3::Y };
        let light = Vec3::new(0.0, 3.0, 0.0);
        let inside = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 2.0, 1.0)];
        assert_eq!(clip_to_shadow_slab(inside, &plane, light, 1e-3).len(), 3);
        let above = [Vec3::new(0.0, 4.0, 0.0), Vec3::new(1.0, 4.0, 0.0), Vec3::new(0.0, 5.0, 1.0)];
        assert!(clip_to_shadow_slab(above, &plane, light, 1e-3).is_empty());
        let straddling = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 4.0, 0.0), Vec3::new(0.0, 4.0, 1.0)];
        let poly = clip_to_shadow_slab(straddling, &plane, light, 1e-3);
        assert_eq!(poly.len(), 3);
        assert!(poly.iter().all(|p| p.y <= 3.0 - 1e-3 + 1e-5 && p.y >= 1e-3 - 1e-5));
        let crossing_both = [Vec3::new(0.0, -1.0, 0.0), Vec3::new(1.0, 4.0, 0.0), Vec3::new(0.0, 1.5, 1.0)];
        assert!(clip_to_shadow_slab(crossing_both, &plane, light, 1e-3).len() >= 4);
    }
}
