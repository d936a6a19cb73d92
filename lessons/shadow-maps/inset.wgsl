// An image drawn 1:1 into a viewport rectangle (the shadow-maps lesson's view
// of its depth map). Texels are fetched, not sampled: no sampler is needed.

@group(0) @binding(0) var image: texture_2d<f32>;

struct InsetOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_inset(@builtin(vertex_index) i: u32) -> InsetOut {
    // One triangle covering the viewport.
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    var out: InsetOut;
    out.clip = vec4<f32>(xy, 0.0, 1.0);
    out.uv = vec2<f32>(xy.x * 0.5 + 0.5, 0.5 - xy.y * 0.5);
    return out;
}

@fragment
fn fs_inset(in: InsetOut) -> @location(0) vec4<f32> {
    let size = textureDimensions(image);
    let texel = min(vec2<u32>(in.uv * vec2<f32>(size)), size - 1u);
    return textureLoad(image, texel, 0);
}
