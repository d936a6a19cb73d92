//! Ray casting over triangles with a bounding volume hierarchy: the ground truth the
//! tests compare every technique against, and the visibility queries of the
//! vertex-shadow and light-map lessons. Plain Rust + glam, no GPU.

use glam::Vec3;

/// A ray–triangle hit: distance along the (not necessarily unit) direction and the
/// index of the triangle in the order given to [`Bvh::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub triangle: usize,
}

/// Möller–Trumbore ray–triangle intersection ("Fast, Minimum Storage Ray/Triangle
/// Intersection", 1997). Two-sided. Returns t > `t_min`.
pub fn intersect_triangle(origin: Vec3, dir: Vec3, tri: &[Vec3; 3], t_min: f32) -> Option<f32> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - tri[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > t_min).then_some(t)
}

#[derive(Clone, Copy, Debug)]
struct Aabb {
    lo: Vec3,
    hi: Vec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb { lo: Vec3::splat(f32::MAX), hi: Vec3::splat(f32::MIN) };

    fn grow(self, p: Vec3) -> Aabb {
        Aabb { lo: self.lo.min(p), hi: self.hi.max(p) }
    }

    #[cfg(test)]
    fn union(self, o: Aabb) -> Aabb {
        Aabb { lo: self.lo.min(o.lo), hi: self.hi.max(o.hi) }
    }

    /// Slab test; returns the entry distance if the ray meets the box before `t_max`.
    fn hit(&self, origin: Vec3, inv_dir: Vec3, t_max: f32) -> Option<f32> {
        let t0 = (self.lo - origin) * inv_dir;
        let t1 = (self.hi - origin) * inv_dir;
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element().min(t_max);
        (near <= far).then_some(near)
    }
}

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// Leaf: first triangle in `order`; inner: index of the left child (right = left + 1).
    start: u32,
    /// Leaf: triangle count; inner: 0.
    count: u32,
}

/// A binary BVH, split at the median centroid along the longest axis.
pub struct Bvh {
    triangles: Vec<[Vec3; 3]>,
    order: Vec<u32>,
    nodes: Vec<Node>,
}

const LEAF_SIZE: usize = 4;

impl Bvh {
    pub fn new(triangles: Vec<[Vec3; 3]>) -> Self {
        BvhBuild::new(triangles).finish()
    }

    pub fn triangles(&self) -> &[[Vec3; 3]] {
        &self.triangles
    }

    /// The nearest hit with t in (t_min, t_max).
    pub fn closest_hit(&self, origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        self.traverse(origin, dir, t_max, |tri, limit| {
            if let Some(t) = intersect_triangle(origin, dir, &self.triangles[tri], t_min) {
                if t < limit {
                    best = Some(Hit { t, triangle: tri });
                    return Step::Shrink(t);
                }
            }
            Step::Continue
        });
        best
    }

    /// Whether anything is hit with t in (t_min, t_max): a shadow ray.
    pub fn any_hit(&self, origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> bool {
        let mut found = false;
        self.traverse(origin, dir, t_max, |tri, limit| {
            match intersect_triangle(origin, dir, &self.triangles[tri], t_min) {
                Some(t) if t < limit => {
                    found = true;
                    Step::Stop
                }
                _ => Step::Continue,
            }
        });
        found
    }

    fn traverse(&self, origin: Vec3, dir: Vec3, t_max: f32, mut visit: impl FnMut(usize, f32) -> Step) {
        if self.triangles.is_empty() {
            return;
        }
        let inv_dir = dir.recip();
        let mut limit = t_max;
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = self.nodes[stack[top] as usize];
            if node.bounds.hit(origin, inv_dir, limit).is_none() {
                continue;
            }
            if node.count > 0 {
                for &tri in &self.order[node.start as usize..(node.start + node.count) as usize] {
                    match visit(tri as usize, limit) {
                        Step::Continue => {}
                        Step::Shrink(t) => limit = t,
                        Step::Stop => return,
                    }
                }
            } else {
                stack[top] = node.start;
                stack[top + 1] = node.start + 1;
                top += 2;
            }
        }
    }
}

enum Step {
    Continue,
    Shrink(f32),
    Stop,
}

/// A [`Bvh`] built a slice at a time ([`BvhBuild::step`]), so that a page keeps
/// drawing while a million triangles' hierarchy is built; [`Bvh::new`] runs one to
/// its end. Nodes are split depth first, left before right, from a stack of the
/// nodes still to split.
pub struct BvhBuild {
    triangles: Vec<[Vec3; 3]>,
    centroids: Vec<Vec3>,
    order: Vec<u32>,
    nodes: Vec<Node>,
    /// Nodes still to split or make leaves of: (node, start, end) in `order`.
    pending: Vec<(usize, usize, usize)>,
    /// Triangles in finished leaves.
    placed: usize,
}

impl BvhBuild {
    pub fn new(triangles: Vec<[Vec3; 3]>) -> Self {
        let order: Vec<u32> = (0..triangles.len() as u32).collect();
        let centroids: Vec<Vec3> = triangles.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let nodes = vec![Node { bounds: Aabb::EMPTY, start: 0, count: 0 }];
        let pending = if triangles.is_empty() { Vec::new() } else { vec![(0, 0, triangles.len())] };
        Self { triangles, centroids, order, nodes, pending, placed: 0 }
    }

    pub fn done(&self) -> bool {
        self.pending.is_empty()
    }

    /// The share of the triangles in finished leaves, 0 to 1.
    pub fn progress(&self) -> f32 {
        if self.triangles.is_empty() {
            return 1.0;
        }
        self.placed as f32 / self.triangles.len() as f32
    }

