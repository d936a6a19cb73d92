// Shadow volumes found and extruded on the GPU (WebGPU, Vulkan, on hardware GPUs):
// what `shadow_volume` in src/truth/silhouette.rs does on the CPU, which stays the
// path of WebGL2 (it has no compute shaders) and of software adapters (lavapipe,
// SwiftShader: slower here, docs/PERFORMANCE.md). Two dispatches a change of the
// light or the camera:
//   cs_ends    each welded vertex, moved `inset` away from the light (w = 1), and
//              the same point at infinity, the direction away from the light (w = 0);
//   cs_extrude each triangle that faces the light appends its two caps (z-fail),
//              and a side (two triangles) and a silhouette line for each edge whose
//              neighbour faces away. It also sums the screen its triangles cover
//              (the overdraw figure), one partial sum a workgroup.
// The draws take their index counts from `args` (indirect): the CPU never reads
// the volume, only the counts and the sums, a frame or so later.

struct Extrude {
    clip_from_world: mat4x4<f32>,
    // xyz: the light; w: the inset.
    light: vec4<f32>,
    vertices: u32,
    triangles: u32,
    // 1: append the caps (z-fail); 0: sides only (z-pass).
    caps: u32,
    // Where the caps' and the lines' indices start in `indices` (the sides' at 0),
    // and where the lines' end: each region's room, sized for its most.
    caps_first: u32,
    lines_first: u32,
    capacity: u32,
    _pad0: u32,
    _pad1: u32,
};

// wgpu's DrawIndexedIndirectArgs; `count` is the index count the shader appends to.
struct DrawArgs {
    count: atomic<u32>,
    instances: u32,
    first: u32,
    base: i32,
    first_instance: u32,
};

struct Args {
    sides: DrawArgs,
    caps: DrawArgs,
    lines: DrawArgs,
};

const NO_NEIGHBOUR: u32 = 0xffffffffu;
const GROUP: u32 = 64u;

@group(0) @binding(0) var<uniform> x: Extrude;
@group(0) @binding(1) var<storage, read> positions: array<vec4<f32>>;
// Six a triangle: its three corners, then the triangle across each of its edges
// (corner k to corner k + 1), or NO_NEIGHBOUR where the edge is open.
@group(0) @binding(2) var<storage, read> triangles: array<u32>;
// Vertex 2v: welded vertex v moved by the inset; 2v + 1: the same at infinity.
@group(0) @binding(3) var<storage, read_write> ends: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> indices: array<u32>;
@group(0) @binding(5) var<storage, read_write> args: Args;
@group(0) @binding(6) var<storage, read_write> partial_coverage: array<f32>;

var<workgroup> partial: array<f32, 64>;

fn corner(t: u32, k: u32) -> vec3<f32> {
    return positions[triangles[6u * t + k]].xyz;
}

// Whether triangle t's front side sees the light: the same expression for a
// triangle and for its neighbours, so both sides of an edge agree.
fn faces_light(t: u32) -> bool {
    let a = corner(t, 0u);
    let b = corner(t, 1u);
    let c = corner(t, 2u);
    return dot(cross(b - a, c - a), x.light.xyz - a) > 0.0;
}

@compute @workgroup_size(64)
fn cs_ends(@builtin(global_invocation_id) id: vec3<u32>) {
    let v = id.x;
    if v >= x.vertices {
        return;
    }
    let p = positions[v].xyz;
    let away = p - x.light.xyz;
    let len = length(away);
    let pushed = select(p, p + away / len * x.light.w, len > 0.0);
    ends[2u * v] = vec4<f32>(pushed, 1.0);
    ends[2u * v + 1u] = vec4<f32>(pushed - x.light.xyz, 0.0);
}

// The signed distance to clip plane k (kept where ≥ 0): in front of the eye, then
// the four sides of the view, as `screen_coverage` in render.rs.
fn plane_distance(k: u32, p: vec4<f32>) -> f32 {
    switch k {
        case 0u: { return p.w - 1e-5; }
        case 1u: { return p.x + p.w; }
        case 2u: { return p.w - p.x; }
        case 3u: { return p.y + p.w; }
        default: { return p.w - p.y; }
    }
}

