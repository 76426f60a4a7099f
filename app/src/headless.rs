//! Render whole frames of the app with no window and no display: the same
//! app code and viewport renderer as the window, into an offscreen texture.

use egui_wgpu::wgpu;
use image::RgbaImage;

use crate::app::GfxApp;

/// Give up waiting for the GPU after this long (a software rasteriser on a
/// busy machine can be slow, but never this slow).
const WAIT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(20);
/// egui settles its layout within a few frames; once nothing is computed in
/// the background, never run more than this.
const MAX_FRAMES: usize = 8;
/// How often a figure looks again at background work it waits for.
const BUSY_POLL: std::time::Duration = std::time::Duration::from_millis(10);

#[derive(Debug, thiserror::Error)]
pub enum HeadlessError {
    #[error("no graphics adapter could be opened for offscreen rendering: {0}")]
    NoAdapter(String),
    #[error("the image size {0}\u{00d7}{1} is not allowed (each side must be 16 to 8192 pixels)")]
    BadSize(u32, u32),
    #[error("rendering failed: {0}")]
    Render(String),
    #[error(
        "the scene was not ready after {seconds} s: still {what} (give it longer with --timeout)"
    )]
    StillRunning { what: String, seconds: u64 },
}

/// The environment variable that picks the adapter for figures and the
/// screenshot tests: unset or `cpu` prefers the software rasteriser
/// (lavapipe) whatever GPUs the machine has, so reference images are
/// reproduced wherever it exists; `gpu` prefers a hardware adapter; any
/// other value picks the first adapter whose name or backend contains it
/// (case ignored), e.g. `nvidia` or `gl`.
pub const ADAPTER_ENV: &str = "GFXLAB_ADAPTER";

/// Which adapter the tests and figures should take, from [`ADAPTER_ENV`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum AdapterChoice {
    Software,
    Hardware,
    Named(String),
}

impl AdapterChoice {
    pub fn from_env() -> Self {
        Self::parse(std::env::var(ADAPTER_ENV).ok().as_deref())
    }

    pub fn parse(value: Option<&str>) -> Self {
        match value.map(str::trim) {
            None | Some("" | "cpu") => Self::Software,
            Some("gpu") => Self::Hardware,
            Some(name) => Self::Named(name.to_lowercase()),
        }
    }

    /// The adapter to use among `adapters`, or why none fits.
    ///
    /// # Errors
    /// When there is no adapter, or none matches a named choice (the
    /// message lists those there are).
    pub fn pick<'a, T>(
        &self,
        adapters: &'a [T],
        info: impl Fn(&T) -> wgpu::AdapterInfo,
    ) -> Result<&'a T, String> {
        let describe_all = || {
            adapters
                .iter()
                .map(|a| describe(&info(a)))
                .collect::<Vec<_>>()
                .join("; ")
        };
        // Native backends before GL, then the device kinds in order.
        let backend_rank = |info: &wgpu::AdapterInfo| match info.backend {
            wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12 => 0,
            wgpu::Backend::Gl => 1,
            wgpu::Backend::BrowserWebGpu | wgpu::Backend::Noop => 2,
        };
        let device_rank = |info: &wgpu::AdapterInfo, software_first: bool| {
            let software = info.device_type == wgpu::DeviceType::Cpu;
            let kind = match info.device_type {
                wgpu::DeviceType::DiscreteGpu => 0,
                wgpu::DeviceType::IntegratedGpu => 1,
                _ => 2,
            };
            (software != software_first, kind)
        };
        let best = |software_first: bool, keep: &dyn Fn(&wgpu::AdapterInfo) -> bool| {
            adapters.iter().filter(|a| keep(&info(a))).min_by_key(|a| {
                let info = info(a);
                (device_rank(&info, software_first), backend_rank(&info))
            })
        };
        match self {
            Self::Software => best(true, &|_| true),
            Self::Hardware => best(false, &|_| true),
            Self::Named(name) => best(true, &|info: &wgpu::AdapterInfo| {
                info.name.to_lowercase().contains(name.as_str())
                    || info
                        .backend
                        .to_string()
                        .to_lowercase()
                        .contains(name.as_str())
            }),
        }
        .ok_or_else(|| match self {
            Self::Named(name) if !adapters.is_empty() => format!(
                "{ADAPTER_ENV}={name} matches none of the graphics adapters here ({})",
                describe_all()
            ),
            _ => "no graphics adapter was found".to_owned(),
        })
    }
}

