//! Instance, physical-device choice, logical device and queue: everything headless, no surface.
//!
//! The [`Context`] is a cheap handle (`Arc`) to the device. Every resource keeps one, so the
//! device outlives all of its objects; dropped objects wait in a deferred-destruction list until
//! the submission that may still use them has finished (see [`Context::defer`]).
use super::memory::{AllocatorBackend, AllocatorKind};
use crate::error::{Error, Result, VkCall};
use crate::util::lock;
use ash::vk;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// How to choose the device and what to turn on.
#[derive(Clone, Debug, Default)]
pub struct ContextOptions {
    /// Khronos validation with synchronization validation; messages are collected.
    pub validation: bool,
    /// Device index or a case-insensitive substring of its name; falls back to `ASHLAR_DEVICE`.
    pub device: Option<String>,
    pub allocator: AllocatorKind,
    /// Directory of GLSL sources compiled at run time instead of the embedded SPIR-V.
    pub shader_dir: Option<PathBuf>,
    /// Keep the pipeline cache in memory only (tests use this so runs are independent).
    pub no_pipeline_cache_file: bool,
    /// Present to this window: the instance gets the surface extensions its window system
    /// needs, the context owns a `VkSurfaceKHR` for it, the queue family must be able to
    /// present to it and the device gets VK_KHR_swapchain (see [`super::swapchain`]).
    pub window: Option<WindowHandles>,
}

/// The raw handles of a window to present to (from `raw-window-handle`, which winit and every
/// other windowing crate provides). The window must outlive the [`Context`].
#[derive(Clone, Copy, Debug)]
pub struct WindowHandles {
    pub display: raw_window_handle::RawDisplayHandle,
    pub window: raw_window_handle::RawWindowHandle,
}

/// The presentation half of a context made with [`ContextOptions::window`].
pub(crate) struct Presentation {
    pub(crate) surface_fn: ash::khr::surface::Instance,
    pub(crate) surface: vk::SurfaceKHR,
    pub(crate) swapchain_fn: ash::khr::swapchain::Device,
}

/// Optional device features the book's techniques need, enabled when the device has them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Features {
    pub geometry_shader: bool,
    pub tessellation_shader: bool,
    pub fill_mode_non_solid: bool,
    pub sampler_anisotropy: bool,
    pub pipeline_statistics_query: bool,
    pub multi_draw_indirect: bool,
    pub wide_lines: bool,
    pub transform_feedback: bool,
    /// Storage-buffer writes from vertex shaders (used to read back GPU-skinned vertices).
    /// Also covers tessellation and geometry shaders (vertexPipelineStoresAndAtomics).
    pub vertex_pipeline_stores: bool,
    /// Storage-buffer/image writes and atomics from fragment shaders
    /// (fragmentStoresAndAtomics).
    pub fragment_stores: bool,
    /// Geometry shaders may emit to more than one vertex stream for transform feedback
    /// (VkPhysicalDeviceTransformFeedbackFeaturesEXT::geometryStreams).
    pub geometry_streams: bool,
    /// Indirect draws may start at an instance other than 0 (drawIndirectFirstInstance): the
    /// draw-call technique's indirect mode selects each object's data by its instance index.
    pub draw_indirect_first_instance: bool,
    /// Point sizes other than 1 (largePoints): point sprites of `gl_PointSize` 15.
    pub large_points: bool,
    /// Occlusion queries may count samples exactly (occlusionQueryPrecise), not only report
    /// "some passed".
    pub occlusion_query_precise: bool,
    /// `vkCmdDrawIndexedIndirectCount` (Vulkan 1.2 drawIndirectCount): the draw count read
    /// from a buffer a compute shader wrote.
    pub draw_indirect_count: bool,
    /// 64-bit floats in shaders (shaderFloat64): the fractals' `precision=double`.
    pub shader_float64: bool,
}

/// What a device's subgroups can do (VkPhysicalDeviceSubgroupProperties).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Subgroup {
    /// Invocations per subgroup.
    pub size: u32,
    pub stages: vk::ShaderStageFlags,
    pub operations: vk::SubgroupFeatureFlags,
}

impl Subgroup {
    /// Whether compute shaders may use `subgroupAdd`/`subgroupMin`/`subgroupMax` and the
    /// subgroup basics (`gl_SubgroupID`, elect).
    pub fn compute_arithmetic(&self) -> bool {
        self.stages.contains(vk::ShaderStageFlags::COMPUTE)
            && self
                .operations
                .contains(vk::SubgroupFeatureFlags::BASIC | vk::SubgroupFeatureFlags::ARITHMETIC)
    }
}

/// One optional device feature, as a technique declares it needs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Feature {
    GeometryShader,
    TessellationShader,
    FillModeNonSolid,
    SamplerAnisotropy,
    PipelineStatisticsQuery,
    MultiDrawIndirect,
    WideLines,
    TransformFeedback,
    VertexPipelineStores,
    FragmentStores,
    GeometryStreams,
    DrawIndirectFirstInstance,
    LargePoints,
    OcclusionQueryPrecise,
    DrawIndirectCount,
    ShaderFloat64,
}

impl Feature {
    /// The name Vulkan gives it (a feature bit or an extension).
    pub fn name(self) -> &'static str {
        match self {
            Feature::GeometryShader => "geometryShader",
            Feature::TessellationShader => "tessellationShader",
            Feature::FillModeNonSolid => "fillModeNonSolid",
            Feature::SamplerAnisotropy => "samplerAnisotropy",
            Feature::PipelineStatisticsQuery => "pipelineStatisticsQuery",
            Feature::MultiDrawIndirect => "multiDrawIndirect",
            Feature::WideLines => "wideLines",
            Feature::TransformFeedback => "VK_EXT_transform_feedback",
            Feature::VertexPipelineStores => "vertexPipelineStoresAndAtomics",
            Feature::FragmentStores => "fragmentStoresAndAtomics",
            Feature::GeometryStreams => "geometryStreams",
            Feature::DrawIndirectFirstInstance => "drawIndirectFirstInstance",
            Feature::LargePoints => "largePoints",
            Feature::OcclusionQueryPrecise => "occlusionQueryPrecise",
            Feature::DrawIndirectCount => "drawIndirectCount",
            Feature::ShaderFloat64 => "shaderFloat64",
        }
    }
}

impl Features {
    /// Whether the device has `f` (and the context enabled it).
    pub fn has(&self, f: Feature) -> bool {
        match f {
            Feature::GeometryShader => self.geometry_shader,
            Feature::TessellationShader => self.tessellation_shader,
            Feature::FillModeNonSolid => self.fill_mode_non_solid,
            Feature::SamplerAnisotropy => self.sampler_anisotropy,
            Feature::PipelineStatisticsQuery => self.pipeline_statistics_query,
            Feature::MultiDrawIndirect => self.multi_draw_indirect,
            Feature::WideLines => self.wide_lines,
            Feature::TransformFeedback => self.transform_feedback,
            Feature::VertexPipelineStores => self.vertex_pipeline_stores,
            Feature::FragmentStores => self.fragment_stores,
            Feature::GeometryStreams => self.geometry_streams,
            Feature::DrawIndirectFirstInstance => self.draw_indirect_first_instance,
            Feature::LargePoints => self.large_points,
            Feature::OcclusionQueryPrecise => self.occlusion_query_precise,
            Feature::DrawIndirectCount => self.draw_indirect_count,
            Feature::ShaderFloat64 => self.shader_float64,
        }
    }

