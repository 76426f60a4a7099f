//! The viewport's wgpu renderer: draws a [`Scene`] into its own multisampled
//! colour + depth textures and resolves into a single-sample texture that egui
//! shows as an image. The same path runs in the window, in kittest and in the
//! headless screenshot command (kittest's own pass has no depth attachment).
//!
//! The pipelines, their bind-group layouts and the vertex layouts that feed
//! them stay together here: they must agree field for field, and reading
//! them side by side is how that is checked. What fills those vertices and
//! uniforms from a scene is in [`packing`].

use std::collections::{HashMap, HashSet};
use std::num::NonZeroU64;
use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use egui::Color32;
use egui_wgpu::wgpu::{self, util::DeviceExt as _};
use glam::{Mat4, Vec3};

mod packing;

pub use packing::gpu_bytes;
#[cfg(test)]
use packing::{MAX_STRIPES, material_params, triangle_count};
use packing::{MeshKey, SharedMesh, line_instances, mesh_params, mesh_vertices, point_instances};

use super::camera::OrbitCamera;
use super::scene::{Depth, Scene, Surface};

/// Colour format of the viewport image. egui treats it as gamma-encoded,
/// so the shaders encode to sRGB themselves.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Multisampling used when the adapter supports it (lavapipe does).
const WANTED_SAMPLES: u32 = 4;
/// Largest viewport image side; bigger requests are clamped.
pub const MAX_SIDE: u32 = 8192;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    clip_from_world: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    viewport: [f32; 4],
}

/// Mirrors `MeshParams` in viewport.wgsl (four `vec4<f32>`, 64 bytes).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct MeshParams {
    wire_color: [f32; 4],
    /// Wire width (px), surface opacity, 1 when the surface is drawn, unused.
    params: [f32; 4],
    /// Material number (see [`material_params`]), its parameter, unused ×2.
    material: [f32; 4],
    /// The colour of a mesh drawn from shared vertices.
    base_color: [f32; 4],
}

// Uniform structs are laid out in 16-byte steps; the WGSL struct is 64 bytes.
const _: () = assert!(size_of::<MeshParams>() == 64);

/// Meshes with more triangles than this are drawn from shared vertices and
/// an index buffer ([`SharedVertex`], smooth shading, one colour, no
/// wireframe) instead of one [`MeshVertex`] per corner: 24 bytes a vertex
/// and 12 a triangle, so a closed mesh (about half as many vertices as
/// triangles) takes about 24 bytes a triangle instead of 192.
pub const EXPANDED_UP_TO: usize = 1_500_000;

/// A vertex shared by the triangles around it (the large-mesh path).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct SharedVertex {
    position: [f32; 3],
    normal: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct MeshVertex {
    position: [f32; 3],
    normal: [f32; 3],
    color: [f32; 4],
    bary: [f32; 3],
    hide: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct LineInstance {
    p0: [f32; 3],
    p1: [f32; 3],
    color: [f32; 4],
    params: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct PointInstance {
    position: [f32; 3],
    color: [f32; 4],
    params: [f32; 4],
}

/// Linear RGBA (straight alpha) from an egui colour.
pub fn linear_rgba(color: Color32) -> [f32; 4] {
    let [r, g, b, a] = color.to_srgba_unmultiplied();
    [
        egui::ecolor::linear_f32_from_gamma_u8(r),
        egui::ecolor::linear_f32_from_gamma_u8(g),
        egui::ecolor::linear_f32_from_gamma_u8(b),
        f32::from(a) / 255.0,
    ]
}

/// Pipelines and layouts, built once per device and shared by every viewport.
pub struct Pipelines {
    samples: u32,
    globals_layout: wgpu::BindGroupLayout,
    mesh_layout: wgpu::BindGroupLayout,
    mesh_opaque: wgpu::RenderPipeline,
    mesh_blended: wgpu::RenderPipeline,
    shared_opaque: wgpu::RenderPipeline,
    shared_blended: wgpu::RenderPipeline,
    lines_tested: wgpu::RenderPipeline,
    lines_on_top: wgpu::RenderPipeline,
    points_tested: wgpu::RenderPipeline,
    points_on_top: wgpu::RenderPipeline,
}

fn uniform_layout(device: &wgpu::Device, label: &str, size: u64) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: NonZeroU64::new(size),
            },
            count: None,
        }],
    })
}

