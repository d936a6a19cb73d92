//! The occluders' light-map atlas, pure CPU: every occluder triangle gets a place
//! in one texture so that its light can be baked like the receiver's.
//!
//! 1. **Charts.** Triangles are grouped by the axis their face normal points along
//!    most (±X, ±Y, ±Z: a box projection), then split into the pieces that share
//!    edges. Each piece is projected onto the plane across its axis; as every
//!    normal in it is within 54.7° of that axis, no triangle folds over another
//!    (all keep one orientation) and a texel covers between 1 and √3 times the
//!    world area it covers on the receiver.
//! 2. **Density.** The projection is scaled to the receiver's texels per world unit,
//!    so a texel is about as big on an object as on the floor.
//! 3. **Packing.** Each chart's rectangle (its extent plus one texel: the extreme
//!    corners sit on texel centres) goes onto shelves, tallest first, with
//!    `padding` texels between rectangles and around the border.
//! 4. **Texels.** A texel belongs to a chart where its centre lies in one of the
//!    chart's triangles (as a GPU rasterises: the centre is the sample), and is
//!    baked at that point. Bilinear filtering near a chart's edge also reads the
//!    texels just outside it, which nothing baked: black, so padding 0 shows seams.
//!    With padding N, the N rings of empty texels around each chart copy their
//!    nearest baked texel (dilation), and the lookup reads the chart's own light.

use crate::truth::scene::{Role, Scene};
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// The padding slider's values, in texels.
pub const PADDINGS: [u32; 4] = [0, 1, 2, 4];

/// A texel is covered when its centre is this close to a triangle, in texels: 0,
/// inside or on an edge. (Half a diagonal, 0.71, would rasterise conservatively:
/// every texel the triangle touches, and the seams would all but hide at padding 0,
/// the dilation done by the coverage; the lesson shows the two steps apart.)
const COVER: f32 = 0.0;

/// One chart: triangles of one mesh projected along one axis.
#[derive(Clone, Debug)]
pub struct Chart {
    /// Index of the mesh in the scene.
    pub mesh: usize,
    /// 0..6: +X, −X, +Y, −Y, +Z, −Z.
    pub axis: u8,
    /// Triangle indices in the mesh.
    pub triangles: Vec<u32>,
    /// The chart's texels in the atlas: x, y, width, height.
    pub rect: [u32; 4],
    /// The projected minimum corner, world units.
    min: Vec2,
}

/// Where a covered texel is baked: a point of one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Source {
    pub chart: u32,
    pub mesh: u32,
    pub triangle: u32,
    pub point: Vec3,
    /// The triangle's outward (geometric) normal.
    pub face_normal: Vec3,
    /// The shading normal there, interpolated.
    pub normal: Vec3,
}

#[derive(Clone, Debug)]
pub struct Atlas {
    pub width: u32,
    pub height: u32,
    /// Texels per world unit, as used: the receiver's, unless the atlas had to
    /// shrink to fit the device's largest texture.
    pub density: f32,
    /// What was asked for (the receiver's density).
    pub wanted_density: f32,
    pub padding: u32,
    pub charts: Vec<Chart>,
    /// Per mesh of the scene (empty for the receiver), per triangle: its chart and
    /// its corners in atlas texel coordinates (texel (i, j)'s centre is i + ½, j + ½).
    pub corners: Vec<Vec<(u32, [Vec2; 3])>>,
    /// Per texel (row-major): the point it is baked at, `None` for empty texels.
    pub sources: Vec<Option<Source>>,
    /// Dilated texels: (texel, the covered texel whose value it copies), ring by ring.
    pub fill: Vec<(u32, u32)>,
}

/// The axis a face normal points along most.
pub fn axis_of(n: Vec3) -> u8 {
    let a = n.abs();
    let (k, v) = if a.x >= a.y && a.x >= a.z {
        (0, n.x)
    } else if a.y >= a.z {
        (1, n.y)
    } else {
        (2, n.z)
    };
    k * 2 + (v < 0.0) as u8
}

