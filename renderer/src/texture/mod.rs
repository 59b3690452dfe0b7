//! Textures: loading with `image`, upload, mipmap generation on the GPU (a chain of
//! `vkCmdBlitImage`s with a barrier between levels), and the procedural fieldstone texture.
pub mod procedural;

use crate::error::{Error, Result};
use crate::vk::{Access, Buffer, BufferDesc, Context, Image, ImageDesc, MemoryLocation};
use ash::vk;
use std::path::Path;

/// A sampled 2D texture with its full mip chain, left in `FragmentShaderRead`.
pub struct Texture {
    pub image: Image,
}

/// Most memory the decoder of a texture file may allocate.
pub const MAX_TEXTURE_DECODE_BYTES: u64 = 1 << 30;

/// Decodes an image file's bytes (PNG, EXR, ...; the format is guessed from its contents) to
/// RGBA8. Bounded before decoding: the header's size against `max_dim` (the device's largest
/// 2D image), and the decoder's allocations ([`MAX_TEXTURE_DECODE_BYTES`]).
pub fn decode<R: std::io::BufRead + std::io::Seek>(
    source: R,
    max_dim: u32,
) -> std::result::Result<image::RgbaImage, String> {
    decode_dynamic(source, max_dim).map(|i| i.to_rgba8())
}

/// [`decode`] without the conversion: the decoded image in its own layout (8/16-bit, float).
pub fn decode_dynamic<R: std::io::BufRead + std::io::Seek>(
    mut source: R,
    max_dim: u32,
) -> std::result::Result<image::DynamicImage, String> {
    let start = source.stream_position().map_err(|e| e.to_string())?;
    check_exr(&mut source)?;
    source
        .seek(std::io::SeekFrom::Start(start))
        .map_err(|e| e.to_string())?;
    let (w, h) = image::ImageReader::new(&mut source)
        .with_guessed_format()
        .map_err(|e| e.to_string())?
        .into_dimensions()
        .map_err(|e| e.to_string())?;
    if w > max_dim || h > max_dim {
        return Err(format!(
            "{w}x{h} is larger than this device's largest texture, {max_dim}x{max_dim}"
        ));
    }
    source
        .seek(std::io::SeekFrom::Start(start))
        .map_err(|e| e.to_string())?;
    let mut r = image::ImageReader::new(source)
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(max_dim);
    limits.max_image_height = Some(max_dim);
    limits.max_alloc = Some(MAX_TEXTURE_DECODE_BYTES);
    r.limits(limits);
    r.decode().map_err(|e| e.to_string())
}

/// An EXR texture is one layer, one level, at most four channels: anything else is refused
/// from its header, before `image` decodes it (an 828-byte file made the decoder touch 1.9 GB
/// before failing; found by the fuzzer). Other formats pass untouched.
fn check_exr<R: std::io::BufRead + std::io::Seek>(
    source: &mut R,
) -> std::result::Result<(), String> {
    let mut magic = [0u8; 4];
    let n = std::io::Read::read(source, &mut magic).map_err(|e| e.to_string())?;
    if n < 4 || magic != [0x76, 0x2f, 0x31, 0x01] {
        return Ok(());
    }
    source
        .seek(std::io::SeekFrom::Current(-4))
        .map_err(|e| e.to_string())?;
    let bad = |why: String| format!("not a texture EXR: {why}");
    let meta = exr::meta::MetaData::read_from_buffered(&mut *source, true)
        .map_err(|e| bad(e.to_string()))?;
    exr::meta::MetaData::validate(&meta.headers, true).map_err(|e| bad(e.to_string()))?;
    let [h] = meta.headers.as_slice() else {
        return Err(bad(format!("{} layers (one expected)", meta.headers.len())));
    };
    if h.deep {
        return Err(bad("deep data".into()));
    }
    if h.channels.list.len() > 4 {
        return Err(bad(format!(
            "{} channels (at most 4)",
            h.channels.list.len()
        )));
    }
    if let exr::meta::BlockDescription::Tiles(t) = &h.blocks {
        if t.level_mode != exr::meta::attribute::LevelMode::Singular {
            return Err(bad(
                "mip or rip levels (ashlar makes a texture's mips)".into()
            ));
        }
    }
    let (w, hgt) = (h.layer_size.width(), h.layer_size.height());
    // Decoded as RGBA f32.
    let bytes = (w as u64) * (hgt as u64) * 16;
    if bytes > MAX_TEXTURE_DECODE_BYTES {
        return Err(bad(format!("{w}x{hgt} decodes to {bytes} bytes")));
    }
    Ok(())
}