/// An adapter in words: its name, backend and kind, e.g. "llvmpipe (LLVM
/// 19.1.7, 256 bits), Vulkan, software".
pub fn describe(info: &wgpu::AdapterInfo) -> String {
    let kind = match info.device_type {
        wgpu::DeviceType::Cpu => "software",
        wgpu::DeviceType::DiscreteGpu => "discrete GPU",
        wgpu::DeviceType::IntegratedGpu => "integrated GPU",
        wgpu::DeviceType::VirtualGpu => "virtual GPU",
        wgpu::DeviceType::Other => "other",
    };
    format!("{}, {}, {kind}", info.name, info.backend)
}

/// The wgpu set-up for figures and the screenshot tests: no display, no
/// browser backend, and the adapter [`AdapterChoice::from_env`] names.
pub fn wgpu_setup() -> egui_wgpu::WgpuSetup {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup
        .instance_descriptor
        .backends
        .remove(wgpu::Backends::BROWSER_WEBGPU);
    // Debug builds name every GPU object (`InstanceFlags::DEBUG`, through
    // vkSetDebugUtilsObjectNameEXT). The Vulkan loader of Debian 13 (1.4.309)
    // and Fedora 42 (1.4.313) crashes in that call now and then when devices
    // are made on several threads at once, as the parallel screenshot tests
    // do (seen with Mesa 25.0.7's lavapipe; wgpu issue 5270). Names are only
    // for GPU debuggers: `WGPU_DEBUG=1` asks for them.
    if std::env::var_os("WGPU_DEBUG").is_none() {
        setup
            .instance_descriptor
            .flags
            .remove(wgpu::InstanceFlags::DEBUG);
    }
    let choice = AdapterChoice::from_env();
    setup.native_adapter_selector = Some(std::sync::Arc::new(move |adapters, _surface| {
        choice.pick(adapters, wgpu::Adapter::get_info).cloned()
    }));
    egui_wgpu::WgpuSetup::CreateNew(setup)
}

/// Create a wgpu render state without any window or display connection.
pub fn create_render_state() -> Result<egui_wgpu::RenderState, HeadlessError> {
    let setup = wgpu_setup();
    let instance = pollster::block_on(setup.new_instance());
    let config = egui_wgpu::WgpuConfiguration {
        wgpu_setup: setup,
        ..Default::default()
    };
    pollster::block_on(egui_wgpu::RenderState::create(
        &config,
        &instance,
        None,
        egui_wgpu::RendererOptions::PREDICTABLE,
    ))
    .map_err(|e| HeadlessError::NoAdapter(e.to_string()))
}

/// How a figure is drawn: the window's size in points, how many pixels a
/// point is (2 or 4 for slides and print), and whether the 3D views'
/// background is left transparent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Figure {
    pub size: [u32; 2],
    pub scale: f32,
    pub transparent: bool,
}

impl Figure {
    /// A window of `size` pixels, one a point, opaque.
    pub fn of_size(size: [u32; 2]) -> Self {
        Self {
            size,
            scale: 1.0,
            transparent: false,
        }
    }

    /// The picture's size in pixels.
    pub fn pixels(&self) -> [u32; 2] {
        self.size
            .map(|side| (side as f32 * self.scale).round() as u32)
    }
}

/// Run the app at `size` (pixels) until its background builds and
/// measurements are done (at most `wait`), then for a few frames more, and
/// return the last frame.
pub fn render_frames(
    app: &mut GfxApp,
    ctx: &egui::Context,
    render_state: &egui_wgpu::RenderState,
    size: [u32; 2],
    wait: std::time::Duration,
) -> Result<RgbaImage, HeadlessError> {
    render_figure(app, ctx, render_state, Figure::of_size(size), wait)
}

/// [`render_frames`] for a [`Figure`]: the window laid out at its size in
/// points and drawn `scale` pixels a point.
pub fn render_figure(
    app: &mut GfxApp,
    ctx: &egui::Context,
    render_state: &egui_wgpu::RenderState,
    figure: Figure,
    wait: std::time::Duration,
) -> Result<RgbaImage, HeadlessError> {
    check_size(figure)?;
    let output = settle(
        app,
        ctx,
        Some(render_state),
        figure,
        wait,
        &mut |app, ui| {
            app.frame_ui(ui);
        },
    )?;
    paint_output(ctx, render_state, output, figure)
}