    pub fn list(&self) -> [(&'static str, bool); 9] {
        [
            ("geometryShader", self.geometry_shader),
            ("tessellationShader", self.tessellation_shader),
            ("fillModeNonSolid", self.fill_mode_non_solid),
            ("samplerAnisotropy", self.sampler_anisotropy),
            ("pipelineStatisticsQuery", self.pipeline_statistics_query),
            ("multiDrawIndirect", self.multi_draw_indirect),
            ("wideLines", self.wide_lines),
            ("VK_EXT_transform_feedback", self.transform_feedback),
            (
                "vertexPipelineStoresAndAtomics",
                self.vertex_pipeline_stores,
            ),
        ]
    }

    /// Every optional feature with its state: [`Features::list`] and the features added after
    /// it (fragment stores, geometry streams).
    pub fn list_all(&self) -> Vec<(&'static str, bool)> {
        let mut all = self.list().to_vec();
        all.push(("fragmentStoresAndAtomics", self.fragment_stores));
        all.push(("geometryStreams", self.geometry_streams));
        all.push((
            "drawIndirectFirstInstance",
            self.draw_indirect_first_instance,
        ));
        all
    }
}

/// What `ashlar info` reports of one physical device.
#[derive(Clone, Debug)]
pub struct DeviceReport {
    pub index: usize,
    pub name: String,
    pub device_type: String,
    pub api_version: String,
    pub driver_name: String,
    pub driver_info: String,
    pub vendor_id: u32,
    pub device_id: u32,
    pub features: Features,
    pub limits: Vec<(&'static str, String)>,
    pub selected: bool,
}

struct ValidationSink {
    messages: Mutex<Vec<String>>,
}

/// Objects whose destruction waits for the GPU.
pub(crate) enum Deferred {
    Buffer(vk::Buffer, super::memory::Allocation),
    Image(vk::Image, super::memory::Allocation),
    ImageView(vk::ImageView),
    Sampler(vk::Sampler),
    Pipeline(vk::Pipeline),
    PipelineLayout(vk::PipelineLayout),
    SetLayout(vk::DescriptorSetLayout),
    DescriptorPool(vk::DescriptorPool),
    RenderPass(vk::RenderPass),
    Framebuffer(vk::Framebuffer),
    QueryPool(vk::QueryPool),
}

pub(crate) struct Shared {
    _entry: ash::Entry,
    pub(crate) instance: ash::Instance,
    debug_instance: Option<ash::ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    validation: Option<Box<ValidationSink>>,
    pub(crate) physical: vk::PhysicalDevice,
    pub(crate) properties: vk::PhysicalDeviceProperties,
    pub(crate) memory_properties: vk::PhysicalDeviceMemoryProperties,
    pub(crate) features: Features,
    pub(crate) device: ash::Device,
    pub(crate) debug_device: Option<ash::ext::debug_utils::Device>,
    /// VK_EXT_transform_feedback's device functions, where the extension is enabled.
    transform_feedback: Option<ash::ext::transform_feedback::Device>,
    transform_feedback_properties:
        Option<vk::PhysicalDeviceTransformFeedbackPropertiesEXT<'static>>,
    subgroup: Subgroup,
    pub(crate) queue: Mutex<vk::Queue>,
    pub(crate) queue_family: u32,
    pub(crate) allocator: std::mem::ManuallyDrop<AllocatorBackend>,
    timeline: vk::Semaphore,
    submitted: AtomicU64,
    deferred: Mutex<Vec<(u64, Deferred)>>,
    pub(crate) pipeline_cache: vk::PipelineCache,
    pipeline_cache_path: Option<PathBuf>,
    pub(crate) shader_dir: Option<PathBuf>,
    one_shot_pool: Mutex<vk::CommandPool>,
    pub(crate) unified_host_memory: bool,
    /// Every shader loaded for a pipeline, in order (`ashlar shaders list`).
    pub(crate) shaders_loaded: Mutex<Vec<String>>,
    /// The surface and swapchain functions, when presenting to a window.
    pub(crate) presentation: Option<Presentation>,
}

/// Handle to the Vulkan device and everything that lives as long as it.
#[derive(Clone)]
pub struct Context {
    pub(crate) shared: Arc<Shared>,
}

unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data; `user` is the boxed sink owned by `Shared`,
    // which outlives the messenger.
    let message = unsafe {
        data.as_ref()
            .and_then(|d| d.message_as_c_str())
            .map(|m| m.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let text = format!("[{severity:?} {kind:?}] {message}");
    // Performance hints (e.g. a vertex output one fragment shader of several ignores) are
    // logged, not counted: only validation and general warnings/errors fail a run.
    if kind == vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE {
        log::info!("{text}");
        return vk::FALSE;
    }
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        log::error!("{text}");
    } else {
        log::warn!("{text}");
    }
    if let Some(sink) = unsafe { (user as *const ValidationSink).as_ref() } {
        if let Ok(mut m) = sink.messages.lock() {
            m.push(text);
        }
    }
    vk::FALSE
}

fn device_type_name(t: vk::PhysicalDeviceType) -> &'static str {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete",
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual",
        vk::PhysicalDeviceType::CPU => "cpu",
        _ => "other",
    }
}

fn type_rank(t: vk::PhysicalDeviceType) -> u32 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

fn version_string(v: u32) -> String {
    format!(
        "{}.{}.{}",
        vk::api_version_major(v),
        vk::api_version_minor(v),
        vk::api_version_patch(v)
    )
}

fn c_name(raw: &[c_char]) -> String {
    // SAFETY-free: the array is NUL-terminated by the spec; fall back to lossy bytes.
    let bytes: Vec<u8> = raw
        .iter()
        .take_while(|&&c| c != 0)
        .map(|&c| c as u8)
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Loads the system's Vulkan loader, or the library named by `ASHLAR_VULKAN_LOADER`.
fn load_entry() -> Result<ash::Entry> {
    // SAFETY: loading a Vulkan loader library; no other thread is initialising it.
    // An empty variable means unset, as for every ashlar variable.
    match std::env::var_os("ASHLAR_VULKAN_LOADER").filter(|p| !p.is_empty()) {
        Some(path) => unsafe { ash::Entry::load_from(&path) }
            .map_err(|e| Error::Loader(format!("{}: {e}", path.to_string_lossy()))),
        None => unsafe { ash::Entry::load() }.map_err(|e| Error::Loader(e.to_string())),
    }
}

/// vkCreateInstance, with "no driver installed" told apart from other failures.
fn create_instance(entry: &ash::Entry, info: &vk::InstanceCreateInfo) -> Result<ash::Instance> {
    // SAFETY: the caller's create info is valid; the caller destroys the instance.
    match unsafe { entry.create_instance(info, None) } {
        Ok(i) => Ok(i),
        // The loader found no ICD (no driver package installed).
        Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER) => Err(Error::NoDevice),
        Err(result) => Err(Error::Vulkan {
            call: "vkCreateInstance",
            result,
        }),
    }
}

struct Candidate {
    physical: vk::PhysicalDevice,
    properties: vk::PhysicalDeviceProperties,
    name: String,
    queue_family: u32,
}

