//! The one writer every file ashlar writes goes through (images, EXR, reports, JSON, the
//! contact sheet, the pipeline cache): a uniquely named temporary in the target's directory,
//! written and flushed (the flush error counts: a full disk is an error, not a truncated file),
//! synced, then renamed over the target. Two runs writing one path never share a temporary, so
//! the last complete file wins and nothing is spliced; on any error — or if the caller panics —
//! the temporary is removed.
use crate::error::{Error, Result};
use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes `path` atomically with `write`, which gets a buffered writer on the temporary.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&mut std::fs::File>) -> Result<()>,
) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".part");
    // The mode an ordinary create would give (0666 less the umask), not a temporary's 0600.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(|e| Error::io(dir, e))?;
    {
        let mut w = BufWriter::with_capacity(1 << 20, tmp.as_file_mut());
        write(&mut w)?;
        w.flush().map_err(|e| Error::io(path, e))?;
    }
    tmp.as_file().sync_all().map_err(|e| Error::io(path, e))?;
    // On failure the returned temporary is dropped, which removes it.
    tmp.persist(path).map_err(|e| Error::io(path, e.error))?;
    Ok(())
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic(path, |w| w.write_all(bytes).map_err(|e| Error::io(path, e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("ashlar-files-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".part") || n.contains(".tmp"))
            .collect()
    }

    #[test]
    fn concurrent_writers_never_splice() {
        let d = scratch("concurrent");
        let path = d.join("out.bin");
        // Contents of different lengths: a splice or a short file is detectable.
        let contents: Vec<Vec<u8>> = (0..6u8)
            .map(|k| vec![k; 100_000 + 37_000 * k as usize])
            .collect();
        std::thread::scope(|s| {
            for c in &contents {
                let path = &path;
                s.spawn(move || {
                    for _ in 0..20 {
                        write_bytes_atomic(path, c).unwrap();
                    }
                });
            }
        });
        let got = std::fs::read(&path).unwrap();
        assert!(
            contents.contains(&got),
            "a spliced file of {} bytes",
            got.len()
        );
        assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
        let _ = std::fs::remove_dir_all(d);
    }

    #[cfg(unix)]
    #[test]
    fn files_get_the_usual_mode() {
        use std::os::unix::fs::PermissionsExt;
        let d = scratch("mode");
        let path = d.join("m.txt");
        write_bytes_atomic(&path, b"x").unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        // Readable by others under any usual umask (022, 002), never the temporary's 0600.
        assert!(mode & 0o044 == 0o044, "mode {mode:o}");
        let _ = std::fs::remove_dir_all(d);
    }

    #[test]
    fn a_failed_write_or_rename_leaves_nothing() {
        let d = scratch("fail");
        // The target is a directory: the rename fails, the temporary goes.
        let target = d.join("a-directory");
        std::fs::create_dir(&target).unwrap();
        assert!(write_bytes_atomic(&target, b"x").is_err());
        // The writer fails half-way: nothing appears.
        let path = d.join("half.png");
        let e = write_atomic(&path, |w| {
            w.write_all(&[1; 4096]).unwrap();
            Err(Error::Parameter("injected".into()))
        });
        assert!(e.is_err());
        assert!(!path.exists());
        assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
        let _ = std::fs::remove_dir_all(d);
    }
}
