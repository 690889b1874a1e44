//! Output files are written atomically: a temp file in the same folder, flushed and synced,
//! then renamed over the target, so a crash leaves either the old file or the new one.

use std::path::Path;

use crate::error::{CliError, CliResult};

/// Writes `bytes` to `path` atomically (temp file in the same folder, fsync, rename).
///
/// # Errors
/// A [`CliError`] (exit 2) naming the file when it cannot be written.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult {
    // One implementation serves roadmap files and every other output.
    prm_core::roadmap::io::write_atomic(path, bytes)
        .map_err(|e| CliError::input(format!("cannot write {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn links_are_written_through_and_devices_refused() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.txt");
        std::fs::write(&real, b"old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink("real.txt", &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
        let e = write_atomic(Path::new("/dev/null"), b"x").unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_BAD_INPUT);
        assert!(
            e.message.contains("/dev/null") && e.message.contains("not a regular file"),
            "{}",
            e.message
        );
        assert!(
            std::fs::metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
        let e = write_atomic(dir.path(), b"x").unwrap_err();
        assert!(e.message.contains("not a regular file"), "{}", e.message);
    }

    #[test]
    fn missing_folder_is_input_error() {
        let e = write_atomic(Path::new("/nonexistent-dir-xyz/out.txt"), b"x").unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_BAD_INPUT);
        assert!(e.message.contains("/nonexistent-dir-xyz/out.txt"));
    }
}