/// The devices that can run ashlar (Vulkan 1.2, a graphics and compute queue), and with a
/// surface only those whose chosen queue family can present to it.
fn candidates(
    instance: &ash::Instance,
    surface: Option<&(ash::khr::surface::Instance, vk::SurfaceKHR)>,
) -> Result<Vec<Candidate>> {
    // SAFETY: valid instance.
    let physicals =
        unsafe { instance.enumerate_physical_devices() }.call("vkEnumeratePhysicalDevices")?;
    let mut out = Vec::new();
    for physical in physicals {
        // SAFETY: handles come from the instance above.
        let properties = unsafe { instance.get_physical_device_properties(physical) };
        if properties.api_version < vk::API_VERSION_1_2 {
            continue;
        }
        let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
        let want = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
        let presents = |i: usize| match surface {
            None => true,
            // SAFETY: valid handles; a failed query counts as "cannot present".
            Some((f, sf)) => unsafe {
                f.get_physical_device_surface_support(physical, i as u32, *sf)
                    .unwrap_or(false)
            },
        };
        let Some(queue_family) = (0..families.len())
            .position(|i| {
                let f = &families[i];
                f.queue_flags.contains(want) && f.timestamp_valid_bits > 0 && presents(i)
            })
            .or_else(|| {
                (0..families.len())
                    .position(|i| families[i].queue_flags.contains(want) && presents(i))
            })
        else {
            continue;
        };
        out.push(Candidate {
            physical,
            name: c_name(&properties.device_name),
            properties,
            queue_family: queue_family as u32,
        });
    }
    Ok(out)
}

fn choose(cands: &[Candidate], selector: Option<&str>) -> Result<usize> {
    if cands.is_empty() {
        return Err(Error::NoDevice);
    }
    match selector {
        Some(sel) => {
            let found = match sel.parse::<usize>() {
                Ok(i) if i < cands.len() => Some(i),
                Ok(_) => None,
                Err(_) => {
                    let s = sel.to_lowercase();
                    cands
                        .iter()
                        .position(|c| c.name.to_lowercase().contains(&s))
                }
            };
            found.ok_or_else(|| Error::DeviceNotFound {
                selector: sel.to_string(),
                available: cands
                    .iter()
                    .enumerate()
                    .map(|(i, c)| format!("{i}: {}", c.name))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
        }
        None => Ok((0..cands.len())
            .min_by_key(|&i| (type_rank(cands[i].properties.device_type), i))
            .unwrap_or(0)),
    }
}

fn query_features(instance: &ash::Instance, physical: vk::PhysicalDevice) -> (Features, bool) {
    // SAFETY: valid handles; chained structs live on this stack frame.
    let base = unsafe { instance.get_physical_device_features(physical) };
    let exts =
        unsafe { instance.enumerate_device_extension_properties(physical) }.unwrap_or_default();
    let has_xfb = exts
        .iter()
        .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::transform_feedback::NAME));
    let mut xfb = vk::PhysicalDeviceTransformFeedbackFeaturesEXT::default();
    if has_xfb {
        let mut f2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut xfb);
        unsafe { instance.get_physical_device_features2(physical, &mut f2) };
    }
    let mut v12 = vk::PhysicalDeviceVulkan12Features::default();
    let mut f2 = vk::PhysicalDeviceFeatures2::default().push_next(&mut v12);
    unsafe { instance.get_physical_device_features2(physical, &mut f2) };
    (
        Features {
            geometry_shader: base.geometry_shader == vk::TRUE,
            tessellation_shader: base.tessellation_shader == vk::TRUE,
            fill_mode_non_solid: base.fill_mode_non_solid == vk::TRUE,
            sampler_anisotropy: base.sampler_anisotropy == vk::TRUE,
            pipeline_statistics_query: base.pipeline_statistics_query == vk::TRUE,
            multi_draw_indirect: base.multi_draw_indirect == vk::TRUE,
            wide_lines: base.wide_lines == vk::TRUE,
            transform_feedback: has_xfb && xfb.transform_feedback == vk::TRUE,
            vertex_pipeline_stores: base.vertex_pipeline_stores_and_atomics == vk::TRUE,
            fragment_stores: base.fragment_stores_and_atomics == vk::TRUE,
            // Streams only mean something with geometry shaders and transform feedback.
            geometry_streams: has_xfb
                && xfb.transform_feedback == vk::TRUE
                && xfb.geometry_streams == vk::TRUE
                && base.geometry_shader == vk::TRUE,
            draw_indirect_first_instance: base.draw_indirect_first_instance == vk::TRUE,
            large_points: base.large_points == vk::TRUE,
            occlusion_query_precise: base.occlusion_query_precise == vk::TRUE,
            draw_indirect_count: v12.draw_indirect_count == vk::TRUE,
            shader_float64: base.shader_float64 == vk::TRUE,
        },
        v12.timeline_semaphore == vk::TRUE,
    )
}

fn driver_strings(instance: &ash::Instance, physical: vk::PhysicalDevice) -> (String, String) {
    let mut driver = vk::PhysicalDeviceDriverProperties::default();
    let mut p2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
    // SAFETY: valid handles, chain on the stack.
    unsafe { instance.get_physical_device_properties2(physical, &mut p2) };
    (c_name(&driver.driver_name), c_name(&driver.driver_info))
}

fn limits_of(p: &vk::PhysicalDeviceProperties) -> Vec<(&'static str, String)> {
    let l = &p.limits;
    vec![
        ("maxImageDimension2D", l.max_image_dimension2_d.to_string()),
        ("maxFramebufferWidth", l.max_framebuffer_width.to_string()),
        ("maxFramebufferHeight", l.max_framebuffer_height.to_string()),
        (
            "maxPushConstantsSize",
            l.max_push_constants_size.to_string(),
        ),
        ("maxColorAttachments", l.max_color_attachments.to_string()),
        (
            "maxBoundDescriptorSets",
            l.max_bound_descriptor_sets.to_string(),
        ),
        ("maxSamplerAnisotropy", l.max_sampler_anisotropy.to_string()),
        (
            "maxTessellationGenerationLevel",
            l.max_tessellation_generation_level.to_string(),
        ),
        (
            "maxGeometryOutputVertices",
            l.max_geometry_output_vertices.to_string(),
        ),
        (
            "maxComputeWorkGroupInvocations",
            l.max_compute_work_group_invocations.to_string(),
        ),
        ("timestampPeriod", format!("{} ns", l.timestamp_period)),
        (
            "timestampComputeAndGraphics",
            (l.timestamp_compute_and_graphics == vk::TRUE).to_string(),
        ),
        ("lineWidthRange", format!("{:?}", l.line_width_range)),
    ]
}

/// Lists the Vulkan devices without creating one (for `ashlar info`).
pub fn enumerate_devices(selector: Option<&str>) -> Result<(String, Vec<DeviceReport>)> {
    let entry = load_entry()?;
    let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_2);
    let info = vk::InstanceCreateInfo::default().application_info(&app);
    // Plain instance, destroyed below.
    let instance = create_instance(&entry, &info)?;
    let loader_version = unsafe { entry.try_enumerate_instance_version() }
        .ok()
        .flatten()
        .map(version_string)
        .unwrap_or_else(|| "1.0".into());
    let result = (|| {
        let cands = candidates(&instance, None)?;
        let env = std::env::var("ASHLAR_DEVICE")
            .ok()
            .filter(|s| !s.is_empty());
        let chosen = choose(
            &cands,
            selector.filter(|s| !s.is_empty()).or(env.as_deref()),
        )?;
        Ok(cands
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let (features, _) = query_features(&instance, c.physical);
                let (driver_name, driver_info) = driver_strings(&instance, c.physical);
                DeviceReport {
                    index: i,
                    name: c.name.clone(),
                    device_type: device_type_name(c.properties.device_type).into(),
                    api_version: version_string(c.properties.api_version),
                    driver_name,
                    driver_info,
                    vendor_id: c.properties.vendor_id,
                    device_id: c.properties.device_id,
                    features,
                    limits: limits_of(&c.properties),
                    selected: i == chosen,
                }
            })
            .collect())
    })();
    // SAFETY: no child objects remain.
    unsafe { instance.destroy_instance(None) };
    result.map(|r| (loader_version, r))
}