/// The point projected onto the plane across `axis`.
fn project(p: Vec3, axis: u8) -> Vec2 {
    match axis / 2 {
        0 => Vec2::new(p.z, p.y),
        1 => Vec2::new(p.x, p.z),
        _ => Vec2::new(p.x, p.y),
    }
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// The closest point of the 2D triangle `t` to `c`: its barycentric coordinates
/// and its distance.
fn closest(t: &[Vec2; 3], c: Vec2) -> (Vec3, f32) {
    let bary = |p: Vec2| {
        let (v0, v1, v2) = (t[1] - t[0], t[2] - t[0], p - t[0]);
        let d = v0.perp_dot(v1);
        if d.abs() < 1e-12 {
            return None;
        }
        let b1 = v2.perp_dot(v1) / d;
        let b2 = v0.perp_dot(v2) / d;
        Some(Vec3::new(1.0 - b1 - b2, b1, b2))
    };
    if let Some(b) = bary(c) {
        if b.min_element() >= 0.0 {
            return (b, 0.0);
        }
    }
    let mut best = (Vec3::new(1.0, 0.0, 0.0), f32::INFINITY);
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        let ab = b - a;
        let s = if ab.length_squared() > 0.0 {
            ((c - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = (a + ab * s).distance(c);
        if d < best.1 {
            let mut w = Vec3::ZERO;
            w[k] = 1.0 - s;
            w[(k + 1) % 3] = s;
            best = (w, d);
        }
    }
    best
}

/// The texels a chart's triangles touch, each with the triangle and the nearest
/// point's barycentrics: (texel, triangle, barycentric, distance), in the chart's
/// rectangle of an atlas `width` wide.
pub fn chart_texels(chart: &Chart, corners: &[(u32, [Vec2; 3])], width: u32) -> Vec<(u32, u32, Vec3, f32)> {
    let [x, y, w, h] = chart.rect;
    let mut out = Vec::new();
    for &t in &chart.triangles {
        let tri = corners[t as usize].1;
        let lo = tri[0].min(tri[1]).min(tri[2]) - COVER;
        let hi = tri[0].max(tri[1]).max(tri[2]) + COVER;
        let i0 = (lo.x - 0.5).ceil().max(x as f32) as u32;
        let j0 = (lo.y - 0.5).ceil().max(y as f32) as u32;
        let i1 = ((hi.x - 0.5).floor() as i64).min((x + w) as i64 - 1);
        let j1 = ((hi.y - 0.5).floor() as i64).min((y + h) as i64 - 1);
        for j in j0 as i64..=j1 {
            for i in i0 as i64..=i1 {
                let c = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                let (b, d) = closest(&tri, c);
                if d <= COVER {
                    out.push((j as u32 * width + i as u32, t, b, d));
                }
            }
        }
    }
    out
}

impl Atlas {
    /// The atlas of the scene's occluders at `density` texels per world unit with
    /// `padding` texels between charts, no side above `max_side` (the density
    /// shrinks until it fits).
    pub fn new(scene: &Scene, density: f32, padding: u32, max_side: u32) -> Atlas {
        let charts = cut(scene);
        let mut d = density.max(1e-3);
        for _ in 0..32 {
            let (atlas, side) = Self::pack(scene, charts.clone(), d, density, padding);
            if side <= max_side.max(16) {
                return atlas;
            }
            d *= 0.95 * max_side as f32 / side as f32;
        }
        Self::pack(scene, charts, d, density, padding).0
    }

    fn pack(scene: &Scene, mut charts: Vec<Chart>, d: f32, wanted: f32, pad: u32) -> (Atlas, u32) {
        // Rectangles: extent × density + 1 texel, so the extreme corners sit on the
        // centres of the outermost texels.
        for c in &mut charts {
            let m = &scene.meshes[c.mesh];
            let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
            for &t in &c.triangles {
                for k in 0..3 {
                    let p = project(m.positions[m.indices[t as usize * 3 + k] as usize], c.axis);
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
            let size = ((hi - lo) * d + 1.0).ceil();
            c.min = lo;
            c.rect = [0, 0, size.x.max(1.0) as u32, size.y.max(1.0) as u32];
        }
        // Shelves, tallest first; of a few widths around the square the charts would
        // fill, the one that packs into the least area.
        let mut order: Vec<usize> = (0..charts.len()).collect();
        order.sort_by_key(|&i| {
            (std::cmp::Reverse(charts[i].rect[3]), std::cmp::Reverse(charts[i].rect[2]), i)
        });
        let area: u64 = charts.iter().map(|c| (c.rect[2] + pad) as u64 * (c.rect[3] + pad) as u64).sum();
        let widest = charts.iter().map(|c| c.rect[2]).max().unwrap_or(1) + 2 * pad;
        let shelves = |width: u32, place: &mut dyn FnMut(usize, u32, u32)| {
            let (mut x, mut y, mut shelf) = (pad, pad, 0);
            for &i in &order {
                let [_, _, w, h] = charts[i].rect;
                if x + w + pad > width && x > pad {
                    x = pad;
                    y += shelf + pad;
                    shelf = 0;
                }
                place(i, x, y);
                x += w + pad;
                shelf = shelf.max(h);
            }
            y + shelf + pad
        };
        let side = (area as f64).sqrt();
        let width = (0..16)
            .map(|k| ((side * (0.8 + 0.08 * k as f64)).ceil() as u32).max(widest))
            .min_by_key(|&w| {
                let h = shelves(w, &mut |_, _, _| {});
                (w as u64 * h as u64, w.max(h))
            })
            .unwrap_or(widest);
        let mut placed = vec![(0, 0); charts.len()];
        let height = shelves(width, &mut |i, x, y| placed[i] = (x, y)).max(1);
        for (c, (x, y)) in charts.iter_mut().zip(placed) {
            c.rect[0] = x;
            c.rect[1] = y;
        }
        let width = (charts.iter().map(|c| c.rect[0] + c.rect[2]).max().unwrap_or(0) + pad).max(1);
        // Corners in texels.
        let mut corners: Vec<Vec<(u32, [Vec2; 3])>> = scene
            .meshes
            .iter()
            .map(|m| {
                if m.role == Role::Occluder {
                    vec![(u32::MAX, [Vec2::ZERO; 3]); m.triangle_count()]
                } else {
                    Vec::new()
                }
            })
            .collect();
        for (k, c) in charts.iter().enumerate() {
            let m = &scene.meshes[c.mesh];
            let origin = Vec2::new(c.rect[0] as f32 + 0.5, c.rect[1] as f32 + 0.5);
            for &t in &c.triangles {
                let p = |v: usize| {
                    origin
                        + (project(m.positions[m.indices[t as usize * 3 + v] as usize], c.axis) - c.min) * d
                };
                corners[c.mesh][t as usize] = (k as u32, [p(0), p(1), p(2)]);
            }
        }
        // Coverage: the nearest triangle of the chart wins a texel.
        let n = (width * height) as usize;
        let mut sources: Vec<Option<Source>> = vec![None; n];
        let mut best = vec![f32::INFINITY; n];
        for (k, c) in charts.iter().enumerate() {
            let m = &scene.meshes[c.mesh];
            for (texel, t, b, dist) in chart_texels(c, &corners[c.mesh], width) {
                if dist < best[texel as usize] {
                    best[texel as usize] = dist;
                    let idx = |v: usize| m.indices[t as usize * 3 + v] as usize;
                    let [p0, p1, p2] = [idx(0), idx(1), idx(2)].map(|i| m.positions[i]);
                    let [n0, n1, n2] = [idx(0), idx(1), idx(2)].map(|i| m.normals[i]);
                    sources[texel as usize] = Some(Source {
                        chart: k as u32,
                        mesh: c.mesh as u32,
                        triangle: t,
                        point: p0 * b.x + p1 * b.y + p2 * b.z,
                        face_normal: (p1 - p0).cross(p2 - p0).normalize_or_zero(),
                        normal: (n0 * b.x + n1 * b.y + n2 * b.z).normalize_or_zero(),
                    });
                }
            }
        }
        let fill = dilate(&sources, width, height, pad);
        let side = width.max(height);
        (
            Atlas {
                width,
                height,
                density: d,
                wanted_density: wanted,
                padding: pad,
                charts,
                corners,
                sources,
                fill,
            },
            side,
        )
    }

    /// Bytes the atlas takes: width × height × 4 (RGBA8).
    pub fn bytes(&self) -> usize {
        (self.width * self.height) as usize * 4
    }

    /// The covered texel whose value texel `t` shows (itself, its dilation source,
    /// or none for an empty texel).
    pub fn source_texel(&self, t: u32) -> Option<u32> {
        if self.sources[t as usize].is_some() {
            return Some(t);
        }
        self.fill.iter().find(|(dst, _)| *dst == t).map(|(_, src)| *src)
    }

    /// Triangle `triangle` of mesh `mesh` at barycentrics `b`: its atlas
    /// coordinates in texels.
    pub fn texel_position(&self, mesh: usize, triangle: usize, b: Vec3) -> Option<Vec2> {
        let (chart, c) = self.corners.get(mesh)?.get(triangle)?;
        (*chart != u32::MAX).then(|| c[0] * b.x + c[1] * b.y + c[2] * b.z)
    }
}

/// The charts of the scene's occluders (rectangles not placed yet).
fn cut(scene: &Scene) -> Vec<Chart> {
    let mut charts = Vec::new();
    for (mi, m) in scene.meshes.iter().enumerate().filter(|(_, m)| m.role == Role::Occluder) {
        // Weld by position: meshes split vertices where their normals differ.
        let mut weld: HashMap<[u32; 3], u32> = HashMap::new();
        let welded: Vec<u32> = m
            .positions
            .iter()
            .map(|p| {
                let key = (*p * 1e4).round().to_array().map(|x| x as i32 as u32);
                let next = weld.len() as u32;
                *weld.entry(key).or_insert(next)
            })
            .collect();
        let count = m.triangle_count();
        let axes: Vec<u8> = m.triangles().map(|[a, b, c]| axis_of((b - a).cross(c - a))).collect();
        let mut parent: Vec<usize> = (0..count).collect();
        let mut edges: HashMap<(u32, u32, u8), usize> = HashMap::new();
        for t in 0..count {
            for k in 0..3 {
                let (a, b) =
                    (welded[m.indices[t * 3 + k] as usize], welded[m.indices[t * 3 + (k + 1) % 3] as usize]);
                if let Some(&other) = edges.get(&(a.min(b), a.max(b), axes[t])) {
                    let (x, y) = (find(&mut parent, t), find(&mut parent, other));
                    parent[x] = y;
                } else {
                    edges.insert((a.min(b), a.max(b), axes[t]), t);
                }
            }
        }
        let mut index: HashMap<usize, usize> = HashMap::new();
        for (t, &axis) in axes.iter().enumerate() {
            let root = find(&mut parent, t);
            let k = *index.entry(root).or_insert_with(|| {
                charts.push(Chart { mesh: mi, axis, triangles: Vec::new(), rect: [0; 4], min: Vec2::ZERO });
                charts.len() - 1
            });
            charts[k].triangles.push(t as u32);
        }
    }
    charts
}

/// `padding` rings of empty texels around the covered ones, each copying its first
/// covered (or already filled) 8-neighbour's source.
fn dilate(sources: &[Option<Source>], width: u32, height: u32, padding: u32) -> Vec<(u32, u32)> {
    let mut from: Vec<Option<u32>> = sources.iter().enumerate().map(|(i, s)| s.map(|_| i as u32)).collect();
    let mut fill = Vec::new();
    for _ in 0..padding {
        let mut ring = Vec::new();
        for j in 0..height as i64 {
            for i in 0..width as i64 {
                let t = (j * width as i64 + i) as usize;
                if from[t].is_some() {
                    continue;
                }
                'n: for (di, dj) in [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (1, -1), (-1, 1), (1, 1)] {
                    let (x, y) = (i + di, j + dj);
                    if x >= 0 && y >= 0 && x < width as i64 && y < height as i64 {
                        if let Some(src) = from[(y * width as i64 + x) as usize] {
                            ring.push((t as u32, src));
                            break 'n;
                        }
                    }
                }
            }
        }
        for &(t, src) in &ring {
            from[t as usize] = Some(src);
        }
        fill.extend(ring);
    }
    fill
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::truth::scene::ReceiverDesc;

    fn atlas(padding: u32) -> (Scene, Atlas) {
        let scene = Scene::demo(ReceiverDesc::default());
        let a = Atlas::new(&scene, 12.8, padding, 4096);
        (scene, a)
    }

    /// A scene without occluders (a loaded model may have none) gets an empty atlas
    /// of at least one texel, not a panic.
    #[test]
    fn a_scene_without_occluders_has_an_empty_atlas() {
        let mut scene = Scene::demo(ReceiverDesc::default());
        scene.meshes.retain(|m| m.role == Role::Receiver);
        for padding in PADDINGS {
            let a = Atlas::new(&scene, 12.8, padding, 4096);
            assert!(a.charts.is_empty() && a.width >= 1 && a.height >= 1);
            assert!(a.sources.iter().all(Option::is_none) && a.fill.is_empty());
        }
    }

    /// Every chart rasterised on its own: no texel is touched by two charts.
    #[test]
    fn charts_do_not_overlap() {
        for padding in PADDINGS {
            let (_, a) = atlas(padding);
            let mut owner = vec![u32::MAX; (a.width * a.height) as usize];
            let mut shared = 0;
            for (k, c) in a.charts.iter().enumerate() {
                let mut mine: Vec<u32> =
                    chart_texels(c, &a.corners[c.mesh], a.width).iter().map(|t| t.0).collect();
                mine.sort_unstable();
                mine.dedup();
                for t in mine {
                    if owner[t as usize] != u32::MAX {
                        shared += 1;
                    }
                    owner[t as usize] = k as u32;
                }
            }
            assert_eq!(shared, 0, "padding {padding}");
            assert!(a.sources.iter().filter(|s| s.is_some()).count() > 1000);
        }
    }

    /// Each occluder triangle is in exactly one chart, inside that chart's
    /// rectangle, and keeps the chart's orientation (nothing folds over).
    #[test]
    fn each_triangle_maps_into_one_chart() {
        let (scene, a) = atlas(2);
        for (mi, m) in scene.meshes.iter().enumerate() {
            if m.role != Role::Occluder {
                assert!(a.corners[mi].is_empty());
                continue;
            }
            let mut seen = vec![0; m.triangle_count()];
            for (k, c) in a.charts.iter().enumerate().filter(|(_, c)| c.mesh == mi) {
                let sign = |t: u32| {
                    let p = a.corners[mi][t as usize].1;
                    (p[1] - p[0]).perp_dot(p[2] - p[0])
                };
                let first = sign(c.triangles[0]).signum();
                for &t in &c.triangles {
                    seen[t as usize] += 1;
                    let (chart, p) = a.corners[mi][t as usize];
                    assert_eq!(chart as usize, k);
                    let [x, y, w, h] = c.rect.map(|v| v as f32);
                    for q in p {
                        assert!(q.x >= x + 0.5 - 1e-3 && q.x <= x + w - 0.5 + 1e-3, "{q} in {:?}", c.rect);
                        assert!(q.y >= y + 0.5 - 1e-3 && q.y <= y + h - 0.5 + 1e-3, "{q} in {:?}", c.rect);
                    }
                    let s = sign(t);
                    assert!(s == 0.0 || s.signum() == first, "a triangle folds over its chart");
                }
            }
            assert!(seen.iter().all(|&n| n == 1), "{}: a triangle in {:?} charts", m.name, seen.iter().max());
        }
    }

    /// Padding N leaves at least N texels between any two charts' rectangles and
    /// the border, and the rings it dilates stay within it.
    #[test]
    fn padding_separates_charts() {
        for padding in PADDINGS {
            let (_, a) = atlas(padding);
            for (i, p) in a.charts.iter().enumerate() {
                let [x, y, w, h] = p.rect;
                assert!(
                    x >= padding && y >= padding && x + w + padding <= a.width && y + h + padding <= a.height
                );
                for q in &a.charts[i + 1..] {
                    let [qx, qy, qw, qh] = q.rect;
                    let apart = qx >= x + w + padding
                        || x >= qx + qw + padding
                        || qy >= y + h + padding
                        || y >= qy + qh + padding;
                    assert!(apart, "padding {padding}: {:?} and {:?}", p.rect, q.rect);
                }
            }
            let covered = a.sources.iter().filter(|s| s.is_some()).count();
            assert_eq!(padding == 0, a.fill.is_empty(), "{covered} covered");
        }
    }

    /// A texel covers about the receiver's world area: the projection shrinks a
    /// chart's area by the cosine between each normal and the chart's axis (at
    /// least 1/√3), so the covered texels number between 1/√3 of and the occluders'
    /// area at the receiver's density. What the atlas adds to the receiver's map
    /// (the lesson's text quotes it): measured 64% at 128 texels a side (163 × 64),
    /// 50% at 256, 45% at 512, 43% at 1024 (1041 × 430), padding 2; a third to a
    /// half of its texels lie in a chart, the rest are the gaps of rectangles packed
    /// around curved charts, and padding, which costs most when charts are small.
    #[test]
    fn density_matches_the_receiver() {
        let (scene, a) = atlas(0);
        let area: f32 = scene
            .occluders()
            .flat_map(|m| m.triangles())
            .map(|[p, q, r]| (q - p).cross(r - p).length() * 0.5)
            .sum();
        let covered = a.sources.iter().filter(|s| s.is_some()).count() as f32;
        let wanted = area * 12.8 * 12.8;
        assert!(covered > wanted / 3f32.sqrt() && covered < wanted, "{covered} texels for {wanted}");
        for n in [128u32, 256, 512, 1024] {
            let a = Atlas::new(&scene, n as f32 / 10.0, 2, 4096);
            let share = a.bytes() as f64 / (n as f64 * n as f64 * 4.0);
            let used = a.sources.iter().filter(|s| s.is_some()).count() as f64 / (a.width * a.height) as f64;
            eprintln!(
                "{n}: atlas {}×{}, {} charts, {share:.3} of the receiver's map, {used:.3} of it in charts",
                a.width,
                a.height,
                a.charts.len()
            );
            // The text: "163 × 64 texels at 128, about two thirds …, 1041 × 430 at
            // 1024, about two fifths".
            match n {
                128 => assert_eq!((a.width, a.height), (163, 64)),
                1024 => assert_eq!((a.width, a.height), (1041, 430)),
                _ => {}
            }
            let expected = if n == 128 {
                0.60..0.70
            } else if n == 1024 {
                0.37..0.45
            } else {
                0.37..0.70
            };
            assert!(expected.contains(&share), "{n}: {share:.3}");
            assert!((0.3..0.6).contains(&used), "{n}: {used:.3} in charts");
        }
        let small = Atlas::new(&scene, 200.0, 2, 256);
        assert!(small.width <= 256 && small.height <= 256 && small.density < 200.0);
    }
}
