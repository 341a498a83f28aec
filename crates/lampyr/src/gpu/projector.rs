//! Batches of projection solids rendered and weighted on the graphics card.
//!
//! Longer than most files (about 700 lines, no tests here: they are in `gpu/tests.rs`): the atlas,
//! the render and compute passes and the read-back are one pipeline whose buffers must agree; split
//! across files they would have to share every layout constant.

use std::sync::mpsc;

use super::Gpu;
use crate::formfactor::hemicube::hemicube_faces;
use crate::formfactor::raster::Face;
use crate::formfactor::tetrahedron::tetrahedron_faces;
use crate::formfactor::{CubicTetrahedron, Hemicube, Weighting};
use crate::geometry::{orthonormal_basis, Aabb, DVec3};
use crate::{Error, Result, Scene};

/// A projection solid and its resolution, as the CPU methods take them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solid {
    /// [`Hemicube::new`]`(resolution, weighting)`.
    Hemicube { resolution: usize, weighting: Weighting },
    /// [`CubicTetrahedron::new`]`(resolution)`.
    CubicTetrahedron { resolution: usize },
}

impl Solid {
    /// The faces and the weight of every pixel in buffer order, exactly as the CPU method has them.
    fn faces_and_weights(self) -> (Vec<Face>, Vec<f64>) {
        match self {
            Solid::Hemicube { resolution, weighting } => {
                let cube = Hemicube::new(resolution, weighting);
                (hemicube_faces(cube.resolution()), cube.weights().to_vec())
            }
            Solid::CubicTetrahedron { resolution } => {
                let t = CubicTetrahedron::new(resolution);
                (tetrahedron_faces(t.resolution()), t.weights().to_vec())
            }
        }
    }
}

/// Item-buffer entry of a pixel that sees nothing.
const EMPTY: u32 = u32::MAX;
/// Set in an item-buffer entry where the back side is seen.
const BACK: u32 = 1 << 31;
/// Fixed-point scale of the weights: 2⁶⁰ units make 1 (a hemicube's weights add up to 1, so a sum
/// stays below 2⁶⁰ and its high word below 2²⁸).
const SCALE: f64 = (1u64 << 60) as f64;
/// Pixels of one batch's atlas at most (with its depth, 128 MiB).
const ATLAS_PIXELS: u64 = 1 << 24;
/// Bytes of one storage buffer at most, below the device's own limit.
const BUFFER_BYTES: u64 = 1 << 29;
/// Solids in one batch at most.
const BATCH: usize = 256;
/// Bytes of one corner in the vertex buffer: position, triangle id, the triangle's plane.
const CORNER_BYTES: u64 = 32;
/// Bytes of one face's view in the uniform buffer (four vec4 of f32).
const VIEW_BYTES: u64 = 64;

/// Renders a scene from many points into one projection solid each, on the graphics card, and
/// weights the pixels there: the point form factors of the CPU method with the same solid, in
/// batches of solids per submission. Holds the scene's corners on the device; one per scene and
/// solid.
pub struct Projector<'g> {
    gpu: &'g Gpu,
    triangles: u32,
    sided: bool,
    /// Accumulators per solid: the triangles, or twice that when both sides count.
    keys: u32,
    origin: DVec3,
    near: f64,
    /// Half the diagonal of the scene's box.
    radius: f64,
    faces: Vec<Face>,
    /// First row of each face in a solid's tile.
    face_rows: Vec<u32>,
    tile_width: u32,
    tile_height: u32,
    tiles_across: u32,
    batch: usize,
    capacity: u32,
    view_stride: u64,
    vertices: wgpu::Buffer,
    views: wgpu::Buffer,
    params: wgpu::Buffer,
    sums: wgpu::Buffer,
    counter: wgpu::Buffer,
    dispatch: wgpu::Buffer,
    entries: wgpu::Buffer,
    read_count: wgpu::Buffer,
    read_entries: wgpu::Buffer,
    /// The item buffers (read back by the tests; the view keeps them alive otherwise).
    #[cfg_attr(not(test), allow(dead_code))]
    items: wgpu::Texture,
    items_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    render: wgpu::RenderPipeline,
    render_group: wgpu::BindGroup,
    gather: wgpu::ComputePipeline,
    prepare: wgpu::ComputePipeline,
    compact: wgpu::ComputePipeline,
    compute_group: wgpu::BindGroup,
}