/// Largest pipeline-cache file read back (lavapipe's for every technique is a few MiB).
pub const MAX_PIPELINE_CACHE_BYTES: u64 = 256 << 20;

fn pipeline_cache_path(props: &vk::PhysicalDeviceProperties) -> Option<PathBuf> {
    // The XDG base-directory spec: a relative XDG_CACHE_HOME is invalid and ignored.
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
    let uuid: String = props
        .pipeline_cache_uuid
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    Some(base.join("ashlar").join(format!(
        "pipelines-{uuid}-{:08x}-{:08x}.bin",
        props.device_id, props.driver_version
    )))
}

/// The pipeline cache at `path`, or nothing (a miss, logged) when the file is not a regular
/// file, is larger than [`MAX_PIPELINE_CACHE_BYTES`], cannot be read, or its header (Vulkan's
/// `VkPipelineCacheHeaderVersionOne`) is not this device's.
fn read_pipeline_cache(path: &std::path::Path, props: &vk::PhysicalDeviceProperties) -> Vec<u8> {
    use std::io::Read;
    let miss = |why: String| {
        log::warn!("pipeline cache {} ignored: {why}", path.display());
        Vec::new()
    };
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        // No cache yet: the usual first run, not worth a warning.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Vec::new(),
        Err(e) => return miss(e.to_string()),
    };
    if !meta.is_file() {
        return miss("not a regular file".into());
    }
    if meta.len() > MAX_PIPELINE_CACHE_BYTES {
        return miss(format!(
            "{} bytes, more than {MAX_PIPELINE_CACHE_BYTES}",
            meta.len()
        ));
    }
    let mut data = Vec::new();
    let read = std::fs::File::open(path)
        .and_then(|f| f.take(MAX_PIPELINE_CACHE_BYTES + 1).read_to_end(&mut data));
    if let Err(e) = read {
        return miss(e.to_string());
    }
    if data.len() as u64 > MAX_PIPELINE_CACHE_BYTES {
        return miss("it grew while being read".into());
    }
    let word = |i: usize| {
        data.get(4 * i..4 * i + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let header_ok = word(0).is_some_and(|len| len >= 32 && len as usize <= data.len())
        && word(1) == Some(1)
        && word(2) == Some(props.vendor_id)
        && word(3) == Some(props.device_id)
        && data.get(16..32) == Some(&props.pipeline_cache_uuid[..]);
    if !header_ok {
        return miss("its header is not this device's".into());
    }
    data
}

impl Context {
    pub fn new(options: &ContextOptions) -> Result<Context> {
        // A shader directory that is not there would silently fall back to the built-in SPIR-V.
        if let Some(dir) = &options.shader_dir {
            if !dir.is_dir() {
                return Err(Error::Parameter(format!(
                    "--shader-dir {}: not a directory",
                    dir.display()
                )));
            }
        }
        let entry = load_entry()?;
        let layers = unsafe { entry.enumerate_instance_layer_properties() }
            .call("vkEnumerateInstanceLayerProperties")?;
        let has_layer = layers
            .iter()
            .any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER));
        if options.validation && !has_layer {
            return Err(Error::NoValidationLayer);
        }
        let available = unsafe { entry.enumerate_instance_extension_properties(None) }
            .call("vkEnumerateInstanceExtensionProperties")?;
        let mut has_debug_utils = available
            .iter()
            .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::debug_utils::NAME));
        let mut has_validation_features = false;
        if options.validation {
            let layer_exts =
                unsafe { entry.enumerate_instance_extension_properties(Some(VALIDATION_LAYER)) }
                    .call("vkEnumerateInstanceExtensionProperties")?;
            has_debug_utils |= layer_exts
                .iter()
                .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::debug_utils::NAME));
            has_validation_features = layer_exts
                .iter()
                .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::validation_features::NAME));
        }
        let mut extensions: Vec<*const c_char> = Vec::new();
        if has_debug_utils {
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
        }
        if has_validation_features {
            extensions.push(ash::ext::validation_features::NAME.as_ptr());
        }
        if let Some(w) = &options.window {
            // VK_KHR_surface and the window system's own (xcb, xlib, wayland, ...).
            let needed = ash_window::enumerate_required_extensions(w.display).map_err(|r| {
                Error::Unsupported(format!(
                    "presenting to this window system: no Vulkan surface extension for it ({r:?})"
                ))
            })?;
            for &name in needed {
                // SAFETY: ash-window returns pointers to static NUL-terminated names.
                let cname = unsafe { CStr::from_ptr(name) };
                if !available
                    .iter()
                    .any(|e| e.extension_name_as_c_str() == Ok(cname))
                {
                    return Err(Error::Unsupported(format!(
                        "presenting: the Vulkan loader offers no {} (install the driver's window-system support)",
                        cname.to_string_lossy()
                    )));
                }
                extensions.push(name);
            }
        }
        let layer_names = [VALIDATION_LAYER.as_ptr()];
        let app_name = CString::new("ashlar").unwrap_or_default();
        let app = vk::ApplicationInfo::default()
            .application_name(&app_name)
            .engine_name(&app_name)
            .api_version(vk::API_VERSION_1_2);
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut vfeatures =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        let sink = options.validation.then(|| {
            Box::new(ValidationSink {
                messages: Mutex::new(Vec::new()),
            })
        });
        let severity = vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
            | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR;
        let types = vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
            | vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
            | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE;
        let user_ptr = sink
            .as_ref()
            .map(|s| s.as_ref() as *const ValidationSink as *mut c_void)
            .unwrap_or(std::ptr::null_mut());
        let mut messenger_info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(severity)
            .message_type(types)
            .pfn_user_callback(Some(debug_callback))
            .user_data(user_ptr);
        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_extension_names(&extensions);
        if options.validation {
            info = info.enabled_layer_names(&layer_names);
            if has_validation_features {
                info = info.push_next(&mut vfeatures);
            }
            if has_debug_utils {
                // Also catches messages from vkCreateInstance/vkDestroyInstance themselves.
                info = info.push_next(&mut messenger_info);
            }
        }
        // All pointers in `info` point at locals that outlive the call.
        let instance = create_instance(&entry, &info)?;
        let debug_instance =
            has_debug_utils.then(|| ash::ext::debug_utils::Instance::new(&entry, &instance));
        let messenger = match (&debug_instance, options.validation) {
            (Some(di), true) => {
                let mi = vk::DebugUtilsMessengerCreateInfoEXT::default()
                    .message_severity(severity)
                    .message_type(types)
                    .pfn_user_callback(Some(debug_callback))
                    .user_data(user_ptr);
                // SAFETY: the sink outlives the messenger (both owned by Shared, messenger destroyed first).
                unsafe { di.create_debug_utils_messenger(&mi, None) }
                    .call("vkCreateDebugUtilsMessengerEXT")?
            }
            _ => vk::DebugUtilsMessengerEXT::null(),
        };
        let destroy_instance = |instance: &ash::Instance| unsafe {
            if let Some(di) = &debug_instance {
                if messenger != vk::DebugUtilsMessengerEXT::null() {
                    di.destroy_debug_utils_messenger(messenger, None);
                }
            }
            instance.destroy_instance(None);
        };
        let surface = match &options.window {
            None => None,
            Some(w) => {
                let surface_fn = ash::khr::surface::Instance::new(&entry, &instance);
                // SAFETY: the handles are a live window's (the caller keeps it open for the
                // context's lifetime); the surface is destroyed before the instance.
                match unsafe {
                    ash_window::create_surface(&entry, &instance, w.display, w.window, None)
                } {
                    Ok(sf) => Some((surface_fn, sf)),
                    Err(result) => {
                        destroy_instance(&instance);
                        return Err(Error::Vulkan {
                            call: "vkCreate*SurfaceKHR",
                            result,
                        });
                    }
                }
            }
        };
        let destroy_instance = |instance: &ash::Instance| {
            if let Some((f, sf)) = &surface {
                // SAFETY: nothing was created from the surface yet.
                unsafe { f.destroy_surface(*sf, None) };
            }
            destroy_instance(instance)
        };
        let cands = match candidates(&instance, surface.as_ref()) {
            Ok(c) => c,
            Err(e) => {
                destroy_instance(&instance);
                return Err(e);
            }
        };
        // An empty --device or ASHLAR_DEVICE means unset.
        let env = std::env::var("ASHLAR_DEVICE")
            .ok()
            .filter(|s| !s.is_empty());
        let selector = options
            .device
            .as_deref()
            .filter(|s| !s.is_empty())
            .or(env.as_deref());
        let chosen = match choose(&cands, selector) {
            Ok(c) => c,
            Err(e) => {
                destroy_instance(&instance);
                return Err(e);
            }
        };
        let cand = &cands[chosen];
        let physical = cand.physical;
        let (features, timeline_ok) = query_features(&instance, physical);
        if !timeline_ok {
            destroy_instance(&instance);
            return Err(Error::Unsupported(format!(
                "device '{}' lacks timeline semaphores (Vulkan 1.2)",
                cand.name
            )));
        }
        let base = vk::PhysicalDeviceFeatures::default()
            .geometry_shader(features.geometry_shader)
            .tessellation_shader(features.tessellation_shader)
            .fill_mode_non_solid(features.fill_mode_non_solid)
            .sampler_anisotropy(features.sampler_anisotropy)
            .pipeline_statistics_query(features.pipeline_statistics_query)
            .multi_draw_indirect(features.multi_draw_indirect)
            .draw_indirect_first_instance(features.draw_indirect_first_instance)
            .wide_lines(features.wide_lines)
            .large_points(features.large_points)
            .occlusion_query_precise(features.occlusion_query_precise)
            .vertex_pipeline_stores_and_atomics(features.vertex_pipeline_stores)
            .fragment_stores_and_atomics(features.fragment_stores)
            .shader_float64(features.shader_float64);
        let mut v12 = vk::PhysicalDeviceVulkan12Features::default()
            .timeline_semaphore(true)
            .draw_indirect_count(features.draw_indirect_count);
        let mut xfb = vk::PhysicalDeviceTransformFeedbackFeaturesEXT::default()
            .transform_feedback(features.transform_feedback)
            .geometry_streams(features.geometry_streams);
        let mut device_exts: Vec<*const c_char> = Vec::new();
        if features.transform_feedback {
            device_exts.push(ash::ext::transform_feedback::NAME.as_ptr());
        }
        if surface.is_some() {
            let exts = unsafe { instance.enumerate_device_extension_properties(physical) }
                .unwrap_or_default();
            if !exts
                .iter()
                .any(|e| e.extension_name_as_c_str() == Ok(ash::khr::swapchain::NAME))
            {
                destroy_instance(&instance);
                return Err(Error::Unsupported(format!(
                    "presenting: device '{}' lacks VK_KHR_swapchain",
                    cand.name
                )));
            }
            device_exts.push(ash::khr::swapchain::NAME.as_ptr());
        }
        let priorities = [1.0f32];
        let queue_info = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(cand.queue_family)
            .queue_priorities(&priorities)];
        let mut dinfo = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_extension_names(&device_exts)
            .enabled_features(&base)
            .push_next(&mut v12);
        if features.transform_feedback {
            dinfo = dinfo.push_next(&mut xfb);
        }
        // SAFETY: pointers in dinfo reference locals.
        let device = match unsafe { instance.create_device(physical, &dinfo, None) } {
            Ok(d) => d,
            Err(result) => {
                destroy_instance(&instance);
                return Err(Error::Vulkan {
                    call: "vkCreateDevice",
                    result,
                });
            }
        };
        // From here on, Shared's Drop tears everything down.
        let queue = unsafe { device.get_device_queue(cand.queue_family, 0) };
        let memory_properties = unsafe { instance.get_physical_device_memory_properties(physical) };
        let unified_host_memory = super::memory::is_unified(&memory_properties);
        let allocator = AllocatorBackend::new(options.allocator, &instance, &device, physical);
        let allocator = match allocator {
            Ok(a) => a,
            Err(e) => {
                unsafe { device.destroy_device(None) };
                destroy_instance(&instance);
                return Err(e);
            }
        };
        let debug_device = debug_instance
            .as_ref()
            .map(|_| ash::ext::debug_utils::Device::new(&instance, &device));
        let transform_feedback = features
            .transform_feedback
            .then(|| ash::ext::transform_feedback::Device::new(&instance, &device));
        let transform_feedback_properties = features.transform_feedback.then(|| {
            let mut xp = vk::PhysicalDeviceTransformFeedbackPropertiesEXT::default();
            let mut p2 = vk::PhysicalDeviceProperties2::default().push_next(&mut xp);
            // SAFETY: valid handles; the chain lives on this stack frame.
            unsafe { instance.get_physical_device_properties2(physical, &mut p2) };
            // Detach it from the chain: nothing may point into this frame.
            xp.p_next = std::ptr::null_mut();
            xp
        });
        let subgroup = {
            let mut sp = vk::PhysicalDeviceSubgroupProperties::default();
            let mut p2 = vk::PhysicalDeviceProperties2::default().push_next(&mut sp);
            // SAFETY: valid handles; core in Vulkan 1.1, which the device has (1.2 checked).
            unsafe { instance.get_physical_device_properties2(physical, &mut p2) };
            Subgroup {
                size: sp.subgroup_size,
                stages: sp.supported_stages,
                operations: sp.supported_operations,
            }
        };
        let mut type_info = vk::SemaphoreTypeCreateInfo::default()
            .semaphore_type(vk::SemaphoreType::TIMELINE)
            .initial_value(0);
        let sinfo = vk::SemaphoreCreateInfo::default().push_next(&mut type_info);
        let timeline = unsafe { device.create_semaphore(&sinfo, None) };
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(cand.queue_family)
            .flags(
                vk::CommandPoolCreateFlags::TRANSIENT
                    | vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER,
            );
        let one_shot_pool = unsafe { device.create_command_pool(&pool_info, None) };
        let cache_path = if options.no_pipeline_cache_file {
            None
        } else {
            pipeline_cache_path(&cand.properties)
        };
        let cache_data = cache_path
            .as_ref()
            .map(|p| read_pipeline_cache(p, &cand.properties))
            .unwrap_or_default();
        let cache_info = vk::PipelineCacheCreateInfo::default().initial_data(&cache_data);
        let pipeline_cache =
            unsafe { device.create_pipeline_cache(&cache_info, None) }.or_else(|_| {
                // A stale or corrupt cache file: start empty.
                unsafe {
                    device.create_pipeline_cache(&vk::PipelineCacheCreateInfo::default(), None)
                }
            });
        let presentation = surface.map(|(surface_fn, surface)| Presentation {
            swapchain_fn: ash::khr::swapchain::Device::new(&instance, &device),
            surface_fn,
            surface,
        });
        let shared = Shared {
            _entry: entry,
            instance,
            debug_instance,
            messenger,
            validation: sink,
            physical,
            properties: cand.properties,
            memory_properties,
            features,
            device,
            debug_device,
            transform_feedback,
            transform_feedback_properties,
            subgroup,
            queue: Mutex::new(queue),
            queue_family: cand.queue_family,
            allocator: std::mem::ManuallyDrop::new(allocator),
            timeline: timeline.unwrap_or_default(),
            submitted: AtomicU64::new(0),
            deferred: Mutex::new(Vec::new()),
            pipeline_cache: pipeline_cache.unwrap_or_default(),
            pipeline_cache_path: cache_path,
            shader_dir: options.shader_dir.clone(),
            one_shot_pool: Mutex::new(one_shot_pool.unwrap_or_default()),
            unified_host_memory,
            shaders_loaded: Mutex::new(Vec::new()),
            presentation,
        };
        // Errors of the last three creations are reported only now, so Shared cleans up.
        timeline.call("vkCreateSemaphore")?;
        one_shot_pool.call("vkCreateCommandPool")?;
        pipeline_cache.call("vkCreatePipelineCache")?;
        let ctx = Context {
            shared: Arc::new(shared),
        };
        ctx.set_name(ctx.shared.timeline, "ashlar.timeline");
        ctx.set_name(*lock(&ctx.shared.one_shot_pool), "ashlar.one-shot-pool");
        ctx.set_name(ctx.shared.pipeline_cache, "ashlar.pipeline-cache");
        ctx.set_name(ctx.shared.device.handle(), "ashlar.device");
        ctx.set_name(queue, "ashlar.queue");
        log::info!(
            "device: {} ({}), allocator: {:?}",
            cand.name,
            device_type_name(cand.properties.device_type),
            options.allocator
        );
        Ok(ctx)
    }

    pub fn device(&self) -> &ash::Device {
        &self.shared.device
    }
    pub fn instance(&self) -> &ash::Instance {
        &self.shared.instance
    }
    pub fn physical_device(&self) -> vk::PhysicalDevice {
        self.shared.physical
    }
    pub fn properties(&self) -> &vk::PhysicalDeviceProperties {
        &self.shared.properties
    }
    pub fn limits(&self) -> &vk::PhysicalDeviceLimits {
        &self.shared.properties.limits
    }
    pub fn device_name(&self) -> String {
        c_name(&self.shared.properties.device_name)
    }
    /// The driver's name and version text (VkPhysicalDeviceDriverProperties).
    pub fn driver(&self) -> (String, String) {
        driver_strings(&self.shared.instance, self.physical_device())
    }
    pub fn memory_properties(&self) -> &vk::PhysicalDeviceMemoryProperties {
        &self.shared.memory_properties
    }
    pub fn features(&self) -> Features {
        self.shared.features
    }
    /// The device functions of VK_EXT_transform_feedback, or `None` where the device lacks it
    /// ([`Features::transform_feedback`]). ash 0.38 exposes them only as a table (`fp()`);
    /// [`super::transform_feedback::TransformFeedback`] wraps them as checked commands
    /// (bind buffers, begin/end, draw indirect byte count, indexed queries).
    pub fn transform_feedback(&self) -> Option<&ash::ext::transform_feedback::Device> {
        self.shared.transform_feedback.as_ref()
    }
    /// The transform-feedback limits (buffers, streams, strides), where the extension is
    /// enabled.
    pub fn transform_feedback_properties(
        &self,
    ) -> Option<vk::PhysicalDeviceTransformFeedbackPropertiesEXT<'static>> {
        self.shared.transform_feedback_properties
    }
    /// The device's subgroups (Vulkan 1.1 core): size, stages and operations.
    pub fn subgroup(&self) -> Subgroup {
        self.shared.subgroup
    }
    /// The sample counts a framebuffer with color and depth/stencil attachments supports.
    pub fn framebuffer_sample_counts(&self) -> vk::SampleCountFlags {
        let l = self.limits();
        l.framebuffer_color_sample_counts
            & l.framebuffer_depth_sample_counts
            & l.framebuffer_stencil_sample_counts
    }
    /// The largest sample count usable for MSAA with color and depth attachments together
    /// (Vulkan guarantees at least 4).
    pub fn max_sample_count(&self) -> vk::SampleCountFlags {
        highest_sample_count(self.framebuffer_sample_counts())
    }
    pub fn allocator_kind(&self) -> AllocatorKind {
        self.shared.allocator.kind()
    }
    pub fn queue_family(&self) -> u32 {
        self.shared.queue_family
    }
    /// True when all device memory is host-visible (lavapipe, most integrated GPUs): uploads
    /// and readbacks map the resource directly instead of going through a staging buffer.
    pub fn unified_host_memory(&self) -> bool {
        self.shared.unified_host_memory
    }
    pub fn validation_enabled(&self) -> bool {
        self.shared.validation.is_some()
    }

    /// Validation messages collected since the last call.
    pub fn take_validation_messages(&self) -> Vec<String> {
        self.shared
            .validation
            .as_ref()
            .map(|s| std::mem::take(&mut *lock(&s.messages)))
            .unwrap_or_default()
    }

    /// Turns collected validation messages into an error.
    pub fn check_validation(&self) -> Result<()> {
        let m = self.take_validation_messages();
        if m.is_empty() {
            Ok(())
        } else {
            Err(Error::Validation {
                count: m.len(),
                note: String::new(),
                messages: m.join("\n"),
            })
        }
    }

    /// The shaders loaded for pipelines since the last call, in order, each once.
    pub fn take_loaded_shaders(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for n in lock(&self.shared.shaders_loaded).drain(..) {
            if !names.contains(&n) {
                names.push(n);
            }
        }
        names
    }

    /// Like [`Context::check_validation`], a no-op when validation is off.
    pub fn check_validation_if_enabled(&self) -> Result<()> {
        if self.validation_enabled() {
            self.check_validation()
        } else {
            Ok(())
        }
    }

    /// Gives a Vulkan object a debug-utils name (shown by validation messages and RenderDoc).
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(dd) = &self.shared.debug_device else {
            return;
        };
        let Ok(cname) = CString::new(name) else {
            return;
        };
        let info = vk::DebugUtilsObjectNameInfoEXT::default()
            .object_handle(handle)
            .object_name(&cname);
        // SAFETY: handle belongs to this device; naming failure is harmless.
        let _ = unsafe { dd.set_debug_utils_object_name(&info) };
    }

    pub(crate) fn begin_label(&self, cmd: vk::CommandBuffer, name: &str) {
        if let (Some(dd), Ok(c)) = (&self.shared.debug_device, CString::new(name)) {
            let label = vk::DebugUtilsLabelEXT::default().label_name(&c);
            // SAFETY: cmd is recording.
            unsafe { dd.cmd_begin_debug_utils_label(cmd, &label) };
        }
    }
    pub(crate) fn end_label(&self, cmd: vk::CommandBuffer) {
        if let Some(dd) = &self.shared.debug_device {
            // SAFETY: paired with begin_label.
            unsafe { dd.cmd_end_debug_utils_label(cmd) };
        }
    }

    /// Submits recorded command buffers; returns the timeline value that signals completion.
    pub fn submit(&self, cmds: &[vk::CommandBuffer]) -> Result<u64> {
        self.submit_with(cmds, &[], &[])
    }

    /// The timeline value the GPU has finished.
    pub fn completed(&self) -> u64 {
        // SAFETY: valid semaphore.
        unsafe {
            self.shared
                .device
                .get_semaphore_counter_value(self.shared.timeline)
        }
        .unwrap_or(0)
    }

    /// Waits until submission `value` has completed.
    pub fn wait(&self, value: u64) -> Result<()> {
        let sems = [self.shared.timeline];
        let values = [value];
        let info = vk::SemaphoreWaitInfo::default()
            .semaphores(&sems)
            .values(&values);
        // SAFETY: valid semaphore.
        unsafe { self.shared.device.wait_semaphores(&info, u64::MAX) }.map_err(|r| match r {
            vk::Result::ERROR_DEVICE_LOST => Error::DeviceLost {
                pass: format!("submission {value}"),
            },
            result => Error::Vulkan {
                call: "vkWaitSemaphores",
                result,
            },
        })?;
        self.collect_garbage();
        Ok(())
    }

    /// Waits for all submitted work.
    pub fn wait_idle(&self) -> Result<()> {
        self.wait(self.shared.submitted.load(Ordering::SeqCst))
    }

    /// Records, submits and waits for a one-off command buffer (uploads, mip generation).
    pub fn one_shot<F>(&self, name: &str, record: F) -> Result<()>
    where
        F: FnOnce(vk::CommandBuffer) -> Result<()>,
    {
        let pool = lock(&self.shared.one_shot_pool);
        let info = vk::CommandBufferAllocateInfo::default()
            .command_pool(*pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        let dev = &self.shared.device;
        // SAFETY: pool is externally synchronised by its mutex, held until the work is done.
        let cmd =
            unsafe { dev.allocate_command_buffers(&info) }.call("vkAllocateCommandBuffers")?[0];
        self.set_name(cmd, name);
        let result = (|| {
            unsafe {
                dev.begin_command_buffer(
                    cmd,
                    &vk::CommandBufferBeginInfo::default()
                        .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
                )
            }
            .call("vkBeginCommandBuffer")?;
            self.begin_label(cmd, name);
            record(cmd)?;
            self.end_label(cmd);
            unsafe { dev.end_command_buffer(cmd) }.call("vkEndCommandBuffer")?;
            let v = self.submit(&[cmd])?;
            self.wait(v)
        })();
        // On error the buffer may still be pending: wait before freeing.
        if result.is_err() {
            let _ = unsafe { dev.device_wait_idle() };
        }
        unsafe { dev.free_command_buffers(*pool, &[cmd]) };
        result
    }

    /// Queues an object for destruction once all work submitted so far (and the next
    /// submission, which may already be recorded) has completed.
    pub(crate) fn defer(&self, object: Deferred) {
        let after = self.shared.submitted.load(Ordering::SeqCst) + 1;
        lock(&self.shared.deferred).push((after, object));
    }

    /// Waits for the device, then destroys every deferred object, also those dropped after the
    /// last submission (which the next one would otherwise collect): a swapchain's image views
    /// must go before the swapchain. The caller records nothing meanwhile.
    pub(crate) fn collect_all(&self) -> Result<()> {
        self.wait_idle()?;
        let all: Vec<Deferred> = lock(&self.shared.deferred)
            .drain(..)
            .map(|(_, o)| o)
            .collect();
        for o in all {
            self.shared.destroy(o);
        }
        Ok(())
    }

    /// [`Context::submit`] with binary semaphores: the submission waits for each of `waits` at
    /// its stage (a swapchain image's acquisition) and signals `signals` (its presentation)
    /// besides the timeline value it returns.
    pub fn submit_with(
        &self,
        cmds: &[vk::CommandBuffer],
        waits: &[(vk::Semaphore, vk::PipelineStageFlags)],
        signals: &[vk::Semaphore],
    ) -> Result<u64> {
        let queue = lock(&self.shared.queue);
        let value = self.shared.submitted.load(Ordering::SeqCst) + 1;
        // One value per semaphore; binary semaphores' values are ignored.
        let mut sems = vec![self.shared.timeline];
        sems.extend_from_slice(signals);
        let mut values = vec![0u64; sems.len()];
        values[0] = value;
        let wait_sems: Vec<vk::Semaphore> = waits.iter().map(|w| w.0).collect();
        let wait_stages: Vec<vk::PipelineStageFlags> = waits.iter().map(|w| w.1).collect();
        let wait_values = vec![0u64; waits.len()];
        let mut tl = vk::TimelineSemaphoreSubmitInfo::default()
            .signal_semaphore_values(&values)
            .wait_semaphore_values(&wait_values);
        let info = [vk::SubmitInfo::default()
            .command_buffers(cmds)
            .wait_semaphores(&wait_sems)
            .wait_dst_stage_mask(&wait_stages)
            .signal_semaphores(&sems)
            .push_next(&mut tl)];
        // SAFETY: externally synchronised by the queue mutex; the semaphores are live.
        unsafe {
            self.shared
                .device
                .queue_submit(*queue, &info, vk::Fence::null())
        }
        .map_err(|r| match r {
            vk::Result::ERROR_DEVICE_LOST => Error::DeviceLost {
                pass: "submit".into(),
            },
            result => Error::Vulkan {
                call: "vkQueueSubmit",
                result,
            },
        })?;
        self.shared.submitted.store(value, Ordering::SeqCst);
        drop(queue);
        self.collect_garbage();
        Ok(value)
    }

    /// `vkDeviceWaitIdle`: also waits for what the timeline does not cover — the presentation
    /// engine's waits on present semaphores, which must be over before those semaphores (and
    /// the swapchain) are destroyed.
    pub fn device_wait_idle(&self) -> Result<()> {
        let queue = lock(&self.shared.queue);
        // SAFETY: the queue mutex is held, so no other thread uses the queue meanwhile.
        let r = unsafe { self.shared.device.device_wait_idle() };
        drop(queue);
        r.map_err(|result| match result {
            vk::Result::ERROR_DEVICE_LOST => Error::DeviceLost {
                pass: "vkDeviceWaitIdle".into(),
            },
            result => Error::Vulkan {
                call: "vkDeviceWaitIdle",
                result,
            },
        })
    }

    fn collect_garbage(&self) {
        let done = self.completed();
        let ready: Vec<Deferred> = {
            let mut list = lock(&self.shared.deferred);
            let (ready, keep): (Vec<_>, Vec<_>) = list.drain(..).partition(|(v, _)| *v <= done);
            *list = keep;
            ready.into_iter().map(|(_, o)| o).collect()
        };
        for o in ready {
            self.shared.destroy(o);
        }
    }

    /// Writes the pipeline cache to the user's cache directory.
    pub fn save_pipeline_cache(&self) {
        let Some(path) = &self.shared.pipeline_cache_path else {
            return;
        };
        // SAFETY: valid cache.
        let Ok(data) = (unsafe {
            self.shared
                .device
                .get_pipeline_cache_data(self.shared.pipeline_cache)
        }) else {
            return;
        };
        if let Some(dir) = path.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        // Through the atomic writer: a concurrent reader never sees half a file, and a failed
        // write or rename (the path is a directory, the disk is full) leaves no temporary. A
        // cache that cannot be saved only costs the next run its compile time.
        if let Err(e) = crate::files::write_bytes_atomic(path, &data) {
            log::warn!("pipeline cache not saved: {e}");
        }
    }
}