impl Texture {
    /// Loads an image file as a texture; its size is checked against the device before it is
    /// decoded.
    pub fn load(ctx: &Context, path: &Path, srgb: bool) -> Result<Texture> {
        Self::load_levels(ctx, path, srgb, true)
    }

    /// [`Texture::load`], with or without the mip chain ([`Texture::from_rgba8_levels`]).
    pub fn load_levels(ctx: &Context, path: &Path, srgb: bool, mipmaps: bool) -> Result<Texture> {
        if !path.is_file() {
            return Err(Error::Image {
                path: path.to_path_buf(),
                message: "texture file not found".into(),
            });
        }
        let bad = |message: String| Error::Image {
            path: path.to_path_buf(),
            message,
        };
        let file = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
        let img = decode(
            std::io::BufReader::new(file),
            ctx.limits().max_image_dimension2_d,
        )
        .map_err(bad)?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::from_rgba8_levels(ctx, &img, srgb, mipmaps, &name)
    }

    /// Uploads RGBA8 pixels and generates the mip chain on the GPU.
    pub fn from_rgba8(
        ctx: &Context,
        img: &image::RgbaImage,
        srgb: bool,
        name: &str,
    ) -> Result<Texture> {
        Self::from_rgba8_levels(ctx, img, srgb, true, name)
    }

    /// [`Texture::from_rgba8`], with the whole mip chain or (`mipmaps` false) level 0 only: a
    /// sampler of a one-level view needs no level of detail, which a software rasterizer
    /// (llvmpipe) then skips computing.
    pub fn from_rgba8_levels(
        ctx: &Context,
        img: &image::RgbaImage,
        srgb: bool,
        mipmaps: bool,
        name: &str,
    ) -> Result<Texture> {
        let (w, h) = img.dimensions();
        let format = if srgb {
            vk::Format::R8G8B8A8_SRGB
        } else {
            vk::Format::R8G8B8A8_UNORM
        };
        let desc = ImageDesc::new_2d(
            w,
            h,
            format,
            vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_DST
                | vk::ImageUsageFlags::TRANSFER_SRC,
        );
        if !mipmaps {
            return Self::from_texels(ctx, desc, img.as_raw(), name);
        }
        let desc = desc.full_mip_chain();
        let image = Image::new(ctx, desc, name)?;
        // Optimal-tiling images are always filled from a buffer; on unified memory this is the
        // only copy made.
        let staging = Buffer::new(
            ctx,
            BufferDesc::new(
                img.as_raw().len() as u64,
                vk::BufferUsageFlags::TRANSFER_SRC,
            )
            .location(MemoryLocation::CpuToGpu),
            &format!("{name}.staging"),
        )?;
        staging.write(0, img.as_raw())?;
        let levels = desc.mip_levels;
        ctx.one_shot(&format!("upload+mips {name}"), |cmd| {
            let d = ctx.device();
            let range = |level: u32, count: u32| vk::ImageSubresourceRange {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                base_mip_level: level,
                level_count: count,
                base_array_layer: 0,
                layer_count: 1,
            };
            crate::vk::sync::image_barrier(
                ctx,
                cmd,
                image.raw(),
                range(0, levels),
                Access::Nothing,
                Access::TransferWrite,
            );
            let copy = [vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D {
                    width: w,
                    height: h,
                    depth: 1,
                })];
            // SAFETY: image in TRANSFER_DST, staging alive until one_shot returns.
            unsafe {
                d.cmd_copy_buffer_to_image(
                    cmd,
                    staging.raw(),
                    image.raw(),
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &copy,
                )
            };
            let (mut mw, mut mh) = (w as i32, h as i32);
            for level in 1..levels {
                // Level-1 becomes a blit source once written.
                crate::vk::sync::image_barrier(
                    ctx,
                    cmd,
                    image.raw(),
                    range(level - 1, 1),
                    Access::TransferWrite,
                    Access::TransferRead,
                );
                let (nw, nh) = ((mw / 2).max(1), (mh / 2).max(1));
                let blit = [vk::ImageBlit::default()
                    .src_subresource(vk::ImageSubresourceLayers {
                        aspect_mask: vk::ImageAspectFlags::COLOR,
                        mip_level: level - 1,
                        base_array_layer: 0,
                        layer_count: 1,
                    })
                    .src_offsets([vk::Offset3D::default(), vk::Offset3D { x: mw, y: mh, z: 1 }])
                    .dst_subresource(vk::ImageSubresourceLayers {
                        aspect_mask: vk::ImageAspectFlags::COLOR,
                        mip_level: level,
                        base_array_layer: 0,
                        layer_count: 1,
                    })
                    .dst_offsets([vk::Offset3D::default(), vk::Offset3D { x: nw, y: nh, z: 1 }])];
                unsafe {
                    d.cmd_blit_image(
                        cmd,
                        image.raw(),
                        vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                        image.raw(),
                        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                        &blit,
                        vk::Filter::LINEAR,
                    )
                };
                (mw, mh) = (nw, nh);
            }
            // All levels but the last are TRANSFER_SRC now; the last is TRANSFER_DST.
            if levels > 1 {
                crate::vk::sync::image_barrier(
                    ctx,
                    cmd,
                    image.raw(),
                    range(0, levels - 1),
                    Access::TransferRead,
                    Access::FragmentShaderRead,
                );
            }
            crate::vk::sync::image_barrier(
                ctx,
                cmd,
                image.raw(),
                range(levels - 1, 1),
                Access::TransferWrite,
                Access::FragmentShaderRead,
            );
            Ok(())
        })?;
        Ok(Texture { image })
    }
}