struct PipelineSpec<'a> {
    label: &'a str,
    vertex_entry: &'a str,
    fragment_entry: &'a str,
    buffer: wgpu::VertexBufferLayout<'a>,
    depth: Depth,
    depth_write: bool,
    blend: Option<wgpu::BlendState>,
    layout: &'a wgpu::PipelineLayout,
}

impl Pipelines {
    pub fn new(device: &wgpu::Device, adapter: &wgpu::Adapter) -> Self {
        let samples = if adapter
            .get_texture_format_features(COLOR_FORMAT)
            .flags
            .sample_count_supported(WANTED_SAMPLES)
            && adapter
                .get_texture_format_features(DEPTH_FORMAT)
                .flags
                .sample_count_supported(WANTED_SAMPLES)
        {
            WANTED_SAMPLES
        } else {
            1
        };
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("gfxlab viewport shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../viewport.wgsl").into()),
        });
        let globals_layout =
            uniform_layout(device, "viewport globals", size_of::<Globals>() as u64);
        let mesh_layout = uniform_layout(device, "viewport mesh", size_of::<MeshParams>() as u64);
        let mesh_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewport mesh layout"),
            bind_group_layouts: &[Some(&globals_layout), Some(&mesh_layout)],
            immediate_size: 0,
        });
        let overlay_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("viewport overlay layout"),
            bind_group_layouts: &[Some(&globals_layout)],
            immediate_size: 0,
        });

        let mesh_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x3, 4 => Float32x3];
        let mesh_buffer = wgpu::VertexBufferLayout {
            array_stride: size_of::<MeshVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &mesh_attributes,
        };
        let shared_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let shared_buffer = wgpu::VertexBufferLayout {
            array_stride: size_of::<SharedVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &shared_attributes,
        };
        let line_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x4];
        let line_buffer = wgpu::VertexBufferLayout {
            array_stride: size_of::<LineInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &line_attributes,
        };
        let point_attributes =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4, 2 => Float32x4];
        let point_buffer = wgpu::VertexBufferLayout {
            array_stride: size_of::<PointInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &point_attributes,
        };

        let build = |spec: PipelineSpec<'_>| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(spec.label),
                layout: Some(spec.layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(spec.vertex_entry),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: &[Some(spec.buffer)],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(spec.depth_write),
                    depth_compare: Some(match spec.depth {
                        Depth::Tested => wgpu::CompareFunction::LessEqual,
                        Depth::OnTop => wgpu::CompareFunction::Always,
                    }),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(spec.fragment_entry),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend: spec.blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        // Straight alpha over an opaque background; destination alpha stays 1.
        let over = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::SrcAlpha,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
        };
        let mesh = |label, vertex_entry, buffer, depth_write, blend| {
            build(PipelineSpec {
                label,
                vertex_entry,
                fragment_entry: "fs_mesh",
                buffer,
                depth: Depth::Tested,
                depth_write,
                blend,
                layout: &mesh_pipeline_layout,
            })
        };
        let overlay = |label, vertex_entry, fragment_entry, buffer, depth| {
            build(PipelineSpec {
                label,
                vertex_entry,
                fragment_entry,
                buffer,
                depth,
                depth_write: depth == Depth::Tested,
                blend: Some(over),
                layout: &overlay_layout,
            })
        };
        Self {
            samples,
            mesh_opaque: mesh(
                "viewport mesh (opaque)",
                "vs_mesh",
                mesh_buffer.clone(),
                true,
                None,
            ),
            mesh_blended: mesh(
                "viewport mesh (blended)",
                "vs_mesh",
                mesh_buffer,
                false,
                Some(over),
            ),
            shared_opaque: mesh(
                "viewport shared mesh (opaque)",
                "vs_mesh_shared",
                shared_buffer.clone(),
                true,
                None,
            ),
            shared_blended: mesh(
                "viewport shared mesh (blended)",
                "vs_mesh_shared",
                shared_buffer,
                false,
                Some(over),
            ),
            lines_tested: overlay(
                "viewport lines",
                "vs_line",
                "fs_line",
                line_buffer.clone(),
                Depth::Tested,
            ),
            lines_on_top: overlay(
                "viewport lines on top",
                "vs_line",
                "fs_line",
                line_buffer,
                Depth::OnTop,
            ),
            points_tested: overlay(
                "viewport points",
                "vs_point",
                "fs_point",
                point_buffer.clone(),
                Depth::Tested,
            ),
            points_on_top: overlay(
                "viewport points on top",
                "vs_point",
                "fs_point",
                point_buffer,
                Depth::OnTop,
            ),
            globals_layout,
            mesh_layout,
        }
    }

    /// The shared pipelines of this render state, built on first use.
    pub fn shared(render_state: &egui_wgpu::RenderState) -> Arc<Self> {
        let mut renderer = render_state.renderer.write();
        if let Some(existing) = renderer.callback_resources.get::<Arc<Self>>() {
            return Arc::clone(existing);
        }
        let built = Arc::new(Self::new(&render_state.device, &render_state.adapter));
        renderer.callback_resources.insert(Arc::clone(&built));
        built
    }

    pub fn samples(&self) -> u32 {
        self.samples
    }
}