/// The highest single count in `counts` (TYPE_1 when empty).
pub fn highest_sample_count(counts: vk::SampleCountFlags) -> vk::SampleCountFlags {
    let raw = counts.as_raw();
    if raw == 0 {
        vk::SampleCountFlags::TYPE_1
    } else {
        vk::SampleCountFlags::from_raw(1 << (31 - raw.leading_zeros()))
    }
}

impl Shared {
    fn destroy(&self, o: Deferred) {
        let d = &self.device;
        // SAFETY: the GPU has finished with every object handed here.
        unsafe {
            match o {
                Deferred::Buffer(b, a) => self.allocator.free_buffer(d, b, a),
                Deferred::Image(i, a) => self.allocator.free_image(d, i, a),
                Deferred::ImageView(v) => d.destroy_image_view(v, None),
                Deferred::Sampler(s) => d.destroy_sampler(s, None),
                Deferred::Pipeline(p) => d.destroy_pipeline(p, None),
                Deferred::PipelineLayout(l) => d.destroy_pipeline_layout(l, None),
                Deferred::SetLayout(l) => d.destroy_descriptor_set_layout(l, None),
                Deferred::DescriptorPool(p) => d.destroy_descriptor_pool(p, None),
                Deferred::RenderPass(r) => d.destroy_render_pass(r, None),
                Deferred::Framebuffer(f) => d.destroy_framebuffer(f, None),
                Deferred::QueryPool(q) => d.destroy_query_pool(q, None),
            }
        }
    }
}

