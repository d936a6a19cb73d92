// Vertex shadows, as the lecture states them: at each vertex, find which lights it
// sees (on the CPU: the `visibility` vertex attribute); compute the vertex colour
// with the lighting model; fill the triangle with Gouraud shading (the colour is
// interpolated, not recomputed per pixel).

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light1: vec4<f32>, // xyz position, w = 1 when on
    light2: vec4<f32>,
    eye_position: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    // Interpolated across the triangle: that is the technique, and its flaw.
    @location(0) color: vec3<f32>,
    @location(1) visibility: f32,
};

// One light's share of the Lambert term at a vertex, with its visibility.
fn light_term(light: vec4<f32>, position: vec3<f32>, normal: vec3<f32>, visible: f32) -> f32 {
    let to_light = normalize(light.xyz - position);
    return light.w * visible * max(dot(normal, to_light), 0.0);
}

@vertex
fn vs_main(v: SceneVertex, @location(3) visible: vec2<f32>) -> Varyings {
    let n = normalize(v.normal);
    let lights_on = max(u.light1.w + u.light2.w, 1.0);
    // Each light carries 1/(lights on) of the direct light, so two never saturate.
    let diffuse = (light_term(u.light1, v.position, n, visible.x) + light_term(u.light2, v.position, n, visible.y)) / lights_on;
    var out: Varyings;
    out.clip = u.clip_from_world * vec4<f32>(v.position, 1.0);
    out.color = v.albedo * (AMBIENT + (1.0 - AMBIENT) * diffuse);
    out.visibility = (u.light1.w * visible.x + u.light2.w * visible.y) / lights_on;
    return out;
}

@fragment
fn fs_main(in: Varyings) -> SceneOut {
    return scene_out(in.color, in.visibility);
}
