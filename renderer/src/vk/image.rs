//! Images, their views and samplers, described by plain data (`ImageDesc`, `SamplerDesc`).
use super::context::{Context, Deferred};
use super::memory::{Allocation, MemoryLocation};
use crate::error::{Error, Result, VkCall};
use ash::vk;

/// What a 2D image is; `Copy + Hash + Eq`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ImageDesc {
    pub width: u32,
    pub height: u32,
    pub mip_levels: u32,
    pub format: vk::Format,
    pub usage: vk::ImageUsageFlags,
    pub location: MemoryLocation,
    /// OPTIMAL except for images the host reads in place (see [`ImageDesc::host_readable`]).
    pub tiling: vk::ImageTiling,
    /// A cube map: six square layers in Vulkan's face order (+X, −X, +Y, −Y, +Z, −Z), created
    /// CUBE_COMPATIBLE; its default view is a `CUBE` view (sampled as `samplerCube`).
    pub cube: bool,
}

impl ImageDesc {
    pub fn new_2d(width: u32, height: u32, format: vk::Format, usage: vk::ImageUsageFlags) -> Self {
        Self {
            width,
            height,
            mip_levels: 1,
            format,
            usage,
            location: MemoryLocation::GpuOnly,
            tiling: vk::ImageTiling::OPTIMAL,
            cube: false,
        }
    }
    /// A cube map with `size`×`size` faces.
    pub fn new_cube(size: u32, format: vk::Format, usage: vk::ImageUsageFlags) -> Self {
        Self {
            cube: true,
            ..Self::new_2d(size, size, format, usage)
        }
    }
    /// Array layers: 6 for a cube map, else 1.
    pub fn layers(&self) -> u32 {
        if self.cube {
            6
        } else {
            1
        }
    }
    /// Linear tiling in host-visible memory, so the host can read texels in place after the GPU
    /// wrote them (GENERAL layout). Only worth it where device memory is host memory.
    pub fn host_readable(mut self) -> Self {
        self.tiling = vk::ImageTiling::LINEAR;
        self.location = MemoryLocation::GpuToCpu;
        self
    }
    pub fn mip_levels(mut self, n: u32) -> Self {
        self.mip_levels = n.max(1);
        self
    }
    /// The full mip chain down to 1×1.
    pub fn full_mip_chain(self) -> Self {
        let n = 32 - self.width.max(self.height).max(1).leading_zeros();
        self.mip_levels(n)
    }
    pub fn usage(mut self, u: vk::ImageUsageFlags) -> Self {
        self.usage |= u;
        self
    }
    pub fn extent(&self) -> vk::Extent2D {
        vk::Extent2D {
            width: self.width,
            height: self.height,
        }
    }
    pub fn aspect(&self) -> vk::ImageAspectFlags {
        format_aspect(self.format)
    }
    pub fn full_range(&self) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange {
            aspect_mask: self.aspect(),
            base_mip_level: 0,
            level_count: self.mip_levels,
            base_array_layer: 0,
            layer_count: self.layers(),
        }
    }
}

pub fn format_aspect(f: vk::Format) -> vk::ImageAspectFlags {
    match f {
        vk::Format::D16_UNORM | vk::Format::D32_SFLOAT | vk::Format::X8_D24_UNORM_PACK32 => {
            vk::ImageAspectFlags::DEPTH
        }
        vk::Format::D24_UNORM_S8_UINT
        | vk::Format::D32_SFLOAT_S8_UINT
        | vk::Format::D16_UNORM_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        _ => vk::ImageAspectFlags::COLOR,
    }
}

/// Bytes per texel of the formats ashlar reads back or uploads.
pub fn format_texel_size(f: vk::Format) -> Option<u32> {
    Some(match f {
        vk::Format::R8G8B8A8_UNORM
        | vk::Format::R8G8B8A8_SRGB
        | vk::Format::B8G8R8A8_UNORM
        | vk::Format::B8G8R8A8_SRGB
        | vk::Format::D32_SFLOAT
        | vk::Format::R32_SFLOAT => 4,
        vk::Format::R16G16B16A16_SFLOAT => 8,
        vk::Format::R32G32B32A32_SFLOAT => 16,
        vk::Format::R8_UNORM => 1,
        _ => return None,
    })
}

pub struct Image {
    ctx: Context,
    raw: vk::Image,
    view: vk::ImageView,
    allocation: Option<Allocation>,
    desc: ImageDesc,
    /// Views made by [`Image::level_view`], destroyed with the image.
    extra_views: std::sync::Mutex<Vec<vk::ImageView>>,
    name: String,
}

