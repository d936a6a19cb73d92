// Soft shadows from one shadow map, five ways: hard, PCF (Reeves et al. 1987),
// PCSS (Fernando 2005), VSM (Donnelly & Lauritzen 2006), ESM (Annen et al. 2008).
// The map holds d (depth along the light's axis, 0..1 near to far) and d²; VSM
// and ESM blur it (across, then down). Float32 is not filterable everywhere, so
// the camera pass filters by hand. The method is a constant of the pipeline.
override METHOD: u32 = 0u; // 0 hard, 1 PCF, 2 PCSS, 3 VSM, 4 ESM
override BLUR_DOWN: bool = false; // the blur pass's direction: across (x) or down (y)

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light_clip_from_world: mat4x4<f32>,
    light_position: vec4<f32>,
    eye_position: vec4<f32>,
    light_axis: vec4<f32>,
    bias: f32,
    slope_bias: f32,
    light_near: f32,
    light_far: f32,
    tan_half_fov: f32,
    map_size: f32,
    // The light's diameter (side), world units.
    light_size: f32,
    pcf_radius: i32,
    search_samples: u32,
    filter_samples: u32,
    blur_radius: i32,
    min_variance: f32,
    bleed: f32,
    esm_c: f32,
    _pad0: f32,
    _pad1: f32,
};

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var map: texture_2d<f32>;

// ---- Step 1: depth (and depth²) from the light -------------------------------------

struct LightVaryings {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) distance: f32,
};

// The light's view (the prelude's LightView), bound alone in the light pass.
@group(0) @binding(3) var<uniform> light_view: LightView;

@vertex
fn vs_light(v: SceneVertex) -> LightVaryings {
    var out: LightVaryings;
    out.clip = light_view.clip_from_world * vec4<f32>(v.position, 1.0);
    out.distance = out.clip.w; // along the light's axis
    return out;
}

// Depth along the light's axis, 0 at the near plane and 1 at the far one (the
// camera pass's; the light pass scales by its view's range, the same numbers).
fn scaled_depth(distance: f32) -> f32 {
    return (distance - u.light_near) / (u.light_far - u.light_near);
}

@fragment
fn fs_light(in: LightVaryings) -> @location(0) vec4<f32> {
    let d = (in.distance - light_view.near) / (light_view.far - light_view.near);
    return vec4<f32>(d, d * d, 0.0, 1.0);
}

// ---- Step 1b: the separable blur (VSM and ESM) --------------------------------------

struct BlurVaryings {
    @builtin(position) clip: vec4<f32>,
};

@vertex
fn vs_blur(@builtin(vertex_index) i: u32) -> BlurVaryings {
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    return BlurVaryings(vec4<f32>(xy, 0.0, 1.0));
}

fn texel(p: vec2<i32>) -> vec2<f32> {
    let last = vec2<i32>(textureDimensions(map)) - 1;
    return textureLoad(map, clamp(p, vec2<i32>(0), last), 0).rg;
}

// A box of 2r + 1 texels along one axis. ESM averages exp(c·d), stored as its
// log over c from the largest tap: nothing overflows, whatever c is.
@fragment
fn fs_blur(in: BlurVaryings) -> @location(0) vec4<f32> {
    let p = vec2<i32>(in.clip.xy);
    let step = select(vec2<i32>(1, 0), vec2<i32>(0, 1), BLUR_DOWN);
    let r = u.blur_radius;
    let n = f32(2 * r + 1);
    if METHOD == 4u {
        var top = -1e9;
        for (var k = -r; k <= r; k++) {
            top = max(top, texel(p + step * k).r);
        }
        var sum = 0.0;
        for (var k = -r; k <= r; k++) {
            sum += exp(u.esm_c * (texel(p + step * k).r - top));
        }
        return vec4<f32>(top + log(sum / n) / u.esm_c, 0.0, 0.0, 1.0);
    }
    var m = vec2<f32>(0.0);
    for (var k = -r; k <= r; k++) {
        m += texel(p + step * k);
    }
    return vec4<f32>(m / n, 0.0, 1.0);
}

// ---- Step 2: the camera pass ---------------------------------------------------------

@vertex
fn vs_main(v: SceneVertex) -> SceneVaryings {
    return scene_varyings(v, u.clip_from_world);
}

// 1 where the stored depth at texel `t` is not in front of `d`.
fn lit_at(t: vec2<f32>, d: f32) -> f32 {
    return select(0.0, 1.0, d <= texel(vec2<i32>(floor(t))).r);
}

// Where a point lands in the map: texels across and down, and its scaled depth.
fn in_map(world: vec3<f32>) -> vec3<f32> {
    let clip = u.light_clip_from_world * vec4<f32>(world, 1.0);
    let ndc = clip.xy / clip.w;
    return vec3<f32>(vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * u.map_size, scaled_depth(clip.w));
}

// Receiver-plane depth bias (Isidoro 2006): the receiver's depth per map texel,
// from screen-space derivatives, so a wide kernel's taps compare against the
// receiver's plane there; at most 0.02 a texel (planes seen edge-on).
fn depth_gradient(m: vec3<f32>) -> vec2<f32> {
    let dx = dpdx(m);
    let dy = dpdy(m);
    let det = dx.x * dy.y - dx.y * dy.x;
    if abs(det) < 1e-12 {
        return vec2<f32>(0.0);
    }
    let g = vec2<f32>(dy.y * dx.z - dx.y * dy.z, dx.x * dy.z - dy.x * dx.z) / det;
    return clamp(g, vec2<f32>(-0.02), vec2<f32>(0.02));
}

