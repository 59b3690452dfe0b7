//! `aliasing` (15.1): sampling below the Nyquist rate, drawn. Top: the book's sin(πx) sampled at
//! Δx = 3/2, the samples and the sine they restore, sin(−πx/3) (the alias frequency computed on
//! the host by `imgproc::alias_frequency` and passed as a push constant), above the same sine
//! sampled at Δx = 1/4 with its linear reconstruction. Bottom: a zone plate (512², three across a panel) minified 6–12:1,
//! through a NEAREST sampler clamped to level 0 (moiré) beside a trilinear sampler over the mip
//! chain generated on the GPU (the blit chain: each level the average of the previous, the
//! low-pass filter 15.1 describes). What the Vulkan code shows: one image, two samplers
//! (`maxLod` 0 against the full chain), bound as two combined image samplers of one set.
use crate::error::Result;
use crate::imgproc::{alias_frequency, zone_plate};
use crate::technique::{Frame, Msaa, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::fullscreen::OutputPass;
use crate::texture::Texture;
use crate::vk::{vk, Access, Sampler, SamplerDesc};

/// Texels of the zone plate's side.
pub const PLATE: u32 = 512;
/// Zone plates across a bottom panel.
pub const REPEATS: f32 = 3.0;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    extent: [f32; 2],
    alias_freq: f32,
    repeats: f32,
}

struct Aliasing {
    pass: OutputPass,
    _plate: Texture,
    _samplers: [Sampler; 2],
    push: Push,
    uploaded: bool,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let ctx = setup.ctx;
    let name = "aliasing";
    let pixels = zone_plate(PLATE);
    let img = image::RgbaImage::from_raw(PLATE, PLATE, pixels)
        .ok_or_else(|| crate::Error::Size("zone plate: inconsistent size".into()))?;
    let plate = Texture::from_rgba8(ctx, &img, false, &format!("{name}.zone-plate"))?;
    let nearest = Sampler::new(
        ctx,
        SamplerDesc::default()
            .filter(vk::Filter::NEAREST)
            .mipmap(vk::SamplerMipmapMode::NEAREST)
            .address(vk::SamplerAddressMode::REPEAT)
            .max_lod(0.0),
        &format!("{name}.nearest"),
    )?;
    let trilinear = Sampler::new(
        ctx,
        SamplerDesc::default()
            .filter(vk::Filter::LINEAR)
            .mipmap(vk::SamplerMipmapMode::LINEAR)
            .address(vk::SamplerAddressMode::REPEAT),
        &format!("{name}.trilinear"),
    )?;
    let pass = OutputPass::new(setup, name, "ch15/aliasing.frag", &[&plate.image])?;
    pass.bind_sampled(0, &plate.image, &nearest)?;
    pass.bind_sampled(1, &plate.image, &trilinear)?;
    Ok(Box::new(Aliasing {
        pass,
        _plate: plate,
        _samplers: [nearest, trilinear],
        push: Push {
            extent: [setup.extent.width as f32, setup.extent.height as f32],
            alias_freq: alias_frequency(0.5, 1.5) as f32,
            repeats: REPEATS,
        },
        uploaded: false,
    }))
}

impl Technique for Aliasing {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let plate = &self._plate.image;
        if !self.uploaded {
            // Texture::from_rgba8 ends with its own barrier to shader-readable.
            frame
                .tracker()
                .assume_image(plate, Access::FragmentShaderRead);
            self.uploaded = true;
        }
        self.pass
            .record(frame, "aliasing", &[plate], Some(&self.push))
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "aliasing",
    section: "15.1",
    description: "sin(πx) sampled at Δx = 3/2 restores sin(−πx/3), beside Δx = 1/4; a zone plate minified with NEAREST on level 0 against trilinear mip-mapping",
    params: &[],
    msaa: Msaa::No("it shows sampling itself: the output is drawn pixel for pixel"),
    features: &[],
    create,
};
