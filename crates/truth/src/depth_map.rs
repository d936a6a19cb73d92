//! A sun's shadow map on the CPU: each texel holds the depth, along the light, of
//! the nearest triangle over its centre, as the GPU's depth pass writes it; a point
//! is lit when it lies no deeper than that (after an offset off its surface). The
//! cascades lesson's model of what its GPU passes compute, so that the issue's
//! bars (wrong pixels, shimmer) can be measured against the ray tracer without a
//! GPU, and the pixel inspector can redo a lookup. Pure glam.

use crate::cascades::{Cascades, LightFit};
use glam::{Vec2, Vec3};

/// One map: the fit it was drawn with and its texels, row by row from the top.
#[derive(Clone, Debug)]
pub struct DepthMap {
    pub fit: LightFit,
    /// Light-clip depth (0 at the light's near plane) per texel; 1 where nothing is.
    pub depth: Vec<f32>,
}

/// How far a lookup moves a point off its surface before it asks the map: along
/// the surface's normal, `normal_texels` of the map's texels (a texel-sized offset
/// keeps a lit surface from shadowing itself between texel centres, "acne"), plus
/// `constant` world units toward the light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Offset {
    pub normal_texels: f32,
    pub constant: f32,
}

impl Default for Offset {
    /// The lesson's offset: `tests/cascades.rs` measures the wrong pixels along the
    /// walk with it, and the acne without it.
    fn default() -> Self {
        Self { normal_texels: 1.5, constant: 0.02 }
    }
}

impl DepthMap {
    /// Draw `triangles` into `fit`'s map: for each texel centre inside a triangle
    /// (two-sided), the nearest depth.
    pub fn render(fit: LightFit, triangles: impl IntoIterator<Item = [Vec3; 3]>) -> Self {
        let res = fit.resolution as usize;
        let mut depth = vec![1.0f32; res * res];
        let size = res as f32;
        for tri in triangles {
            // Texel coordinates (x right, y down) and depth of the three corners.
            let c = tri.map(|p| {
                let q = fit.clip_from_world.project_point3(p);
                Vec3::new((q.x + 1.0) * 0.5 * size, (1.0 - q.y) * 0.5 * size, q.z)
            });
            let lo = c[0].min(c[1]).min(c[2]);
            let hi = c[0].max(c[1]).max(c[2]);
            if hi.x < 0.0 || hi.y < 0.0 || lo.x > size || lo.y > size {
                continue;
            }
            let area = edge(c[0].truncate(), c[1].truncate(), c[2].truncate());
            if area.abs() < 1e-12 {
                continue;
            }
            // Texel centres (i + 0.5, j + 0.5) within the triangle's box.
            let (i0, i1) =
                ((lo.x - 0.5).ceil().max(0.0) as usize, ((hi.x - 0.5).floor().min(size - 1.0)) as i64);
            let (j0, j1) =
                ((lo.y - 0.5).ceil().max(0.0) as usize, ((hi.y - 0.5).floor().min(size - 1.0)) as i64);
            if i1 < i0 as i64 || j1 < j0 as i64 {
                continue;
            }
            for j in j0..=j1 as usize {
                for i in i0..=i1 as usize {
                    let p = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                    let w0 = edge(c[1].truncate(), c[2].truncate(), p) / area;
                    let w1 = edge(c[2].truncate(), c[0].truncate(), p) / area;
                    let w2 = 1.0 - w0 - w1;
                    if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                        continue;
                    }
                    let z = w0 * c[0].z + w1 * c[1].z + w2 * c[2].z;
                    let d = &mut depth[j * res + i];
                    *d = d.min(z);
                }
            }
        }
        Self { fit, depth }
    }

    /// Whether the sun (`toward`) reaches `point` (on a surface with unit `normal`
    /// facing the viewer) by this map, or `None` where the point is off the map.
    pub fn lit(&self, point: Vec3, normal: Vec3, toward: Vec3, offset: Offset) -> Option<bool> {
        if normal.dot(toward) <= 0.0 {
            return Some(false); // facing away from the sun: the attached shadow
        }
        let texel = self.fit.texel.max_element();
        let p = point + normal * (offset.normal_texels * texel) + toward * offset.constant;
        if !self.fit.covers(p) {
            return None;
        }
        let t = self.fit.texel_of(p);
        let res = self.fit.resolution as usize;
        let (i, j) = ((t.x as usize).min(res - 1), (t.y as usize).min(res - 1));
        let z = self.fit.clip_from_world.project_point3(p).z;
        Some(z <= self.depth[j * res + i])
    }
}

