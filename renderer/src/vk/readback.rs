//! Reading images back to the host and writing them out: 8-bit color → PNG (sRGB formats are
//! already encoded by the hardware on store; UNORM targets are taken as display-referred),
//! float color → EXR, depth → EXR.
use super::buffer::{Buffer, BufferDesc};
use super::context::Context;
use super::image::{format_aspect, format_texel_size, Image};
use super::memory::MemoryLocation;
use super::sync::{global_barrier, Access};
use crate::color::srgb_encode;
use crate::error::{Error, Result};
use ash::vk;
use std::path::Path;

/// Host pixels of a read-back image.
#[derive(Clone, Debug, PartialEq)]
pub enum Pixels {
    /// 8-bit RGBA as stored (sRGB-encoded for `*_SRGB` formats).
    Rgba8(image::RgbaImage),
    /// Linear float RGBA.
    Rgba32F(image::Rgba32FImage),
    /// Depth values in 0..1.
    Depth {
        width: u32,
        height: u32,
        values: Vec<f32>,
    },
}

impl Pixels {
    pub fn dimensions(&self) -> (u32, u32) {
        match self {
            Pixels::Rgba8(i) => i.dimensions(),
            Pixels::Rgba32F(i) => i.dimensions(),
            Pixels::Depth { width, height, .. } => (*width, *height),
        }
    }
}

/// A host-visible buffer an image is copied into.
pub struct Readback {
    buffer: Buffer,
    width: u32,
    height: u32,
    format: vk::Format,
}

fn half_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exp = ((h >> 10) & 0x1f) as i32;
    let frac = (h & 0x3ff) as f32;
    match exp {
        0 => sign * frac * 2f32.powi(-24),
        31 => {
            if frac == 0.0 {
                sign * f32::INFINITY
            } else {
                f32::NAN
            }
        }
        e => sign * (1.0 + frac / 1024.0) * 2f32.powi(e - 15),
    }
}

impl Readback {
    pub fn new(
        ctx: &Context,
        width: u32,
        height: u32,
        format: vk::Format,
        name: &str,
    ) -> Result<Self> {
        let texel = format_texel_size(format)
            .ok_or_else(|| Error::Unsupported(format!("readback of {format:?}")))?;
        let buffer = Buffer::new(
            ctx,
            BufferDesc::new(
                width as u64 * height as u64 * texel as u64,
                vk::BufferUsageFlags::TRANSFER_DST,
            )
            .location(MemoryLocation::GpuToCpu),
            name,
        )?;
        Ok(Self {
            buffer,
            width,
            height,
            format,
        })
    }

    /// Records the copy of mip 0 of `image` (which must be in `TransferRead`) into the buffer and
    /// the dependency that makes it visible to the host.
    pub fn record(&self, ctx: &Context, cmd: vk::CommandBuffer, image: &Image) {
        self.record_layer(ctx, cmd, image, 0);
    }

    /// Like [`Readback::record`], of array layer `layer` (a 2D array's layer, a cube map's face)
    /// or, for a 3D image, of slice `layer`.
    pub fn record_layer(&self, ctx: &Context, cmd: vk::CommandBuffer, image: &Image, layer: u32) {
        let (base_array_layer, z) = if image.desc().is_3d() {
            (0, layer as i32)
        } else {
            (layer, 0)
        };
        let region = [vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers {
                aspect_mask: format_aspect(self.format),
                mip_level: 0,
                base_array_layer,
                layer_count: 1,
            })
            .image_offset(vk::Offset3D { x: 0, y: 0, z })
            .image_extent(vk::Extent3D {
                width: self.width,
                height: self.height,
                depth: 1,
            })];
        // SAFETY: image in TRANSFER_SRC_OPTIMAL; buffer large enough.
        unsafe {
            ctx.device().cmd_copy_image_to_buffer(
                cmd,
                image.raw(),
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                self.buffer.raw(),
                &region,
            )
        };
        global_barrier(ctx, cmd, Access::TransferWrite, Access::HostRead);
    }

    /// Converts the buffer's contents; call once the copy's submission has completed.
    pub fn pixels(&self) -> Result<Pixels> {
        let bytes = self
            .buffer
            .mapped()
            .ok_or_else(|| Error::Allocation("readback buffer is not mapped".into()))?;
        let texel = format_texel_size(self.format).unwrap_or(4) as usize;
        pixels_from_bytes(
            bytes,
            self.width as usize * texel,
            self.width,
            self.height,
            self.format,
        )
    }
}

