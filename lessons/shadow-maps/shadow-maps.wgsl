// Shadow maps (Williams 1978, "Casting curved shadows on curved surfaces"), as the
// lecture states them: (1) render the scene from the light into a depth texture;
// (2) render from the camera and project the map onto the objects: a point is lit
// when its depth seen from the light is not behind the depth stored in the map.

// The filter is built into the camera pass's pipeline, not read from a uniform: PCF
// is a pipeline-overridable constant, and the lesson builds one pipeline with it on,
// one with it off ("none" and "hardware" differ only in the sampler they read the
// map through). A branch on a uniform would keep the PCF loop in every fragment's
// code, and a software rasteriser (SwiftShader: WebGL2 without a GPU) pays for it
// even where it is not taken: a fifth of the camera pass. Engines do the same with
// shader variants, one per option.
override PCF: bool = false;

struct Uniforms {
    clip_from_world: mat4x4<f32>,
    light_clip_from_world: mat4x4<f32>,
    light_position: vec4<f32>,
    eye_position: vec4<f32>,
    // Unit direction the light's frustum looks along (its depth axis).
    light_axis: vec4<f32>,
    // World units the compared point moves toward the light (constant part) ...
    constant_bias: f32,
    // ... plus this many map texels' footprint times sin(angle between normal and
    // light axis) / cos(angle between normal and ray): slope-scaled, for depth along
    // the light's axis, so it follows the map resolution.
    slope_bias: f32,
    // PCF's N (when the pipeline has PCF on).
    pcf_size: u32,
    tan_half_fov: f32,
    map_size: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
};

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
// One comparison sampler: nearest for "none" and PCF taps, linear for the hardware
// 2×2 filter. (One, not two: WebGL2 cannot read one texture through two samplers.)
@group(0) @binding(2) var shadow_sampler: sampler_comparison;

// ---- Step 1: depth from the light -------------------------------------------------

// The light's view (the prelude's LightView), bound alone in the light passes: the
// map they write cannot be bound too.
@group(0) @binding(3) var<uniform> light_view: LightView;

@vertex
fn vs_depth(v: SceneVertex) -> @builtin(position) @invariant vec4<f32> {
    return light_view.clip_from_world * vec4<f32>(v.position, 1.0);
}

// The inset's picture of the map: the same view from the light, drawn as an image
// (near bright, far dark) by a small pass of its own, because WebGL2 cannot read a
// depth texture's texels.
struct DepthPreview {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) distance: f32,
};

@vertex
fn vs_depth_preview(v: SceneVertex) -> DepthPreview {
    var out: DepthPreview;
    out.clip = light_view.clip_from_world * vec4<f32>(v.position, 1.0);
    out.distance = out.clip.w; // depth along the light's axis
    return out;
}

@fragment
fn fs_depth_preview(in: DepthPreview) -> @location(0) vec4<f32> {
    let t = clamp((in.distance - light_view.near) / (light_view.far - light_view.near), 0.0, 1.0);
    return vec4<f32>(vec3<f32>(0.95 - 0.85 * t), 1.0); // display grey, not lit
}

// ---- Step 2: the camera pass --------------------------------------------------------

@vertex
fn vs_main(v: SceneVertex) -> SceneVaryings {
    return scene_varyings(v, u.clip_from_world);
}

// Percentage-closer filtering (Reeves, Salesin & Cook 1987, "Rendering antialiased
// shadows with depth maps"): average depth *comparisons*, not depths, over a
// (2*floor(N/2) + 1)^2 kernel (N = 4 and N = 5 both take 5×5 texels).
fn pcf(uv: vec2<f32>, depth: f32, size: u32) -> f32 {
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    let r = i32(size / 2u);
    var sum = 0.0;
    for (var y = -r; y <= r; y++) {
        for (var x = -r; x <= r; x++) {
            sum += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2<f32>(f32(x), f32(y)) * texel, depth);
        }
    }
    let n = f32(2 * r + 1);
    return sum / (n * n);
}

// How much of the light reaches `world` (1 lit, 0 shadow), per the map.
fn visibility(world: vec3<f32>, face: vec3<f32>) -> f32 {
    let to_light = normalize(u.light_position.xyz - world);
    let cos_theta = dot(face, to_light);
    if cos_theta <= 0.0 {
        return 0.0; // facing away from the light: no map needed
    }
    // Bias: the map stores one depth per texel, so a lit surface is compared with
    // its own depth taken a little beside it, in front or behind: "shadow acne".
    // Across one texel the stored depth (measured along the light's axis) changes
    // by the texel's footprint × sin(normal, axis) / cos(normal, ray): the slope.
    // Move the compared point toward the light by a constant plus that much.
    let slope = min(length(cross(face, u.light_axis.xyz)) / cos_theta, 10.0);
    let w = (u.light_clip_from_world * vec4<f32>(world, 1.0)).w; // depth along the light's axis
    let texel_footprint = 2.0 * w * u.tan_half_fov / u.map_size;
    let biased = world + to_light * (u.constant_bias + u.slope_bias * texel_footprint * slope);
    let clip = u.light_clip_from_world * vec4<f32>(biased, 1.0);
    if clip.w <= 0.0 {
        return 1.0;
    }
    let ndc = clip.xyz / clip.w;
    // `|`, not `||`: all four tests at once, without a branch for each.
    if any(abs(ndc.xy) > vec2<f32>(1.0)) | (ndc.z < 0.0) | (ndc.z > 1.0) {
        return 1.0; // outside the light's frustum: the map knows nothing, call it lit
    }
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if PCF {
        return pcf(uv, ndc.z, u.pcf_size);
    }
    // One comparison: a single texel (nearest) or the hardware's 2×2 blend (linear).
    return textureSampleCompareLevel(shadow_map, shadow_sampler, uv, ndc.z);
}

@fragment
fn fs_main(in: SceneVaryings) -> SceneOut {
    let eye = u.eye_position.xyz;
    let face = face_normal(in.world, eye);
    let vis = visibility(in.world, face);
    let normal = toward_viewer(normalize(in.normal), in.world, eye);
    let to_light = normalize(u.light_position.xyz - in.world);
    return scene_out(lambert(in.albedo, normal, to_light, vis), vis);
}