fn edge(a: Vec2, b: Vec2, p: Vec2) -> f32 {
    (b - a).perp_dot(p - a)
}

/// One frame's cascades drawn: each slice's map.
pub struct CascadeMaps {
    pub cascades: Cascades,
    pub maps: Vec<DepthMap>,
}

impl CascadeMaps {
    pub fn render(cascades: Cascades, triangles: &[[Vec3; 3]]) -> Self {
        let maps = cascades.fits.iter().map(|f| DepthMap::render(*f, triangles.iter().copied())).collect();
        Self { cascades, maps }
    }

    /// The sun's verdict at `point` seen at view depth `depth`: the cascade that
    /// holds that depth says; past the shadow distance everything is drawn lit.
    pub fn lit(&self, point: Vec3, normal: Vec3, depth: f32, toward: Vec3, offset: Offset) -> bool {
        match self.cascades.index_at(depth) {
            Some(c) => self.maps[c].lit(point, normal, toward, offset).unwrap_or(true),
            None => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cascades::{fit, Fit};
    use crate::raycast::Bvh;
    use crate::sun::sun_reaches;

    /// A floating square over a ground: the map's verdicts over the ground agree
    /// with the ray tracer's except within a texel or two of the shadow's edge.
    #[test]
    fn the_map_agrees_with_shadow_rays_away_from_edges() {
        let toward = Vec3::new(0.3, 0.9, 0.2).normalize();
        let square = |y: f32, h: f32| {
            let (a, b, c, d) =
                (Vec3::new(-h, y, -h), Vec3::new(h, y, -h), Vec3::new(h, y, h), Vec3::new(-h, y, h));
            [[a, b, c], [a, c, d]]
        };
        let tris: Vec<[Vec3; 3]> = square(2.0, 1.0).into_iter().chain(square(0.0, 10.0)).collect();
        let bounds: Vec<Vec3> = (0..8)
            .map(|k| {
                Vec3::new(
                    if k & 1 == 0 { -10.0 } else { 10.0 },
                    if k & 2 == 0 { 0.0 } else { 2.0 },
                    if k & 4 == 0 { -10.0 } else { 10.0 },
                )
            })
            .collect();
        let map = DepthMap::render(fit(&bounds, toward, 256, Fit::Tight, &bounds), tris.iter().copied());
        let bvh = Bvh::new(tris);
        let texel = map.fit.texel.max_element();
        let (mut agree, mut total, mut shadowed) = (0, 0, 0);
        for j in 0..120 {
            for i in 0..120 {
                let p = Vec3::new(-6.0 + i as f32 * 0.1, 0.0, -6.0 + j as f32 * 0.1);
                let truth = sun_reaches(&bvh, p, Vec3::Y, toward);
                // Far from the shadow's edge: the edge is where the ray to the sun
                // grazes the square's border.
                let hit = p + toward * (2.0 / toward.y);
                let margin = (1.0 - hit.x.abs()).abs().min((1.0 - hit.z.abs()).abs());
                if margin < 3.0 * texel {
                    continue;
                }
                total += 1;
                shadowed += usize::from(!truth);
                agree += usize::from(map.lit(p, Vec3::Y, toward, Offset::default()) == Some(truth));
            }
        }
        assert!(shadowed > 150, "{shadowed} shadowed points compared");
        assert_eq!(agree, total, "{agree} of {total} agree away from the edge");
        // A point off the map has no verdict; a face turned from the sun is dark.
        assert_eq!(map.lit(Vec3::new(500.0, 0.0, 0.0), Vec3::Y, toward, Offset::default()), None);
        assert_eq!(map.lit(Vec3::new(5.0, 0.0, 5.0), -Vec3::Y, toward, Offset::default()), Some(false));
    }
}