struct Target {
    size: [u32; 2],
    multisampled: Option<wgpu::TextureView>,
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
    depth: wgpu::TextureView,
}

impl Target {
    fn new(device: &wgpu::Device, size: [u32; 2], samples: u32) -> Self {
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let texture = |label, format, sample_count, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let resolved = texture(
            "viewport colour",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let multisampled = (samples > 1).then(|| {
            texture(
                "viewport colour (multisampled)",
                COLOR_FORMAT,
                samples,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let depth = texture(
            "viewport depth",
            DEPTH_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&wgpu::TextureViewDescriptor::default());
        let resolved_view = resolved.create_view(&wgpu::TextureViewDescriptor::default());
        Self {
            size,
            multisampled,
            resolved,
            resolved_view,
            depth,
        }
    }
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    /// Corners to draw: vertices of the expanded path, indices of the shared one.
    count: u32,
    /// The shared path's index buffer (`None`: one vertex per corner).
    indices: Option<wgpu::Buffer>,
    params: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// Grows on demand; never shrinks.
struct InstanceBuffer {
    buffer: Option<wgpu::Buffer>,
    capacity: u64,
    label: &'static str,
}

impl InstanceBuffer {
    fn new(label: &'static str) -> Self {
        Self {
            buffer: None,
            capacity: 0,
            label,
        }
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let needed = bytes.len() as u64;
        if needed == 0 {
            return;
        }
        if self.buffer.is_none() || self.capacity < needed {
            let capacity = needed.next_power_of_two().max(4096);
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: capacity,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
            self.capacity = capacity;
        }
        if let Some(buffer) = &self.buffer {
            queue.write_buffer(buffer, 0, bytes);
        }
    }
}

/// One viewport's GPU side: its target textures, cached meshes and buffers.
pub struct ViewportRenderer {
    pipelines: Arc<Pipelines>,
    target: Option<Target>,
    texture_id: Option<egui::TextureId>,
    /// egui's renderer, which holds the target registered as `texture_id`
    /// until it is freed (on drop).
    egui_renderer: Arc<egui::mutex::RwLock<egui_wgpu::Renderer>>,
    globals: wgpu::Buffer,
    globals_bind_group: wgpu::BindGroup,
    meshes: HashMap<MeshKey, GpuMesh>,
    lines: InstanceBuffer,
    points: InstanceBuffer,
    /// Fingerprint of the last frame drawn; an identical frame is not redrawn
    /// (on a software rasteriser a redraw costs tens of milliseconds).
    last_frame: Option<u64>,
}

/// Everything a frame needs besides the scene.
pub struct FrameSpec {
    pub size: [u32; 2],
    pub camera: OrbitCamera,
    pub background: Color32,
    /// Pixels per point: line widths, dashes, point sizes and the wireframe
    /// are given in points and drawn this many pixels wide, so they keep
    /// their size beside the UI on a high-density screen or when the UI is
    /// scaled up (projector mode).
    pub scale: f32,
}

impl ViewportRenderer {
    pub fn new(render_state: &egui_wgpu::RenderState) -> Self {
        let pipelines = Pipelines::shared(render_state);
        let device = &render_state.device;
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewport globals"),
            size: size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("viewport globals"),
            layout: &pipelines.globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        Self {
            pipelines,
            target: None,
            texture_id: None,
            egui_renderer: render_state.renderer.clone(),
            globals,
            globals_bind_group,
            meshes: HashMap::new(),
            lines: InstanceBuffer::new("viewport lines"),
            points: InstanceBuffer::new("viewport points"),
            last_frame: None,
        }
    }

    /// The egui texture the view is shown with, once drawn.
    pub fn texture_id(&self) -> Option<egui::TextureId> {
        self.texture_id
    }

    /// Render `scene` and return the egui texture that shows the result.
    pub fn render(
        &mut self,
        render_state: &egui_wgpu::RenderState,
        frame: &FrameSpec,
        scene: &Scene,
    ) -> egui::TextureId {
        let device = &render_state.device;
        let queue = &render_state.queue;
        let size = [
            frame.size[0].clamp(1, MAX_SIDE),
            frame.size[1].clamp(1, MAX_SIDE),
        ];
        self.ensure_target(render_state, size);

        let aspect = size[0] as f32 / size[1] as f32;
        let camera = frame.camera;
        let (right, up) = camera.right_up();
        // Key light from the upper left behind the viewer.
        let light = (camera.backward() * 0.6 + up * 0.7 - right * 0.4).normalize_or_zero();
        let globals = Globals {
            clip_from_world: camera.clip_from_world(aspect).to_cols_array_2d(),
            eye: camera.eye().extend(1.0).to_array(),
            light_dir: light.extend(0.0).to_array(),
            viewport: [
                size[0] as f32,
                size[1] as f32,
                1.0 / size[0] as f32,
                1.0 / size[1] as f32,
            ],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));

        let scale = finite_scale(frame.scale);
        let (line_draws, line_bytes) = line_instances(scene, scale);
        let (point_draws, point_bytes) = point_instances(scene, scale);
        let fingerprint = frame_fingerprint(size, frame, scene, &line_bytes, &point_bytes);
        if self.last_frame == Some(fingerprint) && self.target.is_some() {
            return self.texture_id.unwrap_or_default();
        }
        self.last_frame = Some(fingerprint);
        self.sync_meshes(device, queue, scene, scale);
        self.lines.upload(device, queue, &line_bytes);
        self.points.upload(device, queue, &point_bytes);

        let Some(target) = &self.target else {
            return egui::TextureId::default();
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("viewport"),
        });
        {
            let background = linear_rgba(frame.background);
            let (view, resolve_target) = match &target.multisampled {
                Some(ms) => (ms, Some(&target.resolved_view)),
                None => (&target.resolved_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("viewport"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    resolve_target,
                    ops: wgpu::Operations {
                        // The shaders encode to sRGB, so the clear colour is given encoded too.
                        load: wgpu::LoadOp::Clear(srgb_clear(background)),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.globals_bind_group, &[]);

            let draw_meshes = |pass: &mut wgpu::RenderPass<'_>, blended: bool| {
                for scene_mesh in &scene.meshes {
                    let is_blended = !matches!(scene_mesh.surface, Surface::Opaque);
                    if is_blended != blended {
                        continue;
                    }
                    let Some(gpu) = self.meshes.get(&MeshKey::of(scene_mesh)) else {
                        continue;
                    };
                    let pipelines = &self.pipelines;
                    pass.set_pipeline(match (&gpu.indices, blended) {
                        (None, false) => &pipelines.mesh_opaque,
                        (None, true) => &pipelines.mesh_blended,
                        (Some(_), false) => &pipelines.shared_opaque,
                        (Some(_), true) => &pipelines.shared_blended,
                    });
                    pass.set_bind_group(1, &gpu.bind_group, &[]);
                    pass.set_vertex_buffer(0, gpu.vertices.slice(..));
                    if let Some(indices) = &gpu.indices {
                        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                        pass.draw_indexed(0..gpu.count, 0, 0..1);
                    } else {
                        pass.draw(0..gpu.count, 0..1);
                    }
                }
            };
            let draw_instances =
                |pass: &mut wgpu::RenderPass<'_>,
                 buffer: &InstanceBuffer,
                 draws: &[(Depth, std::ops::Range<u32>)],
                 depth: Depth,
                 pipeline: &wgpu::RenderPipeline| {
                    let Some(buffer) = &buffer.buffer else { return };
                    // One draw for each run of this depth's instances that
                    // lie next to each other (instances draw in order, so
                    // the picture is the same as one draw a set): each
                    // draw costs the browser's WebGL a round of calls.
                    let mut runs: Vec<std::ops::Range<u32>> = Vec::new();
                    for (_, range) in draws.iter().filter(|(d, r)| *d == depth && !r.is_empty()) {
                        match runs.last_mut() {
                            Some(run) if run.end == range.start => run.end = range.end,
                            _ => runs.push(range.clone()),
                        }
                    }
                    if runs.is_empty() {
                        return;
                    }
                    pass.set_pipeline(pipeline);
                    pass.set_vertex_buffer(0, buffer.slice(..));
                    for run in runs {
                        pass.draw(0..6, run);
                    }
                };

            draw_meshes(&mut pass, false);
            draw_instances(
                &mut pass,
                &self.lines,
                &line_draws,
                Depth::Tested,
                &self.pipelines.lines_tested,
            );
            draw_instances(
                &mut pass,
                &self.points,
                &point_draws,
                Depth::Tested,
                &self.pipelines.points_tested,
            );
            draw_meshes(&mut pass, true);
            draw_instances(
                &mut pass,
                &self.lines,
                &line_draws,
                Depth::OnTop,
                &self.pipelines.lines_on_top,
            );
            draw_instances(
                &mut pass,
                &self.points,
                &point_draws,
                Depth::OnTop,
                &self.pipelines.points_on_top,
            );
        }
        queue.submit(std::iter::once(encoder.finish()));
        self.texture_id.unwrap_or_default()
    }

    /// The resolved colour texture of the last frame (for read-back in tests).
    pub fn color_texture(&self) -> Option<&wgpu::Texture> {
        self.target.as_ref().map(|t| &t.resolved)
    }

    fn ensure_target(&mut self, render_state: &egui_wgpu::RenderState, size: [u32; 2]) {
        if self.target.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        self.last_frame = None;
        let target = Target::new(&render_state.device, size, self.pipelines.samples);
        let mut renderer = render_state.renderer.write();
        match self.texture_id {
            Some(id) => renderer.update_egui_texture_from_wgpu_texture(
                &render_state.device,
                &target.resolved_view,
                wgpu::FilterMode::Linear,
                id,
            ),
            None => {
                self.texture_id = Some(renderer.register_native_texture(
                    &render_state.device,
                    &target.resolved_view,
                    wgpu::FilterMode::Linear,
                ));
            }
        }
        self.target = Some(target);
    }

    fn sync_meshes(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        scale: f32,
    ) {
        let wanted: HashSet<MeshKey> = scene.meshes.iter().map(MeshKey::of).collect();
        self.meshes.retain(|key, _| wanted.contains(key));
        for scene_mesh in &scene.meshes {
            let key = MeshKey::of(scene_mesh);
            if !self.meshes.contains_key(&key) {
                let gpu = if let Some(shared) = SharedMesh::of(&scene_mesh.mesh) {
                    self.upload_shared(device, &shared)
                } else {
                    let vertices =
                        mesh_vertices(&scene_mesh.mesh, scene_mesh.shading, &scene_mesh.colors);
                    self.upload_mesh(device, &vertices)
                };
                self.meshes.insert(key, gpu);
            }
            if let Some(gpu) = self.meshes.get(&key) {
                let params = mesh_params(scene_mesh, gpu.indices.is_some(), scale);
                queue.write_buffer(&gpu.params, 0, bytemuck::bytes_of(&params));
            }
        }
    }

    fn upload_mesh(&self, device: &wgpu::Device, vertices: &[MeshVertex]) -> GpuMesh {
        let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("viewport mesh vertices"),
            contents: bytemuck::cast_slice(vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        self.mesh_with(device, vertex_buffer, vertices.len() as u32, None)
    }

    fn upload_shared(&self, device: &wgpu::Device, shared: &SharedMesh) -> GpuMesh {
        let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("viewport shared mesh vertices"),
            contents: bytemuck::cast_slice(&shared.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("viewport shared mesh indices"),
            contents: bytemuck::cast_slice(&shared.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        self.mesh_with(
            device,
            vertex_buffer,
            shared.indices.len() as u32,
            Some(index_buffer),
        )
    }

    fn mesh_with(
        &self,
        device: &wgpu::Device,
        vertex_buffer: wgpu::Buffer,
        count: u32,
        indices: Option<wgpu::Buffer>,
    ) -> GpuMesh {
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewport mesh params"),
            size: size_of::<MeshParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("viewport mesh params"),
            layout: &self.pipelines.mesh_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: params.as_entire_binding(),
            }],
        });
        GpuMesh {
            vertices: vertex_buffer,
            count,
            indices,
            params,
            bind_group,
        }
    }
}

impl Drop for ViewportRenderer {
    /// egui's renderer lets go of the target registered for this view: a
    /// view dropped (its topic replaced by a link or a walkthrough step)
    /// would otherwise keep its last target, a texture the size of the view.
    fn drop(&mut self) {
        if let Some(id) = self.texture_id.take() {
            self.egui_renderer.write().free_texture(&id);
        }
    }
}

/// A hash of everything that decides the pixels of a frame.
fn frame_fingerprint(
    size: [u32; 2],
    frame: &FrameSpec,
    scene: &Scene,
    line_bytes: &[u8],
    point_bytes: &[u8],
) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    size.hash(&mut h);
    let c = frame.camera;
    for x in c
        .target
        .to_array()
        .into_iter()
        .chain([c.yaw, c.pitch, c.distance, c.fov_y])
    {
        x.to_bits().hash(&mut h);
    }
    frame.background.to_array().hash(&mut h);
    for m in &scene.meshes {
        m.key.hash(&mut h);
        m.shading.hash(&mut h);
        // Surface, wireframe and material (whether a mesh is drawn from
        // shared vertices follows from its key, hashed above).
        bytemuck::bytes_of(&mesh_params(m, false, finite_scale(frame.scale))).hash(&mut h);
    }
    line_bytes.hash(&mut h);
    point_bytes.hash(&mut h);
    for set in &scene.lines {
        (set.depth == Depth::OnTop).hash(&mut h);
        set.segments.len().hash(&mut h);
    }
    for set in &scene.points {
        (set.depth == Depth::OnTop).hash(&mut h);
        set.points.len().hash(&mut h);
    }
    h.finish()
}

/// The clear colour: `LoadOp::Clear` writes its value as is, and the target
/// holds sRGB-encoded values.
fn srgb_clear(linear: [f32; 4]) -> wgpu::Color {
    let encode = |c: f32| f64::from(egui::ecolor::gamma_from_linear(c));
    wgpu::Color {
        r: encode(linear[0]),
        g: encode(linear[1]),
        b: encode(linear[2]),
        // Opaque, unless a figure asks for a clear background.
        a: f64::from(linear[3]),
    }
}

/// A usable pixels-per-point: finite, 0.25 to 8.
fn finite_scale(scale: f32) -> f32 {
    if scale.is_finite() {
        scale.clamp(0.25, 8.0)
    } else {
        1.0
    }
}

/// Project a world point to viewport pixels (origin top-left), if in front of the camera.
pub fn project_to_pixels(
    clip_from_world: &Mat4,
    point: Vec3,
    size: egui::Vec2,
) -> Option<egui::Pos2> {
    let clip = *clip_from_world * point.extend(1.0);
    if clip.w <= 1e-6 || clip.z < 0.0 {
        return None;
    }
    let ndc = clip.truncate() / clip.w;
    let pos = egui::pos2((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y);
    (pos.x.is_finite() && pos.y.is_finite()).then_some(pos)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viewport::scene::{Material, MeshColors, SceneMesh, Shading};

    fn torus_scene(material: Material) -> Scene {
        let mut scene = Scene::default();
        scene.meshes.push(SceneMesh {
            key: 7,
            mesh: Arc::new(gfxlab_core::shapes::torus(8, 6, 1.0, 0.4).expect("valid torus")),
            shading: Shading::Smooth,
            colors: MeshColors::Uniform(Color32::GRAY),
            surface: Surface::Opaque,
            wireframe: None,
            material,
        });
        scene
    }

    fn fingerprint(scene: &Scene) -> u64 {
        let frame = FrameSpec {
            size: [64, 48],
            camera: OrbitCamera::default(),
            background: Color32::BLACK,
            scale: 1.0,
        };
        frame_fingerprint(frame.size, &frame, scene, &[], &[])
    }

    #[test]
    fn the_material_decides_whether_a_frame_is_redrawn() {
        let materials = [
            Material::Lit,
            Material::Zebra { stripes: 8.0 },
            Material::Zebra { stripes: 9.0 },
            Material::Curvature { scale: 1.0 },
            Material::Curvature { scale: 2.0 },
            Material::Normals,
        ];
        let prints: Vec<u64> = materials
            .iter()
            .map(|m| fingerprint(&torus_scene(*m)))
            .collect();
        for (i, a) in prints.iter().enumerate() {
            for b in &prints[i + 1..] {
                assert_ne!(a, b);
            }
        }
        assert_eq!(
            fingerprint(&torus_scene(Material::Normals)),
            fingerprint(&torus_scene(Material::Normals))
        );
    }

    #[test]
    #[allow(clippy::float_cmp)] // Exact values: clamps and fallbacks, no arithmetic.
    fn material_parameters_stay_finite_and_in_range() {
        assert_eq!(material_params(Material::default()), [0.0; 4]);
        assert_eq!(
            material_params(Material::Zebra { stripes: f32::NAN }),
            [1.0, 8.0, 0.0, 0.0]
        );
        assert_eq!(
            material_params(Material::Zebra { stripes: 1e9 }),
            [1.0, MAX_STRIPES, 0.0, 0.0]
        );
        assert_eq!(
            material_params(Material::Curvature { scale: -3.0 }),
            [2.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(
            material_params(Material::Curvature {
                scale: f32::INFINITY
            }),
            [2.0, 1.0, 0.0, 0.0]
        );
        assert_eq!(material_params(Material::Normals)[0], 3.0);
    }
}

#[cfg(test)]
mod shared_tests {
    use gfxlab_core::tessellation::{Base, SphereSpec, generate};

    use super::{EXPANDED_UP_TO, gpu_bytes, triangle_count};

    fn sphere(base: Base, level: u32) -> gfxlab_core::Mesh {
        generate(&SphereSpec::Split { base, level }, 1.0)
            .expect("a valid sphere")
            .to_mesh()
            .expect("a valid mesh")
    }

    /// The octahedron's level 9 (2,097,152 triangles, 1,048,578 vertices)
    /// goes the shared way at 24 bytes a vertex and 12 a triangle: just
    /// over 24 bytes a triangle, under the 40 allowed. Level 8 (524,288)
    /// stays one 64-byte vertex per corner, as drawn before.
    #[test]
    fn large_meshes_take_at_most_40_bytes_a_triangle() {
        let large = sphere(Base::Octahedron, 9);
        assert!(triangle_count(&large) > EXPANDED_UP_TO);
        let (bytes, shared) = gpu_bytes(&large);
        assert!(shared);
        assert_eq!(bytes, 1_048_578 * 24 + 2_097_152 * 12);
        assert!(bytes as f64 / 2_097_152.0 <= 40.0);
        let small = sphere(Base::Octahedron, 8);
        assert_eq!(gpu_bytes(&small), (524_288 * 3 * 64, false));
    }
}