// Vogel's spiral: sample k of n over the unit disc, turned by `spin` (radians).
fn vogel(k: u32, n: u32, spin: f32) -> vec2<f32> {
    let r = sqrt((f32(k) + 0.5) / f32(n));
    let a = f32(k) * 2.399963 + spin;
    return vec2<f32>(cos(a), sin(a)) * r;
}

// A turn per pixel (interleaved gradient noise, Jimenez 2014): noise, not bands.
fn spin(pixel: vec2<f32>) -> f32 {
    return 6.2831853 * fract(52.9829189 * fract(dot(pixel, vec2<f32>(0.06711056, 0.00583715))));
}

// The moments at a point between texel centres, bilinearly.
fn moments(t: vec2<f32>) -> vec2<f32> {
    let s = t - 0.5;
    let i = vec2<i32>(floor(s));
    let f = fract(s);
    let a = mix(texel(i), texel(i + vec2<i32>(1, 0)), f.x);
    let b = mix(texel(i + vec2<i32>(0, 1)), texel(i + vec2<i32>(1, 1)), f.x);
    return mix(a, b, f.y);
}

// PCSS's penumbra estimate, Fernando's similar triangles with distances from the
// light: w = (d_receiver − d_blocker) · w_light / d_blocker.
fn penumbra_width(receiver: f32, blocker: f32) -> f32 {
    return (receiver - blocker) * u.light_size / blocker;
}

// How much of the light reaches `world` (1 lit, 0 shadow), per the map.
fn visibility(world: vec3<f32>, face: vec3<f32>, pixel: vec2<f32>, grad: vec2<f32>) -> f32 {
    let to_light = normalize(u.light_position.xyz - world);
    let cos_theta = dot(face, to_light);
    if cos_theta <= 0.0 {
        return 0.0; // facing away from the light's centre
    }
    // The shadow-maps lesson's bias: constant + slope × one texel's footprint.
    let slope = min(length(cross(face, u.light_axis.xyz)) / cos_theta, 10.0);
    let z = (u.light_clip_from_world * vec4<f32>(world, 1.0)).w;
    let footprint = 2.0 * z * u.tan_half_fov / u.map_size; // one texel, world units at z
    let biased = world + to_light * (u.bias + u.slope_bias * footprint * slope);
    let clip = u.light_clip_from_world * vec4<f32>(biased, 1.0);
    if clip.w <= 0.0 {
        return 1.0;
    }
    let ndc = clip.xy / clip.w;
    if any(abs(ndc) > vec2<f32>(1.0)) {
        return 1.0; // outside the light's frustum: the map knows nothing, call it lit
    }
    let t = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * u.map_size; // texels
    let d = scaled_depth(clip.w);
    if METHOD == 0u {
        return lit_at(t, d);
    }
    if METHOD == 1u {
        let r = u.pcf_radius;
        var sum = 0.0;
        for (var y = -r; y <= r; y++) {
            for (var x = -r; x <= r; x++) {
                let o = vec2<f32>(f32(x), f32(y));
                sum += lit_at(t + o, d + dot(grad, o));
            }
        }
        let n = f32(2 * r + 1);
        return sum / (n * n);
    }
    if METHOD == 2u {
        // Blocker search: the light seen from the point, cut by the near plane.
        let near = u.light_near;
        let per_texel = u.map_size / (2.0 * u.tan_half_fov); // texels per unit angle
        let search = min(0.5 * u.light_size * (clip.w - near) / (clip.w * near) * per_texel, 128.0);
        let turn = spin(pixel);
        var blockers = 0.0;
        var depth_sum = 0.0;
        for (var k = 0u; k < u.search_samples; k++) {
            let o = vogel(k, u.search_samples, turn) * search;
            let stored = texel(vec2<i32>(floor(t + o))).r;
            if stored < d + dot(grad, o) {
                blockers += 1.0;
                depth_sum += stored;
            }
        }
        if blockers == 0.0 {
            return 1.0; // nothing in the way of any part of the light
        }
        let blocker = near + depth_sum / blockers * (u.light_far - near);
        // The penumbra on the receiver, then half of it as a radius in texels.
        let radius = max(0.5 * penumbra_width(clip.w, blocker) / footprint, 0.5);
        var sum = 0.0;
        for (var k = 0u; k < u.filter_samples; k++) {
            let o = vogel(k, u.filter_samples, turn) * radius;
            sum += lit_at(t + o, d + dot(grad, o));
        }
        return sum / f32(u.filter_samples);
    }
    if METHOD == 3u {
        // Chebyshev's one-sided bound: P(stored ≥ d) ≤ σ² / (σ² + (d − μ)²).
        let m = moments(t);
        if d <= m.x {
            return 1.0;
        }
        let variance = max(m.y - m.x * m.x, u.min_variance);
        let gap = d - m.x;
        let p = variance / (variance + gap * gap);
        // Light-bleeding reduction: cut the bound's tail below `bleed`, stretch the rest.
        return clamp((p - u.bleed) / (1.0 - u.bleed), 0.0, 1.0);
    }
    // ESM: exp(c·(z_avg − d)), z_avg the filtered log-average depth, clamped to 1.
    return clamp(exp(u.esm_c * (moments(t).x - d)), 0.0, 1.0);
}

@fragment
fn fs_main(in: SceneVaryings) -> SceneOut {
    let eye = u.eye_position.xyz;
    let face = face_normal(in.world, eye);
    let grad = depth_gradient(in_map(in.world));
    let vis = visibility(in.world, face, in.clip.xy, grad);
    let normal = toward_viewer(normalize(in.normal), in.world, eye);
    let to_light = normalize(u.light_position.xyz - in.world);
    return scene_out(lambert(in.albedo, normal, to_light, vis), vis);
}
