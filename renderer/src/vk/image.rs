//! Images, their views and samplers, described by plain data (`ImageDesc`, `SamplerDesc`).
use super::context::{Context, Deferred};
use super::memory::{Allocation, MemoryLocation};
use crate::error::{Error, Result, VkCall};
use ash::vk;

/// What an image is (2D, 2D array, cube map, 3D; single- or multi-sampled); `Copy + Hash + Eq`.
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
    /// TYPE_2D (with `array_layers` layers) or TYPE_3D (with `depth` slices).
    pub image_type: vk::ImageType,
    /// Slices of a 3D image; 1 otherwise.
    pub depth: u32,
    /// Layers of a 2D array (its default view is `2D_ARRAY` when there are several); 1 for a
    /// plain 2D or 3D image. A cube map has 6 whatever this says.
    pub array_layers: u32,
    /// Samples per texel: TYPE_1, or a multisampled render target (2D, one mip level, resolved
    /// into a single-sampled image by a render pass).
    pub samples: vk::SampleCountFlags,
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
            image_type: vk::ImageType::TYPE_2D,
            depth: 1,
            array_layers: 1,
            samples: vk::SampleCountFlags::TYPE_1,
        }
    }
    /// A 3D image of `depth` slices (sampled as `sampler3D`, stored as `image3D`); its default
    /// view is a `3D` view.
    pub fn new_3d(
        width: u32,
        height: u32,
        depth: u32,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
    ) -> Self {
        Self {
            image_type: vk::ImageType::TYPE_3D,
            depth,
            ..Self::new_2d(width, height, format, usage)
        }
    }
    /// A 2D array of `layers` layers (sampled as `sampler2DArray`); its default view is a
    /// `2D_ARRAY` view of every layer when there are several.
    pub fn new_2d_array(
        width: u32,
        height: u32,
        layers: u32,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
    ) -> Self {
        Self::new_2d(width, height, format, usage).array_layers(layers)
    }
    /// Sets the number of array layers of a 2D image (at least 1).
    pub fn array_layers(mut self, n: u32) -> Self {
        self.array_layers = n.max(1);
        self
    }
    /// Multisampled with `n` samples per texel (1, 2, 4, 8, 16, 32 or 64; the device must
    /// support it for the format and usage — see `Context::max_sample_count`).
    pub fn samples(mut self, n: u32) -> Self {
        self.samples = vk::SampleCountFlags::from_raw(n);
        self
    }
    /// True for a TYPE_3D image.
    pub fn is_3d(&self) -> bool {
        self.image_type == vk::ImageType::TYPE_3D
    }
    /// Samples per texel as a number.
    pub fn sample_count(&self) -> u32 {
        self.samples.as_raw()
    }
    /// Width, height and depth (1 except for 3D images).
    pub fn extent_3d(&self) -> vk::Extent3D {
        vk::Extent3D {
            width: self.width,
            height: self.height,
            depth: self.depth,
        }
    }
    /// The view type of the image's default view.
    pub fn view_type(&self) -> vk::ImageViewType {
        if self.cube {
            vk::ImageViewType::CUBE
        } else if self.is_3d() {
            vk::ImageViewType::TYPE_3D
        } else if self.array_layers > 1 {
            vk::ImageViewType::TYPE_2D_ARRAY
        } else {
            vk::ImageViewType::TYPE_2D
        }
    }
    /// A cube map with `size`×`size` faces.
    pub fn new_cube(size: u32, format: vk::Format, usage: vk::ImageUsageFlags) -> Self {
        Self {
            cube: true,
            ..Self::new_2d(size, size, format, usage)
        }
    }
    /// Array layers: 6 for a cube map, else `array_layers` (1 for a 3D image).
    pub fn layers(&self) -> u32 {
        if self.cube {
            6
        } else {
            self.array_layers.max(1)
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

impl ImageDesc {
    /// Checks the description against the device's limits and Vulkan's rules for its kind.
    pub fn validate(&self, limits: &vk::PhysicalDeviceLimits, name: &str) -> Result<()> {
        let d = self;
        let (max, kind) = if d.is_3d() {
            (limits.max_image_dimension3_d, "3D ")
        } else if d.cube {
            (limits.max_image_dimension_cube, "cube ")
        } else {
            (limits.max_image_dimension2_d, "")
        };
        let sides = if d.is_3d() {
            vec![d.width, d.height, d.depth]
        } else {
            vec![d.width, d.height]
        };
        if sides.iter().any(|&s| s == 0 || s > max) {
            let dims: Vec<String> = sides.iter().map(|s| s.to_string()).collect();
            return Err(Error::Size(format!(
                "{} for {kind}image '{name}': each side must be 1..={max} on this device",
                dims.join("x")
            )));
        }
        if d.cube && d.width != d.height {
            return Err(Error::Size(format!(
                "cube map '{name}' must be square, got {}x{}",
                d.width, d.height
            )));
        }
        if d.image_type != vk::ImageType::TYPE_2D && d.image_type != vk::ImageType::TYPE_3D {
            return Err(Error::Parameter(format!(
                "image '{name}': only 2D and 3D images are supported, not {:?}",
                d.image_type
            )));
        }
        if !d.is_3d() && d.depth != 1 {
            return Err(Error::Parameter(format!(
                "image '{name}': depth {} on a 2D image (use ImageDesc::new_3d)",
                d.depth
            )));
        }
        if d.is_3d() && (d.cube || d.array_layers != 1) {
            return Err(Error::Parameter(format!(
                "3D image '{name}' cannot be a cube map or have array layers"
            )));
        }
        if d.layers() > limits.max_image_array_layers {
            return Err(Error::Size(format!(
                "image '{name}': {} array layers, the device allows {}",
                d.layers(),
                limits.max_image_array_layers
            )));
        }
        let s = d.samples.as_raw();
        if !s.is_power_of_two() || s > 64 {
            return Err(Error::Parameter(format!(
                "image '{name}': {s} samples (must be 1, 2, 4, 8, 16, 32 or 64)"
            )));
        }
        if s > 1
            && (d.is_3d() || d.cube || d.mip_levels != 1 || d.tiling != vk::ImageTiling::OPTIMAL)
        {
            return Err(Error::Parameter(format!(
                "multisampled image '{name}' must be 2D, not a cube map, with one mip level and \
                 optimal tiling"
            )));
        }
        Ok(())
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
        vk::Format::R16G16B16A16_SFLOAT
        | vk::Format::R32G32_SFLOAT
        | vk::Format::D32_SFLOAT_S8_UINT => 8,
        vk::Format::R32G32B32A32_SFLOAT => 16,
        vk::Format::R16_SFLOAT | vk::Format::R8G8_UNORM => 2,
        vk::Format::R16G16_SFLOAT
        | vk::Format::A2B10G10R10_UNORM_PACK32
        | vk::Format::B10G11R11_UFLOAT_PACK32
        | vk::Format::D24_UNORM_S8_UINT => 4,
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
        desc.validate(ctx.limits(), name)?;
        let mut flags = if desc.cube {
            vk::ImageCreateFlags::CUBE_COMPATIBLE
        } else {
            vk::ImageCreateFlags::empty()
        };
        if desc.is_3d()
            && desc.usage.intersects(
                vk::ImageUsageFlags::COLOR_ATTACHMENT
                    | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            )
        {
            // Slices of a 3D render target are rendered through 2D views (Vulkan 1.1).
            flags |= vk::ImageCreateFlags::TYPE_2D_ARRAY_COMPATIBLE;
        }
        if desc.samples != vk::SampleCountFlags::TYPE_1 {
            // SAFETY: valid physical device; plain query.
            let props = unsafe {
                ctx.instance().get_physical_device_image_format_properties(
                    ctx.physical_device(),
                    desc.format,
                    desc.image_type,
                    desc.tiling,
                    desc.usage,
                    flags,
                )
            }
            .map_err(|r| {
                Error::Unsupported(format!(
                    "image '{name}': {:?} with usage {:?} is not supported ({r:?})",
                    desc.format, desc.usage
                ))
            })?;
            if !props.sample_counts.contains(desc.samples) {
                return Err(Error::Unsupported(format!(
                    "image '{name}': {} samples of {:?} are not supported (supported: {:?})",
                    desc.sample_count(),
                    desc.format,
                    props.sample_counts
                )));
            }
        }
        let info = vk::ImageCreateInfo::default()
            .flags(flags)
            .image_type(desc.image_type)
            .format(desc.format)
            .extent(desc.extent_3d())
            .mip_levels(desc.mip_levels)
            .array_layers(desc.layers())
            .samples(desc.samples)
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
        let vinfo = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(desc.view_type())
            .format(desc.format)
            .subresource_range(desc.full_range());
        // SAFETY: valid image; on error `image` drops and defers the image.
        image.view =
            unsafe { ctx.device().create_image_view(&vinfo, None) }.call("vkCreateImageView")?;
        ctx.set_name(image.view, &format!("{name}.view"));
        Ok(image)
    }

    /// Wraps an image the swapchain owns (no memory of ours: dropping it destroys only the
    /// view; the swapchain destroys the image).
    pub(crate) fn from_swapchain(
        ctx: &Context,
        raw: vk::Image,
        desc: ImageDesc,
        name: &str,
    ) -> Result<Image> {
        ctx.set_name(raw, name);
        let vinfo = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(desc.format)
            .subresource_range(desc.full_range());
        // SAFETY: a live swapchain image; the view is destroyed (deferred) before the swapchain.
        let view =
            unsafe { ctx.device().create_image_view(&vinfo, None) }.call("vkCreateImageView")?;
        ctx.set_name(view, &format!("{name}.view"));
        Ok(Image {
            ctx: ctx.clone(),
            raw,
            view,
            allocation: None,
            desc,
            extra_views: std::sync::Mutex::new(Vec::new()),
            name: name.to_string(),
        })
    }

    /// A `2D_ARRAY` view of every mip and layer (a cube map read with `texelFetch` as a
    /// `sampler2DArray`). Owned by the image.
    pub fn array_view(&self) -> Result<vk::ImageView> {
        if self.desc.is_3d() {
            return Err(Error::Parameter(format!(
                "image '{}' is 3D: it has no 2D_ARRAY view (use view() or layer_view())",
                self.name
            )));
        }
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

    /// A further view of mip `level` with every layer: `2D_ARRAY` for a cube map or a 2D array
    /// (how compute shaders write a cube map as an `image2DArray`), `3D` for a 3D image, `2D`
    /// otherwise. Owned by the image.
    pub fn level_view(&self, level: u32) -> Result<vk::ImageView> {
        if level >= self.desc.mip_levels {
            return Err(Error::Parameter(format!(
                "image '{}' has {} mip levels, no level {level}",
                self.name, self.desc.mip_levels
            )));
        }
        let view_type = if self.desc.cube || self.desc.array_layers > 1 {
            vk::ImageViewType::TYPE_2D_ARRAY
        } else if self.desc.is_3d() {
            vk::ImageViewType::TYPE_3D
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

    /// A `2D` view of one layer of mip `level`: a layer of a 2D array, a face of a cube map,
    /// or a slice of a 3D render target (created 2D_ARRAY_COMPATIBLE; such a view is only for
    /// framebuffers). Renders into that one layer. Owned by the image.
    pub fn layer_view(&self, level: u32, layer: u32) -> Result<vk::ImageView> {
        let d = &self.desc;
        let layers = if d.is_3d() {
            (d.depth >> level).max(1)
        } else {
            d.layers()
        };
        if level >= d.mip_levels || layer >= layers {
            return Err(Error::Parameter(format!(
                "image '{}' has {} mip levels and {layers} layers at level {level}, no \
                 level {level} layer {layer}",
                self.name, d.mip_levels
            )));
        }
        if d.is_3d()
            && !d.usage.intersects(
                vk::ImageUsageFlags::COLOR_ATTACHMENT
                    | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            )
        {
            return Err(Error::Parameter(format!(
                "3D image '{}': 2D views of slices need a render-target usage",
                self.name
            )));
        }
        let range = vk::ImageSubresourceRange {
            aspect_mask: d.aspect(),
            base_mip_level: level,
            level_count: 1,
            base_array_layer: layer,
            layer_count: 1,
        };
        self.extra_view(
            vk::ImageViewType::TYPE_2D,
            range,
            &format!("level{level}.layer{layer}"),
        )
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
    pub fn samples(&self) -> vk::SampleCountFlags {
        self.desc.samples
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
    /// Largest level of detail sampled, in hundredths of a level (None: every mip level; an
    /// integer so the description stays hashable). vkmark's samplers clamp to 0.25, which with
    /// NEAREST mip selection reads level 0 only.
    pub max_lod_hundredths: Option<u32>,
}

impl Default for SamplerDesc {
    fn default() -> Self {
        Self {
            filter: vk::Filter::LINEAR,
            mipmap: vk::SamplerMipmapMode::LINEAR,
            address: vk::SamplerAddressMode::REPEAT,
            max_anisotropy: 1,
            max_lod_hundredths: None,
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
    pub fn max_lod(mut self, lod: f32) -> Self {
        self.max_lod_hundredths = Some((lod.max(0.0) * 100.0).round() as u32);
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
            .max_lod(
                desc.max_lod_hundredths
                    .map_or(vk::LOD_CLAMP_NONE, |h| h as f32 / 100.0),
            );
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

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> vk::PhysicalDeviceLimits {
        vk::PhysicalDeviceLimits {
            max_image_dimension2_d: 4096,
            max_image_dimension3_d: 256,
            max_image_dimension_cube: 4096,
            max_image_array_layers: 256,
            ..Default::default()
        }
    }

    const COLOR: vk::ImageUsageFlags = vk::ImageUsageFlags::COLOR_ATTACHMENT;

    #[test]
    fn default_views_follow_the_kind_of_image() {
        let f = vk::Format::R8G8B8A8_UNORM;
        let u = vk::ImageUsageFlags::SAMPLED;
        assert_eq!(
            ImageDesc::new_2d(4, 4, f, u).view_type(),
            vk::ImageViewType::TYPE_2D
        );
        assert_eq!(
            ImageDesc::new_cube(4, f, u).view_type(),
            vk::ImageViewType::CUBE
        );
        let a = ImageDesc::new_2d_array(4, 4, 3, f, u);
        assert_eq!(a.view_type(), vk::ImageViewType::TYPE_2D_ARRAY);
        assert_eq!(a.layers(), 3);
        assert_eq!(a.full_range().layer_count, 3);
        let v = ImageDesc::new_3d(4, 4, 5, f, u);
        assert_eq!(v.view_type(), vk::ImageViewType::TYPE_3D);
        assert_eq!(v.layers(), 1, "a 3D image has one layer of 5 slices");
        assert_eq!(v.extent_3d().depth, 5);
        assert_eq!(v.full_range().layer_count, 1);
        let m = ImageDesc::new_2d(4, 4, f, COLOR).samples(4);
        assert_eq!(m.samples, vk::SampleCountFlags::TYPE_4);
        assert_eq!(m.sample_count(), 4);
        assert_eq!(m.view_type(), vk::ImageViewType::TYPE_2D);
        // Descriptions stay usable as cache keys: the new fields take part in Eq.
        assert_ne!(m, ImageDesc::new_2d(4, 4, f, COLOR));
    }

    #[test]
    fn validation_refuses_impossible_images() {
        let f = vk::Format::R8G8B8A8_UNORM;
        let l = limits();
        assert!(ImageDesc::new_3d(256, 256, 256, f, COLOR)
            .validate(&l, "v")
            .is_ok());
        assert!(ImageDesc::new_3d(16, 16, 257, f, COLOR)
            .validate(&l, "v")
            .is_err());
        assert!(ImageDesc::new_3d(16, 16, 0, f, COLOR)
            .validate(&l, "v")
            .is_err());
        assert!(ImageDesc::new_2d_array(16, 16, 257, f, COLOR)
            .validate(&l, "a")
            .is_err());
        assert!(ImageDesc::new_2d(16, 16, f, COLOR)
            .samples(3)
            .validate(&l, "m")
            .is_err());
        assert!(ImageDesc::new_2d(16, 16, f, COLOR)
            .samples(4)
            .mip_levels(2)
            .validate(&l, "m")
            .is_err());
        assert!(ImageDesc::new_3d(16, 16, 4, f, COLOR)
            .samples(4)
            .validate(&l, "m")
            .is_err());
        assert!(ImageDesc::new_2d(16, 16, f, COLOR)
            .samples(4)
            .validate(&l, "m")
            .is_ok());
        let mut bad = ImageDesc::new_2d(16, 16, f, COLOR);
        bad.depth = 3;
        assert!(bad.validate(&l, "b").is_err());
    }
}
