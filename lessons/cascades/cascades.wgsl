// Cascaded shadow maps for a sun (Engel 2006; Dimitrov 2007; Zhang et al. 2006's
// split scheme; Valient 2008's stabilisation): (1) split the walker's view by
// depth; (2) fit the sun's orthographic projection to each slice; (3) render each
// slice's depth into one layer of a texture array; (4) from the camera, read the
// layer whose slice holds the pixel's depth. The matrices and splits come from
// the CPU (crate::truth::cascades), the same math the tests measure.

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    // Light space from world: the sun's view, the same for every cascade.
    sun_view: mat4x4<f32>,
    // Cascade i's orthographic projection of light space: it scales and offsets
    // each axis, clip = scale * light + offset. Four vectors, not four matrices:
    // the cascade differs from pixel to pixel, and a matrix picked per pixel is
    // sixteen loads per pixel where a vector is four (on a CPU rasteriser, each
    // a gather over the pixels of a quad).
    cascade_scale: array<vec4<f32>, 4>,
    cascade_offset: array<vec4<f32>, 4>,
    // The picture's eye (for the side the viewer sees).
    eye: vec4<f32>,
    // The walker's eye and unit forward: cascades are chosen by depth along it,
    // whichever camera draws the picture.
    walker_eye: vec4<f32>,
    walker_forward: vec4<f32>,
    // Unit vector toward the sun.
    toward: vec4<f32>,
    // The far split of cascade i (view depth, metres).
    splits: vec4<f32>,
    // The world size of cascade i's texels (the larger side).
    texel: vec4<f32>,
    near: f32,
    // The blend band, as a share of a cascade's depth range.
    blend: f32,
    count: u32,
    // 1: tint by cascade; 2: the texels-per-pixel heatmap; 4: no shadows past the
    // last split (the view's fits; one map over the scene covers every depth).
    flags: u32,
    resolution: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
};

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var maps: texture_depth_2d_array;
@group(0) @binding(2) var map_sampler: sampler_comparison;

// ---- Step 3: depth from the sun, one cascade at a time ----------------------------

// Each cascade's view (the prelude's LightView), bound alone in its depth pass at
// that cascade's offset.
@group(0) @binding(3) var<uniform> light_view: LightView;

@vertex
fn vs_depth(v: SceneVertex) -> @builtin(position) @invariant vec4<f32> {
    return light_view.clip_from_world * vec4<f32>(v.position, 1.0);
}

// ---- Step 4: the camera pass --------------------------------------------------------

@vertex
fn vs_main(v: SceneVertex) -> SceneVaryings {
    return scene_varyings(v, u.clip_from_world);
}

// Where `p` falls in cascade i's light clip space.
fn cascade_clip(i: u32, p: vec3<f32>) -> vec3<f32> {
    let light = (u.sun_view * vec4<f32>(p, 1.0)).xyz;
    return u.cascade_scale[i].xyz * light + u.cascade_offset[i].xyz;
}

// Whether the sun reaches `world` by cascade i's map: 1 lit, 0 shadow. The point
// moves off its surface by 1.5 of the cascade's texels along the normal and 2 cm
// toward the sun first (crate::truth::depth_map::Offset, which tests/cascades.rs
// measures): a texel's depth is the surface's at the texel's centre, so without the
// offset a lit surface shadows itself between centres ("acne").
fn lit_in(i: u32, world: vec3<f32>, face: vec3<f32>) -> f32 {
    let p = world + face * (1.5 * u.texel[i]) + u.toward.xyz * 0.02;
    let ndc = cascade_clip(i, p);
    if any(abs(ndc.xy) > vec2<f32>(1.0)) | (ndc.z < 0.0) | (ndc.z > 1.0) {
        return 1.0; // off the map: the map knows nothing, call it lit
    }
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    return textureSampleCompareLevel(maps, map_sampler, uv, i32(i), ndc.z);
}

// Where `world` falls on cascade i's map, in texels.
fn texel_of(i: u32, world: vec3<f32>) -> vec2<f32> {
    let ndc = cascade_clip(i, world).xy;
    return vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * u.resolution;
}

// The cascades' colours: red, green, blue, yellow from the nearest (the orbit
// view's frusta and the inset are drawn in the same).
fn cascade_color(i: u32) -> vec3<f32> {
    var colors = array<vec3<f32>, 4>(
        vec3<f32>(1.0, 0.25, 0.2),
        vec3<f32>(0.25, 0.85, 0.3),
        vec3<f32>(0.25, 0.45, 1.0),
        vec3<f32>(1.0, 0.85, 0.2),
    );
    return colors[min(i, 3u)];
}

// Texels per pixel, log2, as a colour: red where one texel spreads over several
// pixels (below 1: blocky edges), green near 1, blue where texels are wasted.
fn heat(texels_per_pixel: f32) -> vec3<f32> {
    let t = clamp(log2(max(texels_per_pixel, 1e-6)) / 3.0, -1.0, 1.0);
    let green = vec3<f32>(0.2, 0.8, 0.25);
    return select(mix(green, vec3<f32>(0.1, 0.3, 1.0), t), mix(green, vec3<f32>(1.0, 0.15, 0.1), -t), t < 0.0);
}

@fragment
fn fs_main(in: SceneVaryings) -> SceneOut {
    let eye = u.eye.xyz;
    let face = face_normal(in.world, eye);
    let depth = dot(in.world - u.walker_eye.xyz, u.walker_forward.xyz);
    // The cascade holding this depth, counted without a branch so that the
    // derivatives below stay in uniform control flow.
    var i = 0u;
    for (var k = 0u; k + 1u < u.count; k++) {
        i += select(0u, 1u, depth > u.splits[k]);
    }
    let t = texel_of(i, in.world);
    let texels_per_pixel = max(length(dpdx(t)), length(dpdy(t)));

    let toward = u.toward.xyz;
    var vis = 0.0;
    // Outside the view's slices (past the shadow distance, or behind the walker's
    // near plane, which the orbit view and the inset show) no map holds the point.
    let beyond = (u.flags & 4u) != 0u && (depth > u.splits[u.count - 1u] || depth < u.near);
    if beyond {
        vis = select(0.0, 1.0, dot(face, toward) > 0.0); // no map here: lit where it faces the sun
    } else if dot(face, toward) > 0.0 {
        vis = lit_in(i, in.world, face);
        // The blend band: over the last `blend` of this cascade's depth range, fade
        // into the next cascade's verdict, so no seam shows where they meet.
        if i + 1u < u.count && u.blend > 0.0 {
            let d0 = select(u.splits[max(i, 1u) - 1u], u.near, i == 0u);
            let d1 = u.splits[i];
            let band = u.blend * (d1 - d0);
            let s = (depth - (d1 - band)) / band;
            if s > 0.0 {
                vis = mix(vis, lit_in(i + 1u, in.world, face), min(s, 1.0));
            }
        }
    }
    let normal = toward_viewer(normalize(in.normal), in.world, eye);
    var color = lambert(in.albedo, normal, toward, vis);
    let on_map = all(t >= vec2<f32>(0.0)) && all(t <= vec2<f32>(u.resolution));
    let inside = !beyond && on_map;
    if (u.flags & 1u) != 0u && inside {
        color = mix(color, cascade_color(i) * (0.35 + 0.65 * max(vis, 0.3)), 0.35);
    }
    if (u.flags & 2u) != 0u && inside {
        color = mix(color, heat(texels_per_pixel), 0.55);
    }
    return scene_out(color, vis);
}