impl Drop for Shared {
    fn drop(&mut self) {
        // SAFETY: last reference: nothing else can use the device.
        unsafe {
            let _ = self.device.device_wait_idle();
            let all: Vec<Deferred> = lock(&self.deferred).drain(..).map(|(_, o)| o).collect();
            for o in all {
                self.destroy(o);
            }
            self.device
                .destroy_pipeline_cache(self.pipeline_cache, None);
            self.device
                .destroy_command_pool(*lock(&self.one_shot_pool), None);
            self.device.destroy_semaphore(self.timeline, None);
            std::mem::ManuallyDrop::drop(&mut self.allocator);
            self.device.destroy_device(None);
            // Swapchains (owned by `Swapchain`, which holds a Context) are gone by now.
            if let Some(p) = &self.presentation {
                p.surface_fn.destroy_surface(p.surface, None);
            }
            if let Some(di) = &self.debug_instance {
                if self.messenger != vk::DebugUtilsMessengerEXT::null() {
                    di.destroy_debug_utils_messenger(self.messenger, None);
                }
            }
            self.instance.destroy_instance(None);
        }
        // The sink is dropped after the messenger is gone.
        let _ = self.validation.take();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn highest_sample_count_picks_the_top_bit() {
        use vk::SampleCountFlags as C;
        assert_eq!(highest_sample_count(C::TYPE_1 | C::TYPE_4), C::TYPE_4);
        assert_eq!(
            highest_sample_count(C::TYPE_1 | C::TYPE_2 | C::TYPE_8 | C::TYPE_4),
            C::TYPE_8
        );
        assert_eq!(highest_sample_count(C::TYPE_64 | C::TYPE_1), C::TYPE_64);
        assert_eq!(highest_sample_count(C::empty()), C::TYPE_1);
    }

    #[test]
    fn new_features_are_named_and_listed() {
        let f = Features {
            fragment_stores: true,
            geometry_streams: true,
            draw_indirect_first_instance: true,
            ..Features::default()
        };
        assert!(f.has(Feature::DrawIndirectFirstInstance));
        assert_eq!(
            Feature::DrawIndirectFirstInstance.name(),
            "drawIndirectFirstInstance"
        );
        assert!(f.has(Feature::FragmentStores));
        assert!(f.has(Feature::GeometryStreams));
        assert!(!f.has(Feature::TransformFeedback));
        assert_eq!(Feature::FragmentStores.name(), "fragmentStoresAndAtomics");
        assert_eq!(Feature::GeometryStreams.name(), "geometryStreams");
        let all = f.list_all();
        assert_eq!(all.len(), f.list().len() + 3);
        assert!(all.contains(&("drawIndirectFirstInstance", true)));
        assert!(all.contains(&("fragmentStoresAndAtomics", true)));
        assert!(all.contains(&("geometryStreams", true)));
    }
}

#[cfg(test)]
mod cache_tests {
    use super::*;

