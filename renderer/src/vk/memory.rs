//! One allocator interface, two real backends: `gpu-allocator` (default) and AMD's VMA through
//! `vk-mem`, chosen at run time. Buffers and images are created and freed through it.
use crate::error::{Error, Result};
use crate::util::lock;
use ash::vk;
use std::sync::Mutex;

/// Which allocator backs device memory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum AllocatorKind {
    /// Traverse Research's `gpu-allocator`.
    #[default]
    Gpu,
    /// AMD's Vulkan Memory Allocator through `vk-mem`.
    Vma,
}

impl std::str::FromStr for AllocatorKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "gpu" | "gpu-allocator" => Ok(Self::Gpu),
            "vma" | "vk-mem" => Ok(Self::Vma),
            other => Err(Error::Parameter(format!(
                "unknown allocator '{other}'; valid: gpu, vma"
            ))),
        }
    }
}

/// Where memory lives, as the resource's use needs it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MemoryLocation {
    /// Device-local, never mapped.
    #[default]
    GpuOnly,
    /// Host-visible and written by the CPU (uniforms, staging, uploads).
    CpuToGpu,
    /// Host-visible and read by the CPU (readback).
    GpuToCpu,
}

pub(crate) enum Allocation {
    Gpu(gpu_allocator::vulkan::Allocation),
    Vma(vk_mem::Allocation, *mut u8),
}

// SAFETY: VMA allocations are plain handles; access is serialised by the owning resource.
unsafe impl Send for Allocation {}
unsafe impl Sync for Allocation {}

impl Allocation {
    pub(crate) fn mapped_ptr(&self) -> Option<*mut u8> {
        match self {
            Allocation::Gpu(a) => a.mapped_ptr().map(|p| p.as_ptr().cast()),
            Allocation::Vma(_, p) => (!p.is_null()).then_some(*p),
        }
    }
}

pub(crate) enum AllocatorBackend {
    Gpu(Box<Mutex<gpu_allocator::vulkan::Allocator>>),
    Vma(vk_mem::Allocator),
}

/// All memory types host-visible (and at least one both device-local and host-visible).
pub(crate) fn is_unified(p: &vk::PhysicalDeviceMemoryProperties) -> bool {
    let types = &p.memory_types[..p.memory_type_count as usize];
    types.iter().any(|t| {
        t.property_flags
            .contains(vk::MemoryPropertyFlags::DEVICE_LOCAL | vk::MemoryPropertyFlags::HOST_VISIBLE)
    }) && types
        .iter()
        .filter(|t| {
            t.property_flags
                .contains(vk::MemoryPropertyFlags::DEVICE_LOCAL)
        })
        .all(|t| {
            t.property_flags
                .contains(vk::MemoryPropertyFlags::HOST_VISIBLE)
        })
}

fn gpu_location(l: MemoryLocation) -> gpu_allocator::MemoryLocation {
    match l {
        MemoryLocation::GpuOnly => gpu_allocator::MemoryLocation::GpuOnly,
        MemoryLocation::CpuToGpu => gpu_allocator::MemoryLocation::CpuToGpu,
        MemoryLocation::GpuToCpu => gpu_allocator::MemoryLocation::GpuToCpu,
    }
}

fn vma_info(l: MemoryLocation) -> vk_mem::AllocationCreateInfo {
    use vk_mem::{AllocationCreateFlags as F, MemoryUsage};
    match l {
        MemoryLocation::GpuOnly => vk_mem::AllocationCreateInfo {
            usage: MemoryUsage::AutoPreferDevice,
            ..Default::default()
        },
        MemoryLocation::CpuToGpu => vk_mem::AllocationCreateInfo {
            usage: MemoryUsage::Auto,
            flags: F::HOST_ACCESS_SEQUENTIAL_WRITE | F::MAPPED,
            required_flags: vk::MemoryPropertyFlags::HOST_VISIBLE
                | vk::MemoryPropertyFlags::HOST_COHERENT,
            ..Default::default()
        },
        MemoryLocation::GpuToCpu => vk_mem::AllocationCreateInfo {
            usage: MemoryUsage::Auto,
            flags: F::HOST_ACCESS_RANDOM | F::MAPPED,
            required_flags: vk::MemoryPropertyFlags::HOST_VISIBLE
                | vk::MemoryPropertyFlags::HOST_COHERENT,
            ..Default::default()
        },
    }
}

fn alloc_err(e: impl std::fmt::Display) -> Error {
    Error::Allocation(e.to_string())
}

impl AllocatorBackend {
    pub(crate) fn new(
        kind: AllocatorKind,
        instance: &ash::Instance,
        device: &ash::Device,
        physical: vk::PhysicalDevice,
    ) -> Result<Self> {
        match kind {
            AllocatorKind::Gpu => {
                let desc = gpu_allocator::vulkan::AllocatorCreateDesc {
                    instance: instance.clone(),
                    device: device.clone(),
                    physical_device: physical,
                    debug_settings: Default::default(),
                    buffer_device_address: false,
                    allocation_sizes: Default::default(),
                };
                let a = gpu_allocator::vulkan::Allocator::new(&desc).map_err(alloc_err)?;
                Ok(Self::Gpu(Box::new(Mutex::new(a))))
            }
            AllocatorKind::Vma => {
                let mut info = vk_mem::AllocatorCreateInfo::new(instance, device, physical);
                info.vulkan_api_version = vk::API_VERSION_1_2;
                // SAFETY: instance/device/physical outlive the allocator (dropped first in Shared).
                let a = unsafe { vk_mem::Allocator::new(info) }.map_err(alloc_err)?;
                Ok(Self::Vma(a))
            }
        }
    }

