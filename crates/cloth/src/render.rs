//! Offscreen pictures with wgpu (works on lavapipe): the cloth from its own GPU buffers
//! (positions and the `touched` flags of the last step, so contacts show red), the obstacles
//! from a host mesh, drawn at twice the size and box-filtered down for smooth edges.

use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Supersampling factor per axis.
const SS: u32 = 2;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Draw {
    view_proj: [[f32; 4]; 4],
    front: [f32; 4],
    back: [f32; 4],
}

/// An RGBA8 picture, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Image {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let at = 4 * (y * self.width + x) as usize;
        self.rgba[at..at + 4].try_into().expect("4 bytes")
    }

    /// Images side by side (same height), for a contact sheet.
    pub fn strip(images: &[Image]) -> Image {
        let height = images.iter().map(|i| i.height).max().unwrap_or(0);
        let width = images.iter().map(|i| i.width).sum();
        let mut rgba = vec![0u8; 4 * (width * height) as usize];
        let mut x0 = 0;
        for im in images {
            for y in 0..im.height {
                let src = &im.rgba[4 * (y * im.width) as usize..4 * ((y + 1) * im.width) as usize];
                let at = 4 * (y * width + x0) as usize;
                rgba[at..at + src.len()].copy_from_slice(src);
            }
            x0 += im.width;
        }
        Image {
            width,
            height,
            rgba,
        }
    }

    /// Halves both sides, averaging 2x2 blocks.
    pub fn half(&self) -> Image {
        let (w, h) = (self.width / 2, self.height / 2);
        let mut rgba = vec![0u8; 4 * (w * h) as usize];
        for y in 0..h {
            for x in 0..w {
                for c in 0..4 {
                    let s: u32 = [(0, 0), (1, 0), (0, 1), (1, 1)]
                        .iter()
                        .map(|(dx, dy)| u32::from(self.pixel(2 * x + dx, 2 * y + dy)[c]))
                        .sum();
                    rgba[4 * (y * w + x) as usize + c] = (s / 4) as u8;
                }
            }
        }
        Image {
            width: w,
            height: h,
            rgba,
        }
    }
}

/// The camera's view-projection for a picture of aspect `aspect`.
pub fn view_proj(eye: Vec3, target: Vec3, aspect: f32) -> Mat4 {
    Mat4::perspective_rh(0.75, aspect, 0.05, 20.0) * Mat4::look_at_rh(eye, target, Vec3::Y)
}

pub struct Renderer {
    pub width: u32,
    pub height: u32,
    pipeline: wgpu::RenderPipeline,
    cloth_draw: wgpu::Buffer,
    obstacle_draw: wgpu::Buffer,
    cloth_group: wgpu::BindGroup,
    obstacle_group: wgpu::BindGroup,
    colour: wgpu::Texture,
    depth: wgpu::Texture,
    readback: wgpu::Buffer,
    obstacle: Option<(wgpu::Buffer, wgpu::Buffer, wgpu::Buffer, u32)>,
}

