// Projected (planar) shadows: the scene is drawn lit (no shadows), then every
// occluder a second time, flattened onto the receiver plane along the rays from
// the light, dark and blended. The stencil buffer implements the two fixes.

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light_position: vec4<f32>,
    eye_position: vec4<f32>,
    // Alpha of one light sample's shadow (opacity spread over N samples).
    sample_alpha: f32,
    // 1/N: how much one sample takes off the mask's visibility.
    sample_weight: f32,
    _pad0: f32,
    _pad1: f32,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

// ---- Pass 1: the scene, lit, without shadows ----------------------------------------

@vertex
fn vs_scene(v: SceneVertex) -> SceneVaryings {
    return scene_varyings(v, u.clip_from_world);
}

@fragment
fn fs_scene(in: SceneVaryings) -> SceneOut {
    let eye = u.eye_position.xyz;
    let to_light = normalize(u.light_position.xyz - in.world);
    // Visible unless the surface faces away; the cast shadows come in pass 2.
    let vis = select(0.0, 1.0, dot(face_normal(in.world, eye), to_light) > 0.0);
    let normal = toward_viewer(normalize(in.normal), in.world, eye);
    return scene_out(lambert(in.albedo, normal, to_light, 1.0), vis);
}

// ---- Pass 2: the flattened occluders ---------------------------------------------------

// Drawn twice, in a pass over the image and in a pass over the mask (their blends
// differ, and WebGL2 cannot blend two targets differently in one pass).

@vertex
fn vs_shadow(@location(0) on_plane: vec3<f32>) -> @builtin(position) vec4<f32> {
    return u.clip_from_world * vec4<f32>(on_plane, 1.0);
}

// Black at the sample's alpha: blending multiplies what is there by (1 − alpha).
@fragment
fn fs_shadow_color() -> @location(0) vec4<f32> {
    return vec4<f32>(0.0, 0.0, 0.0, u.sample_alpha);
}

// The mask's blend subtracts 1/N from the visibility and keeps alpha at 1.
@fragment
fn fs_shadow_mask() -> @location(0) vec4<f32> {
    return vec4<f32>(u.sample_weight, 0.0, 0.0, 1.0);
}