impl Image {
    pub fn new(ctx: &Context, desc: ImageDesc, name: &str) -> Result<Image> {
        let max = ctx.limits().max_image_dimension2_d;
        if desc.width == 0 || desc.height == 0 || desc.width > max || desc.height > max {
            return Err(Error::Size(format!(
                "{}x{} for image '{name}': each side must be 1..={max} on this device",
                desc.width, desc.height
            )));
        }
        if desc.cube && desc.width != desc.height {
            return Err(Error::Size(format!(
                "cube map '{name}' must be square, got {}x{}",
                desc.width, desc.height
            )));
        }
        let flags = if desc.cube {
            vk::ImageCreateFlags::CUBE_COMPATIBLE
        } else {
            vk::ImageCreateFlags::empty()
        };
        let info = vk::ImageCreateInfo::default()
            .flags(flags)
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D {
                width: desc.width,
                height: desc.height,
                depth: 1,
            })
            .mip_levels(desc.mip_levels)
            .array_layers(desc.layers())
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(desc.tiling)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        let (raw, allocation) =
            ctx.shared
                .allocator
                .create_image(ctx.device(), &info, desc.location, name)?;
        ctx.set_name(raw, name);
        let mut image = Image {
            ctx: ctx.clone(),
            raw,
            view: vk::ImageView::null(),
            allocation: Some(allocation),
            desc,
            extra_views: std::sync::Mutex::new(Vec::new()),
            name: name.to_string(),
        };
        let view_type = if desc.cube {
            vk::ImageViewType::CUBE
        } else {
            vk::ImageViewType::TYPE_2D
        };
        let vinfo = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(view_type)
            .format(desc.format)
            .subresource_range(desc.full_range());
        // SAFETY: valid image; on error `image` drops and defers the image.
        image.view =
            unsafe { ctx.device().create_image_view(&vinfo, None) }.call("vkCreateImageView")?;
        ctx.set_name(image.view, &format!("{name}.view"));
        Ok(image)
    }

    /// A `2D_ARRAY` view of every mip and layer (a cube map read with `texelFetch` as a
    /// `sampler2DArray`). Owned by the image.
    pub fn array_view(&self) -> Result<vk::ImageView> {
        self.extra_view(
            vk::ImageViewType::TYPE_2D_ARRAY,
            self.desc.full_range(),
            "array",
        )
    }

    fn extra_view(
        &self,
        view_type: vk::ImageViewType,
        range: vk::ImageSubresourceRange,
        label: &str,
    ) -> Result<vk::ImageView> {
        let vinfo = vk::ImageViewCreateInfo::default()
            .image(self.raw)
            .view_type(view_type)
            .format(self.desc.format)
            .subresource_range(range);
        // SAFETY: valid image and range.
        let view = unsafe { self.ctx.device().create_image_view(&vinfo, None) }
            .call("vkCreateImageView")?;
        self.ctx
            .set_name(view, &format!("{}.{label}.view", self.name));
        self.extra_views
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(view);
        Ok(view)
    }

    /// A further view of mip `level` with every layer: `2D_ARRAY` for a cube map (how compute
    /// shaders write it as an `image2DArray`), `2D` otherwise. Owned by the image.
    pub fn level_view(&self, level: u32) -> Result<vk::ImageView> {
        if level >= self.desc.mip_levels {
            return Err(Error::Parameter(format!(
                "image '{}' has {} mip levels, no level {level}",
                self.name, self.desc.mip_levels
            )));
        }
        let view_type = if self.desc.cube {
            vk::ImageViewType::TYPE_2D_ARRAY
        } else {
            vk::ImageViewType::TYPE_2D
        };
        let range = vk::ImageSubresourceRange {
            base_mip_level: level,
            level_count: 1,
            ..self.desc.full_range()
        };
        self.extra_view(view_type, range, &format!("level{level}"))
    }

    /// The debug name given at creation.
    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn raw(&self) -> vk::Image {
        self.raw
    }
    /// A view of all mip levels.
    pub fn view(&self) -> vk::ImageView {
        self.view
    }
    pub fn desc(&self) -> &ImageDesc {
        &self.desc
    }
    pub fn extent(&self) -> vk::Extent2D {
        self.desc.extent()
    }
    pub fn format(&self) -> vk::Format {
        self.desc.format
    }

    /// The mapped texels of mip 0 of a [`host_readable`](ImageDesc::host_readable) image and
    /// their row pitch in bytes. The caller must make sure the GPU is not writing the image.
    pub fn mapped_texels(&self) -> Option<(&[u8], usize)> {
        if self.desc.tiling != vk::ImageTiling::LINEAR || self.desc.mip_levels != 1 {
            return None;
        }
        let p = self.allocation.as_ref()?.mapped_ptr()?;
        let sub = vk::ImageSubresource {
            aspect_mask: self.desc.aspect(),
            mip_level: 0,
            array_layer: 0,
        };
        // SAFETY: linear image with one mip level and layer.
        let layout = unsafe {
            self.ctx
                .device()
                .get_image_subresource_layout(self.raw, sub)
        };
        // SAFETY: the allocation's mapping starts at the image's binding offset and covers at
        // least `offset + size` bytes (the subresource lies inside the image's memory).
        let bytes = unsafe {
            std::slice::from_raw_parts(p.add(layout.offset as usize), layout.size as usize)
        };
        Some((bytes, layout.row_pitch as usize))
    }

    /// Writes zeros over a host-mapped linear image before the GPU first uses it, so that its
    /// pages are faulted in now rather than by the first frames that render into it (on a CPU
    /// device the rasterizer threads would take those faults mid-frame). No-op otherwise.
    pub fn prefault(&self) {
        if let Some((bytes, _)) = self.mapped_texels() {
            // SAFETY: the mapping is host-writable (host-visible memory) and no GPU work uses
            // the image yet; the next queue submission makes host writes visible to the device.
            unsafe { std::ptr::write_bytes(bytes.as_ptr() as *mut u8, 0, bytes.len()) };
        }
    }

    /// Records a barrier moving the whole image from one access state to another.
    pub fn barrier(
        &self,
        cmd: vk::CommandBuffer,
        from: super::sync::Access,
        to: super::sync::Access,
    ) {
        super::sync::image_barrier(&self.ctx, cmd, self.raw, self.desc.full_range(), from, to);
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        if self.view != vk::ImageView::null() {
            self.ctx.defer(Deferred::ImageView(self.view));
        }
        for v in self
            .extra_views
            .get_mut()
            .unwrap_or_else(|e| e.into_inner())
            .drain(..)
        {
            self.ctx.defer(Deferred::ImageView(v));
        }
        if let Some(a) = self.allocation.take() {
            self.ctx.defer(Deferred::Image(self.raw, a));
        }
    }
}

