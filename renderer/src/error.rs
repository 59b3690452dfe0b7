//! Typed errors of the renderer. Every Vulkan call that can fail is mapped to [`Error::Vulkan`]
//! with the call's name, so a failure reads like "vkCreateImage failed: ERROR_OUT_OF_DEVICE_MEMORY".
use ash::vk;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("the Vulkan loader could not be loaded ({0}); install it with: apt-get install libvulkan1 mesa-vulkan-drivers")]
    Loader(String),
    #[error("no Vulkan device found; install a driver, e.g. apt-get install mesa-vulkan-drivers (lavapipe)")]
    NoDevice,
    #[error("no Vulkan device matches '{selector}'; available: {available}")]
    DeviceNotFound { selector: String, available: String },
    #[error("the Khronos validation layer is not installed; install it with: apt-get install vulkan-validationlayers")]
    NoValidationLayer,
    #[error("{call} failed: {result:?}")]
    Vulkan {
        call: &'static str,
        result: vk::Result,
    },
    #[error("device lost during pass '{pass}'")]
    DeviceLost { pass: String },
    #[error("memory allocation failed: {0}")]
    Allocation(String),
    #[error("shader {0}")]
    Shader(String),
    #[error("shader reflection of {shader}: {message}")]
    Reflection { shader: String, message: String },
    #[error("pipeline: {0}")]
    Pipeline(String),
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("image {path}: {message}")]
    Image { path: PathBuf, message: String },
    #[error(transparent)]
    Mesh(#[from] crate::mesh::MeshError),
    /// A curve, surface, subdivision, skeleton or animation the CPU modules rejected.
    #[error("{0}")]
    Model(String),
    #[error("unknown technique '{name}'{hint}")]
    UnknownTechnique { name: String, hint: String },
    #[error("{0}")]
    Parameter(String),
    #[error("bad size {0}")]
    Size(String),
    /// `note`: what the run did about it (e.g. which files it removed), on the first line.
    #[error("{count} validation message(s){note}:\n{messages}")]
    Validation {
        count: usize,
        note: String,
        messages: String,
    },
    #[error("{0}")]
    Unsupported(String),
    /// A run stopped by SIGINT/SIGTERM after finishing the frames in flight.
    #[error("{message}")]
    Interrupted { signal: i32, message: String },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Maps an `ash` result to [`Error::Vulkan`] naming the call.
pub(crate) trait VkCall<T> {
    fn call(self, name: &'static str) -> Result<T>;
}

impl<T> VkCall<T> for std::result::Result<T, vk::Result> {
    fn call(self, name: &'static str) -> Result<T> {
        self.map_err(|result| Error::Vulkan { call: name, result })
    }
}

impl<T> VkCall<T> for std::result::Result<T, (Vec<vk::Pipeline>, vk::Result)> {
    fn call(self, name: &'static str) -> Result<T> {
        self.map_err(|(_, result)| Error::Vulkan { call: name, result })
    }
}

impl Error {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