/// Converts `height` rows of `width` texels of `format`, `pitch` bytes apart, into pixels.
pub fn pixels_from_bytes(
    bytes: &[u8],
    pitch: usize,
    w: u32,
    h: u32,
    format: vk::Format,
) -> Result<Pixels> {
    let texel = format_texel_size(format)
        .ok_or_else(|| Error::Unsupported(format!("readback of {format:?}")))?
        as usize;
    let row = w as usize * texel;
    if pitch < row || (h > 0 && bytes.len() < pitch * (h as usize - 1) + row) {
        return Err(Error::Unsupported(format!(
            "readback of {w}x{h} {format:?}: {} bytes with row pitch {pitch} is too small",
            bytes.len()
        )));
    }
    // Tightly packed rows, without the pitch padding.
    let packed: std::borrow::Cow<[u8]> = if pitch == row {
        std::borrow::Cow::Borrowed(&bytes[..row * h as usize])
    } else {
        std::borrow::Cow::Owned(
            (0..h as usize)
                .flat_map(|y| &bytes[y * pitch..y * pitch + row])
                .copied()
                .collect(),
        )
    };
    let bad = || Error::Unsupported("readback size mismatch".into());
    let floats = |b: &[u8]| -> Vec<f32> {
        b.chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    };
    Ok(match format {
        vk::Format::R8G8B8A8_SRGB | vk::Format::R8G8B8A8_UNORM => {
            Pixels::Rgba8(image::RgbaImage::from_raw(w, h, packed.into_owned()).ok_or_else(bad)?)
        }
        vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM => {
            let mut v = packed.into_owned();
            v.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
            Pixels::Rgba8(image::RgbaImage::from_raw(w, h, v).ok_or_else(bad)?)
        }
        vk::Format::R32G32B32A32_SFLOAT => {
            Pixels::Rgba32F(image::Rgba32FImage::from_raw(w, h, floats(&packed)).ok_or_else(bad)?)
        }
        vk::Format::R16G16B16A16_SFLOAT => {
            let f: Vec<f32> = packed
                .chunks_exact(2)
                .map(|c| half_to_f32(u16::from_le_bytes([c[0], c[1]])))
                .collect();
            Pixels::Rgba32F(image::Rgba32FImage::from_raw(w, h, f).ok_or_else(bad)?)
        }
        vk::Format::D32_SFLOAT | vk::Format::R32_SFLOAT => Pixels::Depth {
            width: w,
            height: h,
            values: floats(&packed),
        },
        f => return Err(Error::Unsupported(format!("readback of {f:?}"))),
    })
}

/// Output file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum FileFormat {
    #[default]
    Png,
    Exr,
}

impl FileFormat {
    /// The format a file name's extension names, if any.
    pub fn from_path(path: &Path) -> Option<FileFormat> {
        let e = path.extension()?.to_str()?;
        [FileFormat::Png, FileFormat::Exr]
            .into_iter()
            .find(|f| f.extension().eq_ignore_ascii_case(e))
    }
    pub fn extension(self) -> &'static str {
        match self {
            FileFormat::Png => "png",
            FileFormat::Exr => "exr",
        }
    }
    /// The color target format a technique renders into for this file format.
    pub fn color_format(self) -> vk::Format {
        match self {
            FileFormat::Png => vk::Format::R8G8B8A8_SRGB,
            FileFormat::Exr => vk::Format::R32G32B32A32_SFLOAT,
        }
    }
}