    pub(crate) fn kind(&self) -> AllocatorKind {
        match self {
            Self::Gpu(_) => AllocatorKind::Gpu,
            Self::Vma(_) => AllocatorKind::Vma,
        }
    }

    pub(crate) fn create_buffer(
        &self,
        device: &ash::Device,
        info: &vk::BufferCreateInfo,
        location: MemoryLocation,
        name: &str,
    ) -> Result<(vk::Buffer, Allocation)> {
        match self {
            Self::Gpu(a) => {
                // SAFETY: info is valid; the buffer is destroyed on any later error.
                let buffer = unsafe { device.create_buffer(info, None) }.map_err(|result| {
                    Error::Vulkan {
                        call: "vkCreateBuffer",
                        result,
                    }
                })?;
                let req = unsafe { device.get_buffer_memory_requirements(buffer) };
                let alloc = lock(a).allocate(&gpu_allocator::vulkan::AllocationCreateDesc {
                    name,
                    requirements: req,
                    location: gpu_location(location),
                    linear: true,
                    allocation_scheme: gpu_allocator::vulkan::AllocationScheme::GpuAllocatorManaged,
                });
                let alloc = match alloc {
                    Ok(x) => x,
                    Err(e) => {
                        unsafe { device.destroy_buffer(buffer, None) };
                        return Err(alloc_err(e));
                    }
                };
                if let Err(result) =
                    unsafe { device.bind_buffer_memory(buffer, alloc.memory(), alloc.offset()) }
                {
                    unsafe { device.destroy_buffer(buffer, None) };
                    let _ = lock(a).free(alloc);
                    return Err(Error::Vulkan {
                        call: "vkBindBufferMemory",
                        result,
                    });
                }
                Ok((buffer, Allocation::Gpu(alloc)))
            }
            Self::Vma(a) => {
                use vk_mem::Alloc;
                let ci = vma_info(location);
                // SAFETY: valid create infos.
                let (buffer, alloc) =
                    unsafe { a.create_buffer(info, &ci) }.map_err(|result| Error::Vulkan {
                        call: "vmaCreateBuffer",
                        result,
                    })?;
                let mapped = a.get_allocation_info(&alloc).mapped_data.cast::<u8>();
                Ok((buffer, Allocation::Vma(alloc, mapped)))
            }
        }
    }

    pub(crate) fn create_image(
        &self,
        device: &ash::Device,
        info: &vk::ImageCreateInfo,
        location: MemoryLocation,
        name: &str,
    ) -> Result<(vk::Image, Allocation)> {
        match self {
            Self::Gpu(a) => {
                // SAFETY: as for buffers.
                let image =
                    unsafe { device.create_image(info, None) }.map_err(|result| Error::Vulkan {
                        call: "vkCreateImage",
                        result,
                    })?;
                let req = unsafe { device.get_image_memory_requirements(image) };
                let alloc = lock(a).allocate(&gpu_allocator::vulkan::AllocationCreateDesc {
                    name,
                    requirements: req,
                    location: gpu_location(location),
                    linear: info.tiling == vk::ImageTiling::LINEAR,
                    allocation_scheme: gpu_allocator::vulkan::AllocationScheme::GpuAllocatorManaged,
                });
                let alloc = match alloc {
                    Ok(x) => x,
                    Err(e) => {
                        unsafe { device.destroy_image(image, None) };
                        return Err(alloc_err(e));
                    }
                };
                if let Err(result) =
                    unsafe { device.bind_image_memory(image, alloc.memory(), alloc.offset()) }
                {
                    unsafe { device.destroy_image(image, None) };
                    let _ = lock(a).free(alloc);
                    return Err(Error::Vulkan {
                        call: "vkBindImageMemory",
                        result,
                    });
                }
                Ok((image, Allocation::Gpu(alloc)))
            }
            Self::Vma(a) => {
                use vk_mem::Alloc;
                let ci = vma_info(location);
                // SAFETY: valid create infos.
                let (image, alloc) =
                    unsafe { a.create_image(info, &ci) }.map_err(|result| Error::Vulkan {
                        call: "vmaCreateImage",
                        result,
                    })?;
                let mapped = a.get_allocation_info(&alloc).mapped_data.cast::<u8>();
                Ok((image, Allocation::Vma(alloc, mapped)))
            }
        }
    }

    /// # Safety
    /// The GPU must be done with the buffer.
    pub(crate) unsafe fn free_buffer(&self, device: &ash::Device, b: vk::Buffer, a: Allocation) {
        match (self, a) {
            (Self::Gpu(al), Allocation::Gpu(x)) => {
                device.destroy_buffer(b, None);
                let _ = lock(al).free(x);
            }
            (Self::Vma(al), Allocation::Vma(mut x, _)) => al.destroy_buffer(b, &mut x),
            _ => device.destroy_buffer(b, None),
        }
    }

    /// # Safety
    /// The GPU must be done with the image.
    pub(crate) unsafe fn free_image(&self, device: &ash::Device, i: vk::Image, a: Allocation) {
        match (self, a) {
            (Self::Gpu(al), Allocation::Gpu(x)) => {
                device.destroy_image(i, None);
                let _ = lock(al).free(x);
            }
            (Self::Vma(al), Allocation::Vma(mut x, _)) => al.destroy_image(i, &mut x),
            _ => device.destroy_image(i, None),
        }
    }
}
