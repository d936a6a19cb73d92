// Light maps, as the lecture states them: a texture over the surface (the light
// map); for every texel, as a point of the object, the visible lights and the
// colour from the lighting model (baked on the CPU); at render time the texture is
// blended with the surface's base texture. Fast to draw: one texture read.

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light1: vec4<f32>, // the lights as baked: xyz, w = 1 when on
    light2: vec4<f32>,
    eye_position: vec4<f32>,
    // The receiver's frame: origin C, tangents u and v (u.w: its size, v.w: its
    // map's side in texels).
    plane_point: vec4<f32>,
    tangent_u: vec4<f32>,
    tangent_v: vec4<f32>,
    // xy: the atlas's size in texels; z: the receiver's texels per world unit.
    atlas: vec4<f32>,
    // The pinned pixel's texel: xy; z = 1 in the receiver's map, 2 in the atlas.
    pin: vec4<f32>,
};

// The pinned pixel's texel, tinted in the view (the inspector talks about it).
fn mark_pinned(color: vec3<f32>, texel: vec2<f32>, which: f32) -> vec3<f32> {
    let on = u.pin.z == which && all(floor(texel) == u.pin.xy);
    return select(color, mix(color, vec3<f32>(1.0, 0.85, 0.1), 0.65), on);
}

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var light_map: texture_2d<f32>;
@group(0) @binding(2) var map_sampler: sampler;
// The occluders' atlas: R = baked light, G and B = light 1's and light 2's cast
// visibility (what no other surface blocks).
@group(0) @binding(3) var atlas_map: texture_2d<f32>;

@vertex
fn vs_main(v: SceneVertex) -> SceneVaryings {
    return scene_varyings(v, u.clip_from_world);
}

// An occluder vertex carries its place in the atlas.
struct AtlasVertex {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
    @location(3) uv: vec2<f32>,
};

struct AtlasVaryings {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
    @location(3) uv: vec2<f32>,
};

@vertex
fn vs_atlas(v: AtlasVertex) -> AtlasVaryings {
    var out: AtlasVaryings;
    out.clip = u.clip_from_world * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.albedo = v.albedo;
    out.uv = v.uv;
    return out;
}

// The receiver's base texture: a faint checker, so the light map's texels can be
// compared with the surface detail they are blended over.
fn base_texture(uv: vec2<f32>) -> f32 {
    let c = floor(uv * 10.0);
    return select(1.0, 0.9, (i32(c.x) + i32(c.y)) % 2 == 0);
}

// Texel density as a colour: how many texels cover this pixel's world area, over
// the receiver's texels per world area (1 on the receiver). Blue: coarser than the
// floor, green: the same, red: finer.
fn density_colour(world: vec3<f32>, texels: vec2<f32>) -> vec3<f32> {
    let area = length(cross(dpdx(world), dpdy(world)));
    let texel_area = abs(dpdx(texels).x * dpdy(texels).y - dpdx(texels).y * dpdy(texels).x);
    let ratio = texel_area / max(area * u.atlas.z * u.atlas.z, 1e-12);
    let t = clamp(log2(max(ratio, 1e-6)) * 0.5 + 0.5, 0.0, 1.0); // ratio 1/4: 0, 1: 0.5, 4: 1
    return mix(mix(vec3<f32>(0.1, 0.25, 0.9), vec3<f32>(0.15, 0.8, 0.2), min(t * 2.0, 1.0)), vec3<f32>(0.9, 0.15, 0.1), max(t * 2.0 - 1.0, 0.0));
}

// The receiver's map coordinates of a point, 0..1 over its side.
fn receiver_uv(world: vec3<f32>) -> vec2<f32> {
    let p = world - u.plane_point.xyz;
    let size = u.tangent_u.w;
    return vec2<f32>(dot(p, u.tangent_u.xyz) / size + 0.5, dot(p, u.tangent_v.xyz) / size + 0.5);
}

@fragment
fn fs_receiver(in: SceneVaryings) -> SceneOut {
    let uv = receiver_uv(in.world);
    // R: baked direct light (Lambert * visibility); G: baked visibility.
    let baked = textureSampleLevel(light_map, map_sampler, uv, 0.0);
    let color = in.albedo * base_texture(uv) * (AMBIENT + (1.0 - AMBIENT) * baked.r);
    return scene_out(mark_pinned(color, uv * u.tangent_v.w, 1.0), baked.g);
}

// Whether the triangle faces a light (w = 1 when on): its attached shadow.
fn faces(light: vec4<f32>, face: vec3<f32>, position: vec3<f32>) -> f32 {
    return light.w * select(0.0, 1.0, dot(face, light.xyz - position) > 0.0);
}

// An occluder's visibility from its atlas texel: each baked light's cast
// visibility (G, B) where the triangle faces that light.
fn occluder_visibility(world: vec3<f32>, baked: vec4<f32>) -> f32 {
    let face = face_normal(world, u.eye_position.xyz);
    let on = max(u.light1.w + u.light2.w, 1.0);
    return (faces(u.light1, face, world) * baked.g + faces(u.light2, face, world) * baked.b) / on;
}

// The occluders, light-mapped through the atlas: the baked light, and the mask.
@fragment
fn fs_occluder(in: AtlasVaryings) -> SceneOut {
    let baked = textureSampleLevel(atlas_map, map_sampler, in.uv, 0.0);
    let color = in.albedo * (AMBIENT + (1.0 - AMBIENT) * baked.r);
    return scene_out(mark_pinned(color, in.uv * u.atlas.xy, 2.0), occluder_visibility(in.world, baked));
}

// The texel-density view: entry points of their own rather than a branch, which a
// software rasteriser (SwiftShader) would pay for in the lit view's every pixel
// even where it is not taken. The same masks as the lit ones.
@fragment
fn fs_receiver_density(in: SceneVaryings) -> SceneOut {
    let uv = receiver_uv(in.world);
    let texels = uv * u.tangent_v.w;
    let visibility = textureSampleLevel(light_map, map_sampler, uv, 0.0).g;
    return scene_out(mark_pinned(density_colour(in.world, texels), texels, 1.0), visibility);
}

@fragment
fn fs_occluder_density(in: AtlasVaryings) -> SceneOut {
    let texels = in.uv * u.atlas.xy;
    let visibility = occluder_visibility(in.world, textureSampleLevel(atlas_map, map_sampler, in.uv, 0.0));
    return scene_out(mark_pinned(density_colour(in.world, texels), texels, 2.0), visibility);
}