/// One diagram of the topic on screen (`id`, one of [`GfxApp::diagrams`])
/// alone, at the figure's size and scale; with `figure.transparent` only
/// the diagram's own parts are drawn.
pub fn render_diagram(
    app: &mut GfxApp,
    ctx: &egui::Context,
    render_state: &egui_wgpu::RenderState,
    id: &str,
    figure: Figure,
    wait: std::time::Duration,
) -> Result<RgbaImage, HeadlessError> {
    check_size(figure)?;
    let output = diagram_output(app, ctx, Some(render_state), id, figure, wait)?;
    paint_output(ctx, render_state, output, figure)
}

/// The shapes of one diagram (see [`render_diagram`]) once the topic's
/// background work for it is done: what an SVG of it is written from. No
/// GPU is needed (`render_state` is only for the fonts' and views'
/// textures when there is one).
pub fn diagram_output(
    app: &mut GfxApp,
    ctx: &egui::Context,
    render_state: Option<&egui_wgpu::RenderState>,
    id: &str,
    figure: Figure,
    wait: std::time::Duration,
) -> Result<egui::FullOutput, HeadlessError> {
    if !app.diagrams().iter().any(|d| d.id == id) {
        return Err(HeadlessError::Render(format!("there is no diagram {id}")));
    }
    let background = !figure.transparent;
    settle(app, ctx, render_state, figure, wait, &mut |app, ui| {
        app.diagram_ui(ui, id, background);
    })
}

fn check_size(figure: Figure) -> Result<(), HeadlessError> {
    let size = figure.pixels();
    if !(16..=8192).contains(&size[0]) || !(16..=8192).contains(&size[1]) {
        return Err(HeadlessError::BadSize(size[0], size[1]));
    }
    Ok(())
}

fn paint_output(
    ctx: &egui::Context,
    render_state: &egui_wgpu::RenderState,
    output: egui::FullOutput,
    figure: Figure,
) -> Result<RgbaImage, HeadlessError> {
    let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
    paint(
        render_state,
        &primitives,
        figure.pixels(),
        output.pixels_per_point,
        figure.transparent,
    )
}

/// Runs frames of `draw` at the figure's size until the app's background
/// builds and measurements are done (at most `wait`), then a few more, and
/// returns the last frame's output (its textures already handed to
/// `render_state` when there is one).
fn settle(
    app: &mut GfxApp,
    ctx: &egui::Context,
    render_state: Option<&egui_wgpu::RenderState>,
    figure: Figure,
    wait: std::time::Duration,
    draw: &mut dyn FnMut(&mut GfxApp, &mut egui::Ui),
) -> Result<egui::FullOutput, HeadlessError> {
    crate::viewport::set_transparent_background(ctx, figure.transparent);
    let screen = egui::Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(figure.size[0] as f32, figure.size[1] as f32),
    );
    let mut output = None;
    let started = std::time::Instant::now();
    // Frames since the background work (if any) was done.
    let mut idle_frames = 0;
    for frame in 0usize.. {
        let mut input = egui::RawInput {
            screen_rect: Some(screen),
            time: Some(frame as f64 / 60.0),
            ..Default::default()
        };
        input
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .native_pixels_per_point = Some(figure.scale);
        let mut full = ctx.run_ui(input, |ui| draw(app, ui));
        match render_state {
            Some(render_state) => apply_textures(render_state, &mut full.textures_delta),
            // Vectors need no textures: the font atlas is not drawn from.
            None => full.textures_delta.clear(),
        }
        // Settled once nothing asks for an immediate repaint (a delayed one,
        // such as a worker's poll, does not hold up a figure) and nothing is
        // computed for the scene any more.
        let immediate = full
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .is_some_and(|v| v.repaint_delay.is_zero());
        output = Some(full);
        if let Some(what) = app.busy() {
            if started.elapsed() >= wait {
                return Err(HeadlessError::StillRunning {
                    what,
                    seconds: wait.as_secs(),
                });
            }
            idle_frames = 0;
            std::thread::sleep(BUSY_POLL);
            continue;
        }
        idle_frames += 1;
        if (idle_frames >= 2 && !immediate) || idle_frames >= MAX_FRAMES {
            break;
        }
    }
    output.ok_or_else(|| HeadlessError::Render("no frame was produced".to_owned()))
}

