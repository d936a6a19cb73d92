// An image drawn into a viewport rectangle: the app's view of the lesson's
// offscreen target and the shadow-maps lesson's inset of its depth map. Texels are
// fetched, not sampled (no sampler, no blending): on a CPU rasteriser this pass is
// about as cheap as a full-screen pass can be. The `smooth` entry points filter
// bilinearly, for a view rendered at fewer pixels than the screen has (phones
// whose pixel ratio is above the app's cap, see `RENDER_MAX_PPP` in app.rs).

@group(0) @binding(0) var image: texture_2d<f32>;

struct ImageOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_image(@builtin(vertex_index) i: u32) -> ImageOut {
    // One triangle covering the viewport.
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    var out: ImageOut;
    out.clip = vec4<f32>(xy, 0.0, 1.0);
    out.uv = vec2<f32>(xy.x * 0.5 + 0.5, 0.5 - xy.y * 0.5);
    return out;
}

fn fetch(uv: vec2<f32>) -> vec4<f32> {
    let size = textureDimensions(image);
    let texel = min(vec2<u32>(uv * vec2<f32>(size)), size - 1u);
    return textureLoad(image, texel, 0);
}

// Bilinear between the four nearest texels (texel centres at half-integers).
fn bilinear(uv: vec2<f32>) -> vec4<f32> {
    let size = textureDimensions(image);
    let p = max(uv * vec2<f32>(size) - 0.5, vec2<f32>(0.0));
    let last = size - 1u;
    let a = min(vec2<u32>(p), last);
    let b = min(a + 1u, last);
    let f = fract(p);
    let top = mix(textureLoad(image, a, 0), textureLoad(image, vec2<u32>(b.x, a.y), 0), f.x);
    let bottom = mix(textureLoad(image, vec2<u32>(a.x, b.y), 0), textureLoad(image, b, 0), f.x);
    return mix(top, bottom, f.y);
}

fn to_linear(c: vec4<f32>) -> vec4<f32> {
    let rgb = clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    let linear = select(pow((rgb + 0.055) / 1.055, vec3<f32>(2.4)), rgb / 12.92, rgb <= vec3<f32>(0.04045));
    return vec4<f32>(linear, c.a);
}

// Into a target that stores what it is given (the images are sRGB-encoded bytes).
@fragment
fn fs_image(in: ImageOut) -> @location(0) vec4<f32> {
    return fetch(in.uv);
}

// Into an sRGB target, which encodes on write: decode first so the bytes survive.
@fragment
fn fs_image_to_srgb(in: ImageOut) -> @location(0) vec4<f32> {
    return to_linear(fetch(in.uv));
}

@fragment
fn fs_image_smooth(in: ImageOut) -> @location(0) vec4<f32> {
    return bilinear(in.uv);
}

@fragment
fn fs_image_smooth_to_srgb(in: ImageOut) -> @location(0) vec4<f32> {
    return to_linear(bilinear(in.uv));
}
