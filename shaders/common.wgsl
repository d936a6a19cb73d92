// Shared by every shader module (prepended by src/shaders.rs).

struct SceneVertex {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
};

// What a scene pass hands from vertex to fragment: world position, shading normal,
// albedo. The position is invariant: lessons that redraw the scene (depth test
// "equal", stencil marks) rely on the very same depths in every pass.
struct SceneVaryings {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
};

fn scene_varyings(v: SceneVertex, clip_from_world: mat4x4<f32>) -> SceneVaryings {
    var out: SceneVaryings;
    out.clip = clip_from_world * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.albedo = v.albedo;
    return out;
}

// One view of a shadow map's light pass (crate::gpu::shadow_map::LightView): where
// a vertex lands in the map, and the depth range along the light's axis. The lessons
// that render maps bind it at group 0, binding 3, as `light_view`, one per layer.
struct LightView {
    clip_from_world: mat4x4<f32>,
    near: f32,
    far: f32,
    _pad0: f32,
    _pad1: f32,
};

// Every scene pipeline writes the image and the mask (R = light visibility, A = covered).
struct SceneOut {
    @location(0) color: vec4<f32>,
    @location(1) mask: vec4<f32>,
};

// Light that reaches every surface regardless of shadows, so shadows stay readable.
const AMBIENT: f32 = 0.22;

// Lambert's cosine law with a visibility factor: the lecture's "lighting model".
fn lambert(albedo: vec3<f32>, normal: vec3<f32>, to_light: vec3<f32>, visibility: f32) -> vec3<f32> {
    let diffuse = max(dot(normal, to_light), 0.0) * visibility;
    return albedo * (AMBIENT + (1.0 - AMBIENT) * diffuse);
}

// Flip a normal to the side the viewer sees (the receiver is two-sided).
fn toward_viewer(normal: vec3<f32>, position: vec3<f32>, eye: vec3<f32>) -> vec3<f32> {
    return select(normal, -normal, dot(normal, eye - position) < 0.0);
}

// The true (flat) normal of the triangle under this fragment, from screen-space
// derivatives; it is what the reference ray caster uses, so the "faces the light"
// test of the mask matches it exactly, unlike the smooth shading normal.
fn face_normal(position: vec3<f32>, eye: vec3<f32>) -> vec3<f32> {
    let n = normalize(cross(dpdx(position), dpdy(position)));
    return toward_viewer(n, position, eye);
}

// Linear to sRGB-encoded (IEC 61966-2-1): the colour target stores display values.
// The curve's power segment, 1.055 c^(1/2.4) - 0.055, is taken from c and its square
// roots c^(1/2), c^(1/4), c^(1/8), with coefficients fitted to it: within 0.012 of
// one 8-bit level (the target keeps 8 bits; tests/srgb.rs checks it on the GPU).
// Square roots are one instruction where `pow` is a logarithm and an exponential;
// on a software rasteriser (SwiftShader, WebGL2 without a GPU) `pow` was an eighth
// of the shadow-maps camera pass.
fn encode_srgb(linear: vec3<f32>) -> vec3<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    let s1 = sqrt(c);
    let s2 = sqrt(s1);
    let s3 = sqrt(s2);
    let curve = -0.0175627763 * c + 0.642364987 * s1 + 0.712111105 * s2 - 0.336870191 * s3;
    return select(min(curve, vec3<f32>(1.0)), c * 12.92, c <= vec3<f32>(0.0031308));
}

fn scene_out(linear_color: vec3<f32>, visibility: f32) -> SceneOut {
    var out: SceneOut;
    out.color = vec4<f32>(encode_srgb(linear_color), 1.0);
    out.mask = vec4<f32>(visibility, 0.0, 0.0, 1.0);
    return out;
}