impl<'g> Projector<'g> {
    /// Puts `scene` on the device for rendering into `solid`. `sided`: report the triangles seen
    /// from behind as well (as [`Hemicube::sided_factors`] does); else only the front sides count,
    /// the back sides still hiding what lies behind them (as [`crate::formfactor::PointFormFactor`]).
    pub fn new(gpu: &'g Gpu, scene: &Scene, solid: Solid, sided: bool) -> Result<Projector<'g>> {
        let (faces, weights) = solid.faces_and_weights();
        let tile_width = faces[0].columns as u32;
        debug_assert!(faces.iter().all(|f| f.columns as u32 == tile_width), "the faces share the tile's width");
        let face_rows: Vec<u32> = faces
            .iter()
            .scan(0u32, |row, f| {
                let first = *row;
                *row += f.rows as u32;
                Some(first)
            })
            .collect();
        let tile_height: u32 = faces.iter().map(|f| f.rows as u32).sum();
        let tile_pixels = u64::from(tile_width) * u64::from(tile_height);
        debug_assert_eq!(weights.len() as u64, tile_pixels);

        let triangles = u32::try_from(scene.len())
            .ok()
            .filter(|&t| t < BACK)
            .ok_or_else(|| Error::Device(format!("{} triangles are too many for the GPU back end", scene.len())))?;
        let keys = if sided { 2 * u64::from(triangles) } else { u64::from(triangles) }.max(1);

        // The batch: as many solids as the atlas, the accumulators and the device allow.
        let limits = &gpu.limits;
        let max_dim = limits.max_texture_dimension_2d;
        let too_big = || {
            Error::Device(format!(
                "a solid of {tile_width} × {tile_height} pixels does not fit the device's textures ({max_dim} pixels)"
            ))
        };
        let tiles_across = max_dim / tile_width;
        let tiles_down_max = max_dim / tile_height;
        if tiles_across == 0 || tiles_down_max == 0 {
            return Err(too_big());
        }
        let buffer_limit = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size).min(BUFFER_BYTES);
        let by_sums = buffer_limit / (keys * 12);
        if by_sums == 0 {
            return Err(Error::Device(format!(
                "{triangles} triangles need {} MiB of accumulators a solid; the device allows {} MiB a buffer",
                (keys * 12) >> 20,
                buffer_limit >> 20
            )));
        }
        let batch = (ATLAS_PIXELS / tile_pixels)
            .max(1)
            .min(by_sums)
            .min(u64::from(tiles_across) * u64::from(tiles_down_max))
            .min(BATCH as u64) as usize;
        let atlas_width = tile_width * tiles_across.min(batch as u32);
        let atlas_height = tile_height * (batch as u32).div_ceil(tiles_across);
        let capacity = (batch as u64 * keys.min(tile_pixels)).min(buffer_limit / 12) as u32;

        let device = &gpu.device;
        let memory_scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation_scope = device.push_error_scope(wgpu::ErrorFilter::Validation);

        // The corners, relative to the centre of the scene's box, three a triangle with its id and
        // its plane (unit normal, offset).
        let bounds = Aabb::from_points(scene.triangles.iter().flatten().copied());
        let origin = if scene.is_empty() { DVec3::ZERO } else { bounds.center() };
        let diagonal = if scene.is_empty() { 1.0 } else { bounds.extent().length().max(f64::MIN_POSITIVE) };
        let mut corner_bytes = Vec::with_capacity(scene.len() * 3 * CORNER_BYTES as usize);
        for (id, tri) in scene.triangles.iter().enumerate() {
            let n = scene.normals[id];
            let offset = n.dot(tri[0] - origin) as f32;
            let n = n.as_vec3();
            for &c in tri {
                let p = (c - origin).as_vec3();
                let words = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits(), id as u32];
                let plane = [n.x.to_bits(), n.y.to_bits(), n.z.to_bits(), offset.to_bits()];
                for x in words.into_iter().chain(plane) {
                    corner_bytes.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
        let vertices = buffer(device, "corners", corner_bytes.len().max(16) as u64, wgpu::BufferUsages::VERTEX);
        gpu.queue.write_buffer(&vertices, 0, &corner_bytes);

        let weight_bytes: Vec<u8> = weights
            .iter()
            .flat_map(|&w| {
                let q = (w * SCALE).round() as u64;
                [(q as u32).to_le_bytes(), ((q >> 32) as u32).to_le_bytes()].concat()
            })
            .collect();
        let weights_buffer = buffer(device, "weights", weight_bytes.len() as u64, wgpu::BufferUsages::STORAGE);
        gpu.queue.write_buffer(&weights_buffer, 0, &weight_bytes);

        let view_stride = VIEW_BYTES.next_multiple_of(u64::from(limits.min_uniform_buffer_offset_alignment));
        let views =
            buffer(device, "face views", view_stride * (batch * faces.len()) as u64, wgpu::BufferUsages::UNIFORM);
        let params = buffer(device, "gather parameters", 32, wgpu::BufferUsages::UNIFORM);
        let sums = buffer(device, "sums", batch as u64 * keys * 12, wgpu::BufferUsages::STORAGE);
        let touched = buffer(device, "touched", u64::from(capacity) * 4, wgpu::BufferUsages::STORAGE);
        let counter = buffer(device, "counter", 16, wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
        let dispatch = buffer(device, "compact dispatch", 12, wgpu::BufferUsages::INDIRECT);
        let entries = buffer(
            device,
            "entries",
            u64::from(capacity) * 12,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        );
        let read = wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST;
        let read_count = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("count read back"),
            size: 4,
            usage: read,
            mapped_at_creation: false,
        });
        let read_entries = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("entries read back"),
            size: u64::from(capacity) * 12,
            usage: read,
            mapped_at_creation: false,
        });

