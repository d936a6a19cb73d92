// Stencil shadow volumes, the lecture's three steps: (1) draw the scene lit by the
// ambient light only, with depth; (2) draw the shadow volumes into the stencil
// buffer (depth test on, depth writes off) so that shadowed pixels get a non-zero
// count; (3) draw the lit scene where the stencil is zero.

struct Uniforms {
    // Infinite far plane: the volumes reach infinity (w = 0) and must not be clipped.
    clip_from_world: mat4x4<f32>,
    light_position: vec4<f32>,
    eye_position: vec4<f32>,
    overlay_color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

@vertex
fn vs_scene(v: SceneVertex) -> SceneVaryings {
    return scene_varyings(v, u.clip_from_world);
}

// Step 1: ambient only (what a shadowed pixel keeps); the mask says "shadow".
@fragment
fn fs_ambient(in: SceneVaryings) -> SceneOut {
    return scene_out(in.albedo * AMBIENT, 0.0);
}

// Step 3, where the stencil count is zero: the full lighting model.
@fragment
fn fs_lit(in: SceneVaryings) -> SceneOut {
    let eye = u.eye_position.xyz;
    let to_light = normalize(u.light_position.xyz - in.world);
    let vis = select(0.0, 1.0, dot(face_normal(in.world, eye), to_light) > 0.0);
    let normal = toward_viewer(normalize(in.normal), in.world, eye);
    return scene_out(lambert(in.albedo, normal, to_light, vis), vis);
}

// Step 2: the volumes, homogeneous (w = 0 at infinity); no colour.
@vertex
fn vs_volume(@location(0) position: vec4<f32>) -> @builtin(position) vec4<f32> {
    return u.clip_from_world * position;
}

@fragment
fn fs_volume() -> SceneOut {
    var out: SceneOut;
    out.color = vec4<f32>(0.0);
    out.mask = vec4<f32>(0.0);
    return out;
}

// "Show volumes": the same triangles, translucent, over the image.
@fragment
fn fs_volume_overlay() -> @location(0) vec4<f32> {
    return u.overlay_color;
}

// "Show stencil": a full-screen triangle per stencil count k (vertices 3k..3k+3),
// each drawn where the stencil equals k: the count as a colour map.
struct CountOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) count: u32,
};

@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> CountOut {
    let i = index % 3u;
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    var out: CountOut;
    out.clip = vec4<f32>(xy, 0.0, 1.0);
    out.count = index / 3u;
    return out;
}

// Counts 1, 2, 3, 4+ and the wrapped negatives (255 = −1, 254 = −2), which only a
// broken count (z-pass with the camera in a volume) produces.
@fragment
fn fs_stencil_color(in: CountOut) -> @location(0) vec4<f32> {
    var palette = array<vec4<f32>, 6>(
        vec4<f32>(0.2, 0.4, 1.0, 0.55),
        vec4<f32>(0.1, 0.8, 0.5, 0.55),
        vec4<f32>(1.0, 0.8, 0.1, 0.55),
        vec4<f32>(1.0, 0.3, 0.1, 0.55),
        vec4<f32>(1.0, 0.1, 0.9, 0.65),
        vec4<f32>(0.7, 0.1, 1.0, 0.65),
    );
    return palette[min(in.count, 5u)];
}

// "Show volumes" where the GPU extruded them (extrude.wgsl): the silhouette edges
// it listed, as lines over the image, in the CPU path's colour for them.
@fragment
fn fs_silhouette() -> @location(0) vec4<f32> {
    return vec4<f32>(encode_srgb(vec3<f32>(1.0, 0.9, 0.2)), 1.0);
}