/// `image` as the bytes of a PNG file.
pub fn encode_png(image: &RgbaImage) -> Result<Vec<u8>, String> {
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| format!("could not encode the PNG: {e}"))?;
    Ok(png)
}

/// The part of a figure (`image`, drawn `scale` pixels a point) that `rect`
/// (in points) covers, such as the topic's view alone.
pub fn crop(image: &RgbaImage, rect: egui::Rect, scale: f32) -> Option<RgbaImage> {
    let bounds = egui::Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(image.width() as f32, image.height() as f32),
    );
    let rect = egui::Rect::from_min_max(rect.min * scale, rect.max * scale).intersect(bounds);
    if !rect.is_positive() {
        return None;
    }
    let (x, y) = (rect.min.x.round() as u32, rect.min.y.round() as u32);
    let (w, h) = (rect.width().round() as u32, rect.height().round() as u32);
    Some(
        image::imageops::crop_imm(
            image,
            x,
            y,
            w.min(image.width() - x),
            h.min(image.height() - y),
        )
        .to_image(),
    )
}

fn apply_textures(render_state: &egui_wgpu::RenderState, delta: &mut egui::TexturesDelta) {
    let mut renderer = render_state.renderer.write();
    // Order does not matter: each texture id is set independently.
    #[expect(clippy::iter_over_hash_type)]
    for (id, images) in delta.set.drain() {
        for image in images {
            renderer.update_texture(&render_state.device, &render_state.queue, id, &image);
        }
    }
    #[expect(clippy::iter_over_hash_type)]
    for id in delta.free.drain() {
        renderer.free_texture(&id);
    }
}

fn paint(
    render_state: &egui_wgpu::RenderState,
    primitives: &[egui::ClippedPrimitive],
    size: [u32; 2],
    pixels_per_point: f32,
    transparent: bool,
) -> Result<RgbaImage, HeadlessError> {
    let device = &render_state.device;
    let queue = &render_state.queue;
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: size,
        pixels_per_point,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("headless frame"),
        size: wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: render_state.target_format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("headless frame"),
    });
    let mut renderer = render_state.renderer.write();
    let user_buffers = renderer.update_buffers(device, queue, &mut encoder, primitives, &screen);
    {
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("headless frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(if transparent {
                            wgpu::Color::TRANSPARENT
                        } else {
                            wgpu::Color::BLACK
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                ..Default::default()
            })
            .forget_lifetime();
        renderer.render(&mut pass, primitives, &screen);
    }
    drop(renderer);
    queue.submit(
        user_buffers
            .into_iter()
            .chain(std::iter::once(encoder.finish())),
    );
    read_texture(device, queue, &texture, render_state.target_format)
}

/// Copy a 2D colour texture back to the CPU.
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    format: wgpu::TextureFormat,
) -> Result<RgbaImage, HeadlessError> {
    let width = texture.width();
    let height = texture.height();
    let unpadded = width as usize * 4;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as usize;
    let padded = unpadded.div_ceil(align) * align;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("frame read-back"),
        size: (padded * height as usize) as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("frame read-back"),
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded as u32),
                rows_per_image: None,
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    let submission = queue.submit(std::iter::once(encoder.finish()));
    let (sender, receiver) = std::sync::mpsc::channel();
    let slice = buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, move |result| {
        let _ = sender.send(result);
    });
    device
        .poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: Some(WAIT_TIMEOUT),
        })
        .map_err(|e| HeadlessError::Render(format!("waiting for the GPU: {e}")))?;
    receiver
        .recv()
        .map_err(|e| HeadlessError::Render(e.to_string()))?
        .map_err(|e| HeadlessError::Render(e.to_string()))?;
    let data = slice
        .get_mapped_range()
        .map_err(|e| HeadlessError::Render(e.to_string()))?;
    let mut pixels = Vec::with_capacity(unpadded * height as usize);
    for row in data.chunks_exact(padded) {
        pixels.extend_from_slice(row.get(..unpadded).unwrap_or(row));
    }
    drop(data);
    buffer.unmap();
    if format == wgpu::TextureFormat::Bgra8Unorm {
        for px in pixels.chunks_exact_mut(4) {
            px.swap(0, 2);
        }
    }
    RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| HeadlessError::Render("read-back size mismatch".to_owned()))
}