    /// Split nodes until about `work` triangles have been gone over (a node's
    /// triangles are gone over twice when it is split: its bounds, its median), or
    /// the hierarchy is done; whether it is.
    pub fn step(&mut self, work: usize) -> bool {
        let mut spent = 0;
        while spent < work {
            let Some((node, start, end)) = self.pending.pop() else { break };
            spent += end - start;
            self.split(node, start, end);
        }
        self.done()
    }

    /// The hierarchy, built to its end first.
    pub fn finish(mut self) -> Bvh {
        self.step(usize::MAX);
        Bvh { triangles: self.triangles, order: self.order, nodes: self.nodes }
    }

    fn split(&mut self, node: usize, start: usize, end: usize) {
        let (tris, centroids) = (&self.triangles, &self.centroids);
        let slice = &mut self.order[start..end];
        let bounds = slice.iter().fold(Aabb::EMPTY, |b, &i| {
            let t = &tris[i as usize];
            b.grow(t[0]).grow(t[1]).grow(t[2])
        });
        if slice.len() <= LEAF_SIZE {
            self.nodes[node] = Node { bounds, start: start as u32, count: slice.len() as u32 };
            self.placed += slice.len();
            return;
        }
        let cb = slice.iter().fold(Aabb::EMPTY, |b, &i| b.grow(centroids[i as usize]));
        let extent = cb.hi - cb.lo;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let mid = slice.len() / 2;
        slice.select_nth_unstable_by(mid, |&a, &b| {
            centroids[a as usize][axis].total_cmp(&centroids[b as usize][axis])
        });
        let left = self.nodes.len();
        self.nodes.push(Node { bounds: Aabb::EMPTY, start: 0, count: 0 });
        self.nodes.push(Node { bounds: Aabb::EMPTY, start: 0, count: 0 });
        self.nodes[node] = Node { bounds, start: left as u32, count: 0 };
        // The left child is popped first.
        self.pending.push((left + 1, start + mid, end));
        self.pending.push((left, start, start + mid));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::clip::TestRng;

    fn brute_closest(tris: &[[Vec3; 3]], o: Vec3, d: Vec3) -> Option<f32> {
        tris.iter()
            .filter_map(|t| intersect_triangle(o, d, t, 1e-4))
            .fold(None, |a: Option<f32>, t| Some(a.map_or(t, |a| a.min(t))))
    }

    /// `n` random triangles in a 10-unit box, each corner within `size` of its centre.
    fn soup(rng: &mut TestRng, n: usize, size: f32) -> Vec<[Vec3; 3]> {
        (0..n)
            .map(|_| {
                let c = rng.v(5.0);
                [c + rng.v(size), c + rng.v(size), c + rng.v(size)]
            })
            .collect()
    }

    #[test]
    fn bvh_matches_brute_force_on_random_soup() {
        let mut rng = TestRng(0x5eed_0007);
        let tris = soup(&mut rng, 500, 0.6);
        let bvh = Bvh::new(tris.clone());
        for _ in 0..2000 {
            let o = rng.v(8.0);
            let d = rng.v(1.0);
            let expected = brute_closest(&tris, o, d);
            let got = bvh.closest_hit(o, d, 1e-4, f32::MAX).map(|h| h.t);
            assert_eq!(expected.is_some(), got.is_some());
            if let (Some(e), Some(g)) = (expected, got) {
                assert!((e - g).abs() < 1e-4);
            }
            assert_eq!(bvh.any_hit(o, d, 1e-4, 1.0), expected.is_some_and(|t| t < 1.0));
        }
    }

    /// Built in small steps, the hierarchy is the one built at once (the same
    /// nodes and order, so the same hits), and its progress only grows, to 1.
    #[test]
    fn a_stepped_build_is_the_whole_build() {
        let tris = soup(&mut TestRng(0x5eed_0011), 3000, 0.4);
        let whole = Bvh::new(tris.clone());
        let mut build = BvhBuild::new(tris);
        let (mut steps, mut last) = (0, 0.0);
        while !build.step(500) {
            steps += 1;
            assert!(build.progress() >= last && build.progress() < 1.0);
            last = build.progress();
        }
        assert!(steps > 20, "{steps} steps");
        assert_eq!(build.progress(), 1.0);
        let stepped = build.finish();
        assert_eq!(stepped.order, whole.order);
        assert_eq!(stepped.nodes.len(), whole.nodes.len());
        for (a, b) in stepped.nodes.iter().zip(&whole.nodes) {
            assert_eq!(
                (a.start, a.count, a.bounds.lo, a.bounds.hi),
                (b.start, b.count, b.bounds.lo, b.bounds.hi)
            );
        }
        // Every node's box holds its children's.
        for n in stepped.nodes.iter().filter(|n| n.count == 0) {
            let kids =
                stepped.nodes[n.start as usize].bounds.union(stepped.nodes[n.start as usize + 1].bounds);
            assert!((kids.lo - n.bounds.lo).abs().max_element() < 1e-5);
            assert!((kids.hi - n.bounds.hi).abs().max_element() < 1e-5);
        }
    }

    #[test]
    fn empty_bvh_hits_nothing() {
        let bvh = Bvh::new(Vec::new());
        assert!(bvh.closest_hit(Vec3::ZERO, Vec3::X, 0.0, 1.0).is_none());
        assert!(!bvh.any_hit(Vec3::ZERO, Vec3::X, 0.0, 1.0));
    }
}