impl Texture {
    /// Uploads one level of any image `desc` describes (a 3D volume, a cube map's six faces, a
    /// 2D array) from tightly packed texels, layer after layer (cube faces in Vulkan's order
    /// +X, −X, +Y, −Y, +Z, −Z) and slice after slice, and leaves it in `FragmentShaderRead`.
    pub fn from_texels(
        ctx: &Context,
        desc: ImageDesc,
        texels: &[u8],
        name: &str,
    ) -> Result<Texture> {
        let texel = crate::vk::format_texel_size(desc.format).ok_or_else(|| {
            Error::Parameter(format!("{name}: no texel size for {:?}", desc.format))
        })?;
        let e = desc.extent_3d();
        let layers = desc.layers();
        let want = u64::from(e.width)
            * u64::from(e.height)
            * u64::from(e.depth)
            * u64::from(layers)
            * u64::from(texel);
        if texels.len() as u64 != want {
            return Err(Error::Parameter(format!(
                "{name}: {} bytes of texels for an image of {want}",
                texels.len()
            )));
        }
        let desc = desc
            .mip_levels(1)
            .usage(desc.usage | vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST);
        let image = Image::new(ctx, desc, name)?;
        let staging = Buffer::new(
            ctx,
            BufferDesc::new(want, vk::BufferUsageFlags::TRANSFER_SRC)
                .location(MemoryLocation::CpuToGpu),
            &format!("{name}.staging"),
        )?;
        staging.write(0, texels)?;
        ctx.one_shot(&format!("upload {name}"), |cmd| {
            let range = vk::ImageSubresourceRange {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                base_mip_level: 0,
                level_count: 1,
                base_array_layer: 0,
                layer_count: layers,
            };
            crate::vk::sync::image_barrier(
                ctx,
                cmd,
                image.raw(),
                range,
                Access::Nothing,
                Access::TransferWrite,
            );
            let copy = [vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: layers,
                })
                .image_extent(e)];
            // SAFETY: image in TRANSFER_DST, staging alive until one_shot returns.
            unsafe {
                ctx.device().cmd_copy_buffer_to_image(
                    cmd,
                    staging.raw(),
                    image.raw(),
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &copy,
                )
            };
            crate::vk::sync::image_barrier(
                ctx,
                cmd,
                image.raw(),
                range,
                Access::TransferWrite,
                Access::FragmentShaderRead,
            );
            Ok(())
        })?;
        Ok(Texture { image })
    }
}

#[cfg(test)]
mod tests {
    use super::decode;
    use std::io::Cursor;

    #[test]
    fn exr_headers_are_checked_before_decoding() {
        // A 2x2 EXR written by ashlar decodes.
        let ok = include_bytes!("../../../fuzz/corpus/image/triangle-2x2.exr");
        let img = decode(Cursor::new(&ok[..]), 4096).unwrap();
        assert_eq!(img.dimensions(), (2, 2));
        // The fuzzer's 828 bytes that made the decoder touch 1.9 GB: refused from the header.
        let bad = include_bytes!(
            "../../../fuzz/regressions/image/oom-a9ad691617d3fd2e7c79663e1e2bccc0fbad8355"
        );
        let e = decode(Cursor::new(&bad[..]), 4096).unwrap_err();
        assert!(e.starts_with("not a texture EXR"), "{e}");
        // A PNG is not looked at by the EXR check, and a too-large header is refused.
        let png = include_bytes!("../../../fuzz/corpus/image/triangle-4x4.png");
        assert_eq!(
            decode(Cursor::new(&png[..]), 4096).unwrap().dimensions(),
            (4, 4)
        );
        assert!(decode(Cursor::new(&png[..]), 3)
            .unwrap_err()
            .contains("larger than"));
    }
}
