// An image drawn 1:1 into a viewport rectangle: the app's view of the lesson's
// offscreen target and the shadow-maps lesson's inset of its depth map. Texels are
// fetched, not sampled (no sampler, no filtering, no blending): on a CPU
// rasteriser this pass is about as cheap as a full-screen pass can be.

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

// Into a target that stores what it is given (the images are sRGB-encoded bytes).
@fragment
fn fs_image(in: ImageOut) -> @location(0) vec4<f32> {
    return fetch(in.uv);
}

// Into an sRGB target, which encodes on write: decode first so the bytes survive.
@fragment
fn fs_image_to_srgb(in: ImageOut) -> @location(0) vec4<f32> {
    let c = fetch(in.uv);
    let rgb = clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    let linear = select(pow((rgb + 0.055) / 1.055, vec3<f32>(2.4)), rgb / 12.92, rgb <= vec3<f32>(0.04045));
    return vec4<f32>(linear, c.a);
}