impl Renderer {
    /// A renderer for `width` x `height` pictures (width a multiple of 32).
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        assert!(
            width.is_multiple_of(32),
            "width must be a multiple of 32 (row alignment)"
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../wgsl/render.wgsl").into()),
        });
        let attrs0 = [wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x4,
            offset: 0,
            shader_location: 0,
        }];
        let attrs1 = [wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Uint32,
            offset: 0,
            shader_location: 1,
        }];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("render"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[
                    Some(wgpu::VertexBufferLayout {
                        array_stride: 16,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attrs0,
                    }),
                    Some(wgpu::VertexBufferLayout {
                        array_stride: 4,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attrs1,
                    }),
                ],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let uniform = |label| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: std::mem::size_of::<Draw>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let (cloth_draw, obstacle_draw) = (uniform("render.cloth"), uniform("render.obstacle"));
        let group = |b: &wgpu::Buffer| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("render"),
                layout: &pipeline.get_bind_group_layout(0),
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: b.as_entire_binding(),
                }],
            })
        };
        let (cloth_group, obstacle_group) = (group(&cloth_draw), group(&obstacle_draw));
        let target = |format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some("render.target"),
                size: wgpu::Extent3d {
                    width: width * SS,
                    height: height * SS,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let colour = target(
            FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = target(DEPTH, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let readback = selvedge::gpu::staging(
            device,
            "render.readback",
            4 * u64::from(width * SS) * u64::from(height * SS),
        );
        Self {
            width,
            height,
            pipeline,
            cloth_draw,
            obstacle_draw,
            cloth_group,
            obstacle_group,
            colour,
            depth,
            readback,
            obstacle: None,
        }
    }

    /// Uploads the obstacles' mesh (call again when they move).
    pub fn set_obstacle(&mut self, device: &wgpu::Device, mesh: &selvedge::Mesh) {
        if mesh.triangles.is_empty() {
            self.obstacle = None;
            return;
        }
        let p: Vec<[f32; 4]> = mesh
            .positions
            .iter()
            .map(|p| [p[0], p[1], p[2], 0.0])
            .collect();
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        self.obstacle = Some((
            init(
                "render.obstacle_positions",
                bytemuck::cast_slice(&p),
                wgpu::BufferUsages::VERTEX,
            ),
            init(
                "render.obstacle_flags",
                &vec![0u8; 4 * p.len()],
                wgpu::BufferUsages::VERTEX,
            ),
            init(
                "render.obstacle_triangles",
                bytemuck::cast_slice(&mesh.triangles),
                wgpu::BufferUsages::INDEX,
            ),
            3 * mesh.triangles.len() as u32,
        ));
    }

    /// Renders the cloth (positions vec4, touched u32, triangles u32 x3) and reads it back.
    ///
    /// # Errors
    /// Mapping errors.
    #[allow(clippy::too_many_arguments)]
    pub async fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        positions: &wgpu::Buffer,
        touched: &wgpu::Buffer,
        triangles: &wgpu::Buffer,
        num_tris: u32,
        eye: Vec3,
        target: Vec3,
    ) -> Result<Image, selvedge::Error> {
        let vp = view_proj(eye, target, self.width as f32 / self.height as f32).to_cols_array_2d();
        let draw = |front: [f32; 3], back: [f32; 3]| Draw {
            view_proj: vp,
            front: [front[0], front[1], front[2], 1.0],
            back: [back[0], back[1], back[2], 1.0],
        };
        queue.write_buffer(
            &self.cloth_draw,
            0,
            bytemuck::bytes_of(&draw([0.95, 0.75, 0.3], [0.25, 0.45, 0.85])),
        );
        queue.write_buffer(
            &self.obstacle_draw,
            0,
            bytemuck::bytes_of(&draw([0.82, 0.82, 0.8], [0.6, 0.6, 0.6])),
        );
        let (w, h) = (self.width * SS, self.height * SS);
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let cv = self.colour.create_view(&Default::default());
            let dv = self.depth.create_view(&Default::default());
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("render"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &cv,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: 0.96,
                            g: 0.96,
                            b: 0.97,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &dv,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            if let Some((p, f, t, n)) = &self.obstacle {
                pass.set_bind_group(0, &self.obstacle_group, &[]);
                pass.set_vertex_buffer(0, p.slice(..));
                pass.set_vertex_buffer(1, f.slice(..));
                pass.set_index_buffer(t.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..*n, 0, 0..1);
            }
            pass.set_bind_group(0, &self.cloth_group, &[]);
            pass.set_vertex_buffer(0, positions.slice(..));
            pass.set_vertex_buffer(1, touched.slice(..));
            pass.set_index_buffer(triangles.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..3 * num_tris, 0, 0..1);
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.colour,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * w),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let rgba =
            selvedge::gpu::read_buffer(device, &self.readback, 4 * u64::from(w) * u64::from(h))
                .await?;
        Ok(Image {
            width: w,
            height: h,
            rgba,
        }
        .half())
    }
}
