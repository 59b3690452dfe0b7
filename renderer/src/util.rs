//! Small helpers shared by every layer (no Vulkan, no techniques).
use std::sync::{Mutex, MutexGuard};

/// Locks `m`, taking the data of a poisoned mutex as it is: a panic on another thread must not
/// turn every later use (the deferred-destruction list, the queue) into a second panic.
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}
