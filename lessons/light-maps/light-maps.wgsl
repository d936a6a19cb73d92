// Light maps, as the lecture states them: a texture over the surface (the light
// map); for every texel, as a point of the object, the visible lights and the
// colour from the lighting model (baked on the CPU); at render time the texture is
// blended with the surface's base texture. Fast to draw: one texture read.

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light1: vec4<f32>, // xyz, w = 1 when on (for the occluders, which are not baked)
    light2: vec4<f32>,
    eye_position: vec4<f32>,
    // The receiver's frame: origin C, tangents u and v (w: its size).
    plane_point: vec4<f32>,
    tangent_u: vec4<f32>,
    tangent_v: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var light_map: texture_2d<f32>;
@group(0) @binding(2) var map_sampler: sampler;

@vertex
fn vs_main(v: SceneVertex) -> SceneVaryings {
    return scene_varyings(v, u.clip_from_world);
}

// The receiver's base texture: a faint checker, so the light map's texels can be
// compared with the surface detail they are blended over.
fn base_texture(uv: vec2<f32>) -> f32 {
    let c = floor(uv * 10.0);
    return select(1.0, 0.9, (i32(c.x) + i32(c.y)) % 2 == 0);
}

@fragment
fn fs_receiver(in: SceneVaryings) -> SceneOut {
    let p = in.world - u.plane_point.xyz;
    let size = u.tangent_u.w;
    let uv = vec2<f32>(dot(p, u.tangent_u.xyz) / size + 0.5, dot(p, u.tangent_v.xyz) / size + 0.5);
    // R: baked direct light (Lambert × visibility); G: baked visibility.
    let baked = textureSampleLevel(light_map, map_sampler, uv, 0.0);
    let color = in.albedo * base_texture(uv) * (AMBIENT + (1.0 - AMBIENT) * baked.r);
    return scene_out(color, baked.g);
}

fn light_term(light: vec4<f32>, position: vec3<f32>, normal: vec3<f32>) -> f32 {
    return light.w * max(dot(normal, normalize(light.xyz - position)), 0.0);
}

// The occluders are not light-mapped here: lit directly, without shadows.
@fragment
fn fs_occluder(in: SceneVaryings) -> SceneOut {
    let eye = u.eye_position.xyz;
    let n = toward_viewer(normalize(in.normal), in.world, eye);
    let face = face_normal(in.world, eye);
    let on = max(u.light1.w + u.light2.w, 1.0);
    let diffuse = (light_term(u.light1, in.world, n) + light_term(u.light2, in.world, n)) / on;
    let faces = (u.light1.w * select(0.0, 1.0, dot(face, u.light1.xyz - in.world) > 0.0) + u.light2.w * select(0.0, 1.0, dot(face, u.light2.xyz - in.world) > 0.0)) / on;
    return scene_out(in.albedo * (AMBIENT + (1.0 - AMBIENT) * diffuse), faces);
}