// The fraction of the screen a triangle of `ends` covers, clipped to the view
// (Sutherland–Hodgman, as src/truth/clip.rs): each plane adds at most one corner.
fn coverage(i: u32, j: u32, k: u32) -> f32 {
    var poly: array<vec4<f32>, 9>;
    poly[0] = x.clip_from_world * ends[i];
    poly[1] = x.clip_from_world * ends[j];
    poly[2] = x.clip_from_world * ends[k];
    var n = 3u;
    for (var plane = 0u; plane < 5u; plane++) {
        var kept: array<vec4<f32>, 9>;
        var m = 0u;
        for (var c = 0u; c < n; c++) {
            let p = poly[c];
            let q = poly[(c + 1u) % n];
            let dp = plane_distance(plane, p);
            let dq = plane_distance(plane, q);
            if dp >= 0.0 {
                kept[m] = p;
                m++;
            }
            if (dp >= 0.0) != (dq >= 0.0) {
                kept[m] = p + (q - p) * (dp / (dp - dq));
                m++;
            }
        }
        poly = kept;
        n = m;
        if n < 3u {
            return 0.0;
        }
    }
    var twice_area = 0.0;
    for (var c = 0u; c < n; c++) {
        let a = poly[c].xy / poly[c].w;
        let b = poly[(c + 1u) % n].xy / poly[(c + 1u) % n].w;
        twice_area += a.x * b.y - a.y * b.x;
    }
    // Normalised device coordinates span 2 × 2.
    return abs(twice_area) / 8.0;
}

// Put one triangle's three indices at `at`, if its region (ending at `end`) has
// room; its coverage.
fn put(at: u32, end: u32, i: u32, j: u32, k: u32) -> f32 {
    if at + 3u <= end {
        indices[at] = i;
        indices[at + 1u] = j;
        indices[at + 2u] = k;
    }
    return coverage(i, j, k);
}

@compute @workgroup_size(64)
fn cs_extrude(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) group: vec3<u32>,
) {
    let t = id.x;
    var covered = 0.0;
    if t < x.triangles && faces_light(t) {
        let v = vec3<u32>(triangles[6u * t], triangles[6u * t + 1u], triangles[6u * t + 2u]);
        for (var k = 0u; k < 3u; k++) {
            let across = triangles[6u * t + 3u + k];
            if across != NO_NEIGHBOUR && !faces_light(across) {
                // The lit triangle runs a -> b: the side keeps that edge and closes it
                // away from the light, so its front faces outward.
                let a = v[k];
                let b = v[(k + 1u) % 3u];
                let at = atomicAdd(&args.sides.count, 6u);
                covered += put(at, x.caps_first, 2u * b, 2u * a, 2u * a + 1u);
                covered += put(at + 3u, x.caps_first, 2u * b, 2u * a + 1u, 2u * b + 1u);
                let line = x.lines_first + atomicAdd(&args.lines.count, 2u);
                if line + 2u <= x.capacity {
                    indices[line] = 2u * a;
                    indices[line + 1u] = 2u * b;
                }
            }
        }
        if x.caps != 0u {
            // The near cap in place, the far cap at infinity and reversed.
            let at = x.caps_first + atomicAdd(&args.caps.count, 6u);
            covered += put(at, x.lines_first, 2u * v.x, 2u * v.y, 2u * v.z);
            covered += put(at + 3u, x.lines_first, 2u * v.x + 1u, 2u * v.z + 1u, 2u * v.y + 1u);
        }
    }
    // The workgroup's sum, halving: every lane reaches each barrier.
    partial[lane] = covered;
    workgroupBarrier();
    for (var half = GROUP / 2u; half > 0u; half >>= 1u) {
        if lane < half {
            partial[lane] += partial[lane + half];
        }
        workgroupBarrier();
    }
    if lane == 0u {
        partial_coverage[group.x] = partial[0];
    }
}