/// Convenience for one-off figures: a fresh context and render state; the
/// figure waits at most `wait` for the scene's background work.
pub fn render_app_once(
    build: impl FnOnce(&egui::Context, egui_wgpu::RenderState) -> GfxApp,
    size: [u32; 2],
    wait: std::time::Duration,
) -> Result<RgbaImage, HeadlessError> {
    render_app_figure(build, Figure::of_size(size), false, wait)
}

/// [`render_app_once`] for a [`Figure`]; with `view_only`, the topic's view
/// alone.
pub fn render_app_figure(
    build: impl FnOnce(&egui::Context, egui_wgpu::RenderState) -> GfxApp,
    figure: Figure,
    view_only: bool,
    wait: std::time::Duration,
) -> Result<RgbaImage, HeadlessError> {
    let render_state = create_render_state()?;
    let ctx = egui::Context::default();
    let mut app = build(&ctx, render_state.clone());
    let image = render_figure(&mut app, &ctx, &render_state, figure, wait)?;
    if !view_only {
        return Ok(image);
    }
    crop(&image, app.view_rect(), figure.scale)
        .ok_or_else(|| HeadlessError::Render("the view was not drawn".to_owned()))
}

#[cfg(test)]
mod tests {
    use super::{AdapterChoice, describe, wgpu};

    fn adapter(
        name: &str,
        device_type: wgpu::DeviceType,
        backend: wgpu::Backend,
    ) -> wgpu::AdapterInfo {
        wgpu::AdapterInfo {
            name: name.to_owned(),
            vendor: 0,
            device: 0,
            device_type,
            device_pci_bus_id: String::new(),
            driver: String::new(),
            driver_info: String::new(),
            backend,
            subgroup_min_size: 8,
            subgroup_max_size: 8,
            transient_saves_memory: None,
            limit_bucket: None,
        }
    }

    /// A laptop with a GPU, its GL twin, and lavapipe and llvmpipe.
    fn machine() -> Vec<wgpu::AdapterInfo> {
        use wgpu::{Backend, DeviceType};
        vec![
            adapter(
                "NVIDIA GeForce RTX 4060",
                DeviceType::DiscreteGpu,
                Backend::Vulkan,
            ),
            adapter(
                "Intel(R) Graphics",
                DeviceType::IntegratedGpu,
                Backend::Vulkan,
            ),
            adapter(
                "llvmpipe (LLVM 19.1.7, 256 bits)",
                DeviceType::Cpu,
                Backend::Gl,
            ),
            adapter(
                "llvmpipe (LLVM 19.1.7, 256 bits)",
                DeviceType::Cpu,
                Backend::Vulkan,
            ),
        ]
    }

    fn picked(value: Option<&str>) -> Result<String, String> {
        let adapters = machine();
        AdapterChoice::parse(value)
            .pick(&adapters, Clone::clone)
            .map(describe)
    }

    #[test]
    fn the_software_rasteriser_is_preferred_whatever_gpus_there_are() {
        let lavapipe = "llvmpipe (LLVM 19.1.7, 256 bits), vulkan, software";
        assert_eq!(picked(None).as_deref(), Ok(lavapipe));
        assert_eq!(picked(Some("cpu")).as_deref(), Ok(lavapipe));
        assert_eq!(
            picked(Some("gpu")).as_deref(),
            Ok("NVIDIA GeForce RTX 4060, vulkan, discrete GPU")
        );
        assert_eq!(
            picked(Some("Intel")).as_deref(),
            Ok("Intel(R) Graphics, vulkan, integrated GPU")
        );
        assert_eq!(
            picked(Some("gl")).as_deref(),
            Ok("llvmpipe (LLVM 19.1.7, 256 bits), gl, software")
        );
    }

    #[test]
    fn a_choice_that_matches_nothing_says_what_there_is() {
        let error = picked(Some("radeon")).expect_err("no such adapter");
        assert!(
            error.starts_with("GFXLAB_ADAPTER=radeon matches none"),
            "{error}"
        );
        assert!(
            error.contains("NVIDIA GeForce RTX 4060, vulkan, discrete GPU"),
            "{error}"
        );
        let none: [wgpu::AdapterInfo; 0] = [];
        assert_eq!(
            AdapterChoice::Software.pick(&none, Clone::clone),
            Err("no graphics adapter was found".to_owned())
        );
    }
}