/// Writes tightly packed 8-bit RGBA rows (sRGB-encoded) to a PNG at `path`, atomically.
pub fn save_png_rgba8(rgba: &[u8], width: u32, height: u32, path: &Path) -> Result<()> {
    if rgba.len() != width as usize * height as usize * 4 {
        return Err(Error::Unsupported(format!(
            "{} bytes are not {width}x{height} RGBA8 texels",
            rgba.len()
        )));
    }
    crate::files::write_atomic(path, |w| {
        encode_png(w, width, height, rgba).map_err(|e| Error::Image {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    })
}

/// Writes pixels to `path` atomically (temporary file, then rename): no half-written file
/// is left behind on error. PNG uses fast compression (capture speed matters more than size).
pub fn save(pixels: &Pixels, path: &Path) -> Result<()> {
    use image::ImageEncoder;
    let img_err = |e: image::ImageError| Error::Image {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    crate::files::write_atomic(path, |w| {
        let is_exr = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
        match (pixels, is_exr) {
            (Pixels::Rgba8(img), false) => encode_png(w, img.width(), img.height(), img.as_raw())
                .map_err(|e| Error::Image {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                }),
            (Pixels::Rgba32F(img), true) => image::codecs::openexr::OpenExrEncoder::new(w)
                .write_image(
                    bytemuck::cast_slice(img.as_raw()),
                    img.width(),
                    img.height(),
                    image::ExtendedColorType::Rgba32F,
                )
                .map_err(img_err),
            (
                Pixels::Depth {
                    width,
                    height,
                    values,
                },
                true,
            ) => {
                // Depth replicated into RGB (the encoder writes RGB/RGBA float layers).
                let rgb: Vec<f32> = values.iter().flat_map(|&z| [z, z, z]).collect();
                image::codecs::openexr::OpenExrEncoder::new(w)
                    .write_image(
                        bytemuck::cast_slice(&rgb),
                        *width,
                        *height,
                        image::ExtendedColorType::Rgb32F,
                    )
                    .map_err(img_err)
            }
            (Pixels::Rgba32F(img), false) => {
                // Float target to PNG: encode linear to sRGB.
                let enc = image::RgbaImage::from_fn(img.width(), img.height(), |x, y| {
                    let p = img.get_pixel(x, y).0;
                    let e = |v: f32| (srgb_encode(v) * 255.0 + 0.5) as u8;
                    image::Rgba([
                        e(p[0]),
                        e(p[1]),
                        e(p[2]),
                        (p[3].clamp(0.0, 1.0) * 255.0 + 0.5) as u8,
                    ])
                });
                image::codecs::png::PngEncoder::new_with_quality(
                    w,
                    image::codecs::png::CompressionType::Fast,
                    image::codecs::png::FilterType::Sub,
                )
                .write_image(
                    enc.as_raw(),
                    enc.width(),
                    enc.height(),
                    image::ExtendedColorType::Rgba8,
                )
                .map_err(img_err)
            }
            (p, _) => Err(Error::Unsupported(format!(
                "cannot write {:?} pixels to {}",
                std::mem::discriminant(p),
                path.display()
            ))),
        }
    })
}

/// PNG with the `png` crate's fastest deflate (capture speed matters more than file size here);
/// the image is tagged sRGB, which is what the 8-bit targets hold.
pub fn encode_png<W: std::io::Write>(
    w: W,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> std::result::Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(w, width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fastest);
    enc.set_filter(png::Filter::Up);
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut writer = enc.write_header()?;
    writer.write_image_data(rgba)?;
    writer.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn half_floats() {
        assert_eq!(half_to_f32(0x3c00), 1.0);
        assert_eq!(half_to_f32(0xc000), -2.0);
        assert_eq!(half_to_f32(0x3800), 0.5);
        assert_eq!(half_to_f32(0x0000), 0.0);
        assert!(half_to_f32(0x7c00).is_infinite());
    }
}
