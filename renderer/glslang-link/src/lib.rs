//! Empty on purpose: this crate exists for its build script, which links glslang and SPIRV-Tools.