        let extent = wgpu::Extent3d { width: atlas_width, height: atlas_height, depth_or_array_layers: 1 };
        let texture = |label, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let items = texture(
            "item buffers",
            wgpu::TextureFormat::R32Uint,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = texture("depth", wgpu::TextureFormat::Depth32Float, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let items_view = items.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());

        // The item-buffer pipeline.
        let project = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("project"),
            source: wgpu::ShaderSource::Wgsl(include_str!("project.wgsl").into()),
        });
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("face view"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: std::num::NonZeroU64::new(VIEW_BYTES),
                },
                count: None,
            }],
        });
        let render_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("project"),
            bind_group_layouts: &[Some(&view_layout)],
            immediate_size: 0,
        });
        let render = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("project"),
            layout: Some(&render_layout),
            vertex: wgpu::VertexState {
                module: &project,
                entry_point: Some("corner"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: CORNER_BYTES,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Uint32, 2 => Float32x4],
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                // Both sides are drawn; the side seen comes from the eye's side of the plane.
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &project,
                entry_point: Some("item"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: wgpu::TextureFormat::R32Uint,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let render_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("face view"),
            layout: &view_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &views,
                    offset: 0,
                    size: std::num::NonZeroU64::new(VIEW_BYTES),
                }),
            }],
        });

        // The weighting pipelines.
        let gather_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("gather"),
            source: wgpu::ShaderSource::Wgsl(include_str!("gather.wgsl").into()),
        });
        let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let compute_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("gather"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Uint,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                storage(2, true),
                storage(3, false),
                storage(4, false),
                storage(5, false),
                storage(6, false),
            ],
        });
        let compute_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("gather"),
            bind_group_layouts: &[Some(&compute_layout)],
            immediate_size: 0,
        });
        let compute = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&compute_pipeline_layout),
                module: &gather_module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let (gather, prepare, compact) = (compute("gather"), compute("prepare"), compute("compact"));
        let compute_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("gather"),
            layout: &compute_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&items_view) },
                wgpu::BindGroupEntry { binding: 2, resource: weights_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: sums.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: touched.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 5, resource: counter.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 6, resource: entries.as_entire_binding() },
            ],
        });

        let validation = pollster::block_on(validation_scope.pop());
        let memory = pollster::block_on(memory_scope.pop());
        if let Some(e) = memory.or(validation) {
            return Err(Error::Device(format!("could not set up the GPU hemicubes: {e}")));
        }

        Ok(Projector {
            gpu,
            triangles,
            sided,
            keys: keys as u32,
            origin,
            near: 1e-6 * diagonal,
            radius: 0.5 * diagonal,
            faces,
            face_rows,
            tile_width,
            tile_height,
            tiles_across,
            batch,
            capacity,
            view_stride,
            vertices,
            views,
            params,
            sums,
            counter,
            dispatch,
            entries,
            read_count,
            read_entries,
            items,
            items_view,
            depth_view,
            render,
            render_group,
            gather,
            prepare,
            compact,
            compute_group,
        })
    }

    /// Solids rendered per submission.
    pub fn batch_size(&self) -> usize {
        self.batch
    }

    /// Solids along a row of the atlas.
    #[cfg(test)]
    pub(crate) fn tiles_across(&self) -> usize {
        self.tiles_across as usize
    }

    /// Makes the list of touched accumulators shorter than its buffers, to exercise the splitting
    /// of batches that overflow it.
    #[cfg(test)]
    pub(crate) fn limit_list(&mut self, capacity: u32) {
        self.capacity = capacity.min(self.capacity);
    }

    /// Calls `sink(point index, triangle, front, factor)` with the form factor from the differential
    /// area at each of `points` (position, unit normal) to each side of every triangle it sees (the
    /// back sides only when the projector is sided), points in order, each point's triangles by
    /// index, fronts before backs. Points with a zero or non-finite normal or position see nothing.
    pub fn factors(&mut self, points: &[(DVec3, DVec3)], sink: &mut dyn FnMut(usize, u32, bool, f64)) -> Result<()> {
        for (b, chunk) in points.chunks(self.batch).enumerate() {
            let mut sums = self.weigh(chunk)?;
            sums.sort_unstable_by_key(|&(slot, _)| slot);
            let t = self.triangles as usize;
            for (slot, sum) in sums {
                let (tile, key) = (slot as usize / self.keys as usize, slot as usize % self.keys as usize);
                sink(b * self.batch + tile, (key % t.max(1)) as u32, key < t, sum as f64 / SCALE);
            }
        }
        Ok(())
    }

    /// The (slot, fixed-point sum) of every touched accumulator of one batch, in no order; a batch
    /// whose accumulators overflow the list is split in two.
    fn weigh(&mut self, points: &[(DVec3, DVec3)]) -> Result<Vec<(u32, u64)>> {
        let gpu = self.gpu;
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.clear_buffer(&self.counter, 0, None);
        self.encode_render(&mut encoder, points);
        let params: Vec<u8> = [
            self.tile_width,
            self.tile_height,
            self.tiles_across,
            points.len() as u32,
            self.keys,
            self.triangles,
            u32::from(self.sided),
            self.capacity,
        ]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
        gpu.queue.write_buffer(&self.params, 0, &params);
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_bind_group(0, &self.compute_group, &[]);
            pass.set_pipeline(&self.gather);
            let pixels = points.len() as u64 * u64::from(self.tile_width) * u64::from(self.tile_height);
            let groups = pixels.div_ceil(256);
            let across = groups.min(u64::from(gpu.limits.max_compute_workgroups_per_dimension)).max(1);
            pass.dispatch_workgroups(across as u32, groups.div_ceil(across) as u32, 1);
            pass.set_pipeline(&self.prepare);
            pass.dispatch_workgroups(1, 1, 1);
        }
        // A buffer bound for writing cannot drive a dispatch of the same bind group: copy the size.
        encoder.copy_buffer_to_buffer(&self.counter, 4, &self.dispatch, 0, 12);
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_bind_group(0, &self.compute_group, &[]);
            pass.set_pipeline(&self.compact);
            pass.dispatch_workgroups_indirect(&self.dispatch, 0);
        }
        encoder.copy_buffer_to_buffer(&self.counter, 0, &self.read_count, 0, 4);
        gpu.queue.submit([encoder.finish()]);
        let count = read_u32s(gpu, &self.read_count, 1)?[0];
        if count > self.capacity {
            // Some accumulators are not in the list: clear them all and take the halves apart.
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            encoder.clear_buffer(&self.sums, 0, None);
            gpu.queue.submit([encoder.finish()]);
            if points.len() == 1 {
                return Err(Error::Device(format!(
                    "one solid touched {count} accumulators, above the {} the device holds",
                    self.capacity
                )));
            }
            let (a, b) = points.split_at(points.len() / 2);
            let mut first = self.weigh(a)?;
            let offset = a.len() as u32 * self.keys;
            first.extend(self.weigh(b)?.into_iter().map(|(slot, s)| (slot + offset, s)));
            return Ok(first);
        }
        if count == 0 {
            return Ok(Vec::new());
        }
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&self.entries, 0, &self.read_entries, 0, u64::from(count) * 12);
        gpu.queue.submit([encoder.finish()]);
        let words = read_u32s(gpu, &self.read_entries, count as usize * 3)?;
        Ok(words.chunks_exact(3).map(|e| (e[0], u64::from(e[1]) | u64::from(e[2]) << 32)).collect())
    }

    /// Records the render pass of the item buffers of `points` (at most a batch), tile k for
    /// point k.
    fn encode_render(&self, encoder: &mut wgpu::CommandEncoder, points: &[(DVec3, DVec3)]) {
        debug_assert!(points.len() <= self.batch);
        let mut views = vec![0u8; self.view_stride as usize * points.len() * self.faces.len()];
        let mut draws = Vec::new();
        for (b, &(point, normal)) in points.iter().enumerate() {
            let normal = normal.normalize_or_zero();
            if normal == DVec3::ZERO || !point.is_finite() {
                continue;
            }
            let (tangent, bitangent) = orthonormal_basis(normal);
            let eye = (point - self.origin).as_vec3();
            // Beyond every point of the scene seen from here: the depth is w over it, below 1.
            let far = 1.01 * ((point - self.origin).length() + self.radius) + self.near;
            for (k, face) in self.faces.iter().enumerate() {
                let index = b * self.faces.len() + k;
                let start = index * self.view_stride as usize;
                let rows = face_view(face, [tangent, bitangent, normal]);
                let words = [
                    rows[0].x as f32,
                    rows[0].y as f32,
                    rows[0].z as f32,
                    (1.0 / far) as f32,
                    rows[1].x as f32,
                    rows[1].y as f32,
                    rows[1].z as f32,
                    0.0,
                    rows[2].x as f32,
                    rows[2].y as f32,
                    rows[2].z as f32,
                    0.0,
                    eye.x,
                    eye.y,
                    eye.z,
                    self.near as f32,
                ];
                for (i, w) in words.iter().enumerate() {
                    views[start + 4 * i..start + 4 * i + 4].copy_from_slice(&w.to_le_bytes());
                }
                let x = (b as u32 % self.tiles_across) * self.tile_width;
                let y = (b as u32 / self.tiles_across) * self.tile_height + self.face_rows[k];
                draws.push((index, x, y, face.columns as u32, face.rows as u32));
            }
        }
        if !views.is_empty() {
            self.gpu.queue.write_buffer(&self.views, 0, &views);
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("item buffers"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.items_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r: f64::from(EMPTY), g: 0.0, b: 0.0, a: 0.0 }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.render);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        let corners = 3 * self.triangles;
        for (index, x, y, w, h) in draws {
            pass.set_viewport(x as f32, y as f32, w as f32, h as f32, 0.0, 1.0);
            pass.set_scissor_rect(x, y, w, h);
            pass.set_bind_group(0, &self.render_group, &[(index as u64 * self.view_stride) as u32]);
            pass.draw(0..corners, 0..1);
        }
    }

    /// The item buffer of one solid at `point` with `normal`, in the CPU buffer's order: per pixel
    /// the triangle seen and whether its front is, or `None`.
    #[cfg(test)]
    pub(crate) fn item_buffer(&mut self, point: DVec3, normal: DVec3) -> Result<Vec<Option<(u32, bool)>>> {
        let gpu = self.gpu;
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.encode_render(&mut encoder, &[(point, normal)]);
        let row_bytes = (self.tile_width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let size = u64::from(row_bytes) * u64::from(self.tile_height);
        let read = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("item buffer read back"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            self.items.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &read,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row_bytes),
                    rows_per_image: Some(self.tile_height),
                },
            },
            wgpu::Extent3d { width: self.tile_width, height: self.tile_height, depth_or_array_layers: 1 },
        );
        gpu.queue.submit([encoder.finish()]);
        let words = read_u32s(gpu, &read, (size / 4) as usize)?;
        let per_row = (row_bytes / 4) as usize;
        Ok((0..self.tile_height as usize)
            .flat_map(|j| words[j * per_row..j * per_row + self.tile_width as usize].to_vec())
            .map(|item| (item != EMPTY).then_some((item & !BACK, item & BACK == 0)))
            .collect())
    }
}