/// How a texture is sampled; `Copy + Hash + Eq`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SamplerDesc {
    pub filter: vk::Filter,
    pub mipmap: vk::SamplerMipmapMode,
    pub address: vk::SamplerAddressMode,
    /// 0 or 1 turns anisotropic filtering off.
    pub max_anisotropy: u32,
}

impl Default for SamplerDesc {
    fn default() -> Self {
        Self {
            filter: vk::Filter::LINEAR,
            mipmap: vk::SamplerMipmapMode::LINEAR,
            address: vk::SamplerAddressMode::REPEAT,
            max_anisotropy: 1,
        }
    }
}

impl SamplerDesc {
    pub fn address(mut self, a: vk::SamplerAddressMode) -> Self {
        self.address = a;
        self
    }
    pub fn filter(mut self, f: vk::Filter) -> Self {
        self.filter = f;
        self
    }
    pub fn mipmap(mut self, m: vk::SamplerMipmapMode) -> Self {
        self.mipmap = m;
        self
    }
    pub fn anisotropy(mut self, n: u32) -> Self {
        self.max_anisotropy = n;
        self
    }
}

pub struct Sampler {
    ctx: Context,
    raw: vk::Sampler,
    desc: SamplerDesc,
}

impl Sampler {
    pub fn new(ctx: &Context, desc: SamplerDesc, name: &str) -> Result<Sampler> {
        let aniso = desc.max_anisotropy > 1 && ctx.features().sampler_anisotropy;
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(desc.filter)
            .min_filter(desc.filter)
            .mipmap_mode(desc.mipmap)
            .address_mode_u(desc.address)
            .address_mode_v(desc.address)
            .address_mode_w(desc.address)
            .anisotropy_enable(aniso)
            .max_anisotropy((desc.max_anisotropy as f32).min(ctx.limits().max_sampler_anisotropy))
            .min_lod(0.0)
            .max_lod(vk::LOD_CLAMP_NONE);
        // SAFETY: valid create info.
        let raw = unsafe { ctx.device().create_sampler(&info, None) }.call("vkCreateSampler")?;
        ctx.set_name(raw, name);
        Ok(Sampler {
            ctx: ctx.clone(),
            raw,
            desc,
        })
    }
    pub fn raw(&self) -> vk::Sampler {
        self.raw
    }
    pub fn desc(&self) -> &SamplerDesc {
        &self.desc
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        self.ctx.defer(Deferred::Sampler(self.raw));
    }
}
