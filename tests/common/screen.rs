//! A lesson's frame drawn into the screen's pass against the same frame in a
//! target (src/gpu/screen.rs): the screen is larger than the view, which sits
//! inside it off the origin as the view sits beside the controls, cleared to the
//! view's background (`SCREEN_CLEAR`), with a panel's `Fill` left of the view.

use shadowlab::course::stage::Stage;
use shadowlab::gpu::screen::{Fill, SCREEN_CLEAR, SCREEN_DEPTH_FORMAT};
use shadowlab::gpu::{read_texture_rgba8, Gpu, Target};

/// Where the view starts on the screen.
pub const AT: (u32, u32) = (48, 12);
/// The panel's colour, filled left of the view; the rest of the screen outside the
/// view keeps the clear colour.
pub const PANEL: [u8; 4] = [27, 27, 27, 255];

/// The screen around a view of `w`×`h`.
pub fn screen_size((w, h): (u32, u32)) -> (u32, u32) {
    (w + 64, h + 20)
}

pub fn clear_rgba() -> [u8; 4] {
    let c = |v: f64| (v * 255.0).round() as u8;
    [c(SCREEN_CLEAR.r), c(SCREEN_CLEAR.g), c(SCREEN_CLEAR.b), 255]
}

/// The frame in a colour-only target (the view's kind), RGBA.
pub fn target_picture(gpu: &Gpu, stage: &mut Stage, (w, h): (u32, u32)) -> Vec<u8> {
    let target = Target::colour_only(gpu, w, h).unwrap();
    stage.render(gpu, &target);
    read_texture_rgba8(gpu, &target.color).unwrap()
}

/// The screen after one frame of the lesson's screen draws, RGBA whatever the format.
pub fn screen_picture(
    gpu: &Gpu,
    stage: &mut Stage,
    format: wgpu::TextureFormat,
    (w, h): (u32, u32),
) -> Vec<u8> {
    let screen = screen_size((w, h));
    let draws = stage.render_on_screen(gpu, format, (w, h)).expect("the lesson draws on the screen");
    let texture = |format, usage| gpu.texture_2d("test screen", screen, format, usage);
    use wgpu::TextureUsages as U;
    let color = texture(format, U::RENDER_ATTACHMENT | U::COPY_SRC);
    let depth = texture(SCREEN_DEPTH_FORMAT, U::RENDER_ATTACHMENT);
    let (color_view, depth_view) =
        (color.create_view(&Default::default()), depth.create_view(&Default::default()));
    let c = |v: u8| v as f64 / 255.0;
    let panel =
        Fill::new(gpu, format, wgpu::Color { r: c(PANEL[0]), g: c(PANEL[1]), b: c(PANEL[2]), a: 1.0 });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("test screen"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(SCREEN_CLEAR),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        pass.set_viewport(0.0, 0.0, AT.0 as f32, screen.1 as f32, 0.0, 1.0);
        panel.draw(&mut pass);
        let view = [AT.0 as f32, AT.1 as f32, w as f32, h as f32];
        pass.set_viewport(view[0], view[1], view[2], view[3], 0.0, 1.0);
        draws(&mut pass, view);
    }
    gpu.queue.submit([encoder.finish()]);
    let mut pixels = read_texture_rgba8(gpu, &color).unwrap();
    if format == wgpu::TextureFormat::Bgra8Unorm {
        pixels.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
    }
    pixels
}