/// The rows X, Y, W of a face's clip transform in world space for the local frame `frame`
/// (tangent, bitangent, normal): clip = (X·d, Y·d, near, W·d) for d = p − eye, so that the pixel
/// centres of the face's viewport are the CPU rasteriser's, row 0 at v_min.
fn face_view(face: &Face, frame: [DVec3; 3]) -> [DVec3; 3] {
    let world = |r: DVec3| r.x * frame[0] + r.y * frame[1] + r.z * frame[2];
    let (u, v, w) = (world(face.to_face[0]), world(face.to_face[1]), world(face.to_face[2]));
    let a_u = 2.0 / (face.columns as f64 * face.pixel);
    let a_v = 2.0 / (face.rows as f64 * face.pixel);
    // NDC x = a_u (u/w − u_min) − 1; NDC y = 1 − a_v (v/w − v_min) (the top row of the viewport at v_min).
    let x = a_u * u - (a_u * face.u_min + 1.0) * w;
    let y = (a_v * face.v_min + 1.0) * w - a_v * v;
    [x, y, w]
}

/// A device buffer that can be written from the host.
fn buffer(device: &wgpu::Device, label: &str, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(4).next_multiple_of(4),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Reads the first `count` words of a mappable buffer after the work submitted so far.
fn read_u32s(gpu: &Gpu, buffer: &wgpu::Buffer, count: usize) -> Result<Vec<u32>> {
    let slice = buffer.slice(..(count as u64 * 4));
    let (tx, rx) = mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    gpu.wait()?;
    rx.recv()
        .map_err(|_| Error::Device("the graphics device dropped a read-back".into()))?
        .map_err(|e| Error::Device(format!("could not read back from the graphics device: {e}")))?;
    let words = {
        let view = slice.get_mapped_range().map_err(|e| Error::Device(format!("could not map a read-back: {e}")))?;
        view.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
    };
    buffer.unmap();
    Ok(words)
}