    fn props() -> vk::PhysicalDeviceProperties {
        vk::PhysicalDeviceProperties {
            vendor_id: 0x10005,
            device_id: 7,
            pipeline_cache_uuid: [3; 16],
            ..Default::default()
        }
    }

    fn header(p: &vk::PhysicalDeviceProperties) -> Vec<u8> {
        let mut h = Vec::new();
        for w in [32u32, 1, p.vendor_id, p.device_id] {
            h.extend_from_slice(&w.to_le_bytes());
        }
        h.extend_from_slice(&p.pipeline_cache_uuid);
        h
    }

    #[test]
    fn the_pipeline_cache_is_bounded_and_checked() {
        let d = std::env::temp_dir().join(format!("ashlar-cache-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = props();
        // A good header with some payload is read back whole.
        let good = d.join("good.bin");
        let mut bytes = header(&p);
        bytes.extend_from_slice(&[9; 100]);
        std::fs::write(&good, &bytes).unwrap();
        assert_eq!(read_pipeline_cache(&good, &p), bytes);
        // Another device's cache, a truncated one, a directory, /dev/zero, a huge sparse file:
        // misses, read at most to the limit (the /dev/zero case used to grow without bound).
        let other = vk::PhysicalDeviceProperties {
            device_id: 8,
            ..props()
        };
        assert!(read_pipeline_cache(&good, &other).is_empty());
        let short = d.join("short.bin");
        std::fs::write(&short, &bytes[..20]).unwrap();
        assert!(read_pipeline_cache(&short, &p).is_empty());
        assert!(read_pipeline_cache(&d, &p).is_empty());
        assert!(read_pipeline_cache(std::path::Path::new("/dev/zero"), &p).is_empty());
        let huge = d.join("huge.bin");
        let f = std::fs::File::create(&huge).unwrap();
        f.set_len(MAX_PIPELINE_CACHE_BYTES + 1).unwrap();
        assert!(read_pipeline_cache(&huge, &p).is_empty());
        assert!(read_pipeline_cache(&d.join("missing.bin"), &p).is_empty());
        let _ = std::fs::remove_dir_all(d);
    }
}
