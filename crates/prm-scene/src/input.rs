//! Reading input files as text, with the checks the scene loader makes: what is not a
//! regular file (a folder, a pipe, a device) is refused before anything is read from it, and
//! a file that is not UTF-8 text is refused naming the line and column of its first byte
//! that is not. [`Scene::from_path`](crate::Scene::from_path) reads scene files with these
//! functions; the `prm` command line reads its other text inputs (queries, waypoints, poses,
//! paths) with them too, so that every input file is refused in the same words.
//!
//! ```
//! use prm_scene::input::read_text_file;
//! let e = read_text_file("../../scenes".as_ref(), "a scene file").unwrap_err();
//! assert_eq!(e.to_string(), "it is a folder, not a scene file");
//! let text = read_text_file("../../scenes/recorded.csv".as_ref(), "a waypoints file").unwrap();
//! assert!(text.starts_with("q1,q2"));
//! ```

use std::io;
use std::path::Path;

/// Refuses `path` as an input file when it is a folder (`it is a folder, not WHAT`, where
/// `what` names the file expected, e.g. `a scene file`) or exists but is not a regular file
/// (a pipe or a device, which would block or never end). A missing file passes: reading it
/// says so.
///
/// # Errors
/// An [`io::Error`] of kind [`io::ErrorKind::Other`] whose message is the reason.
pub fn check_input_file(path: &Path, what: &str) -> io::Result<()> {
    if path.is_dir() {
        return Err(io::Error::other(format!("it is a folder, not {what}")));
    }
    if path.exists() && !path.is_file() {
        return Err(io::Error::other("it is not a regular file"));
    }
    Ok(())
}

/// Reads `path` as UTF-8 text after [`check_input_file`] (`what` names the file expected).
///
/// # Errors
/// The error of [`check_input_file`], of the read itself (a missing file, no permission), or
/// `it is not UTF-8 text (line L, column C holds a byte that is not)`.
pub fn read_text_file(path: &Path, what: &str) -> io::Result<String> {
    check_input_file(path, what)?;
    let bytes = std::fs::read(path)?;
    String::from_utf8(bytes).map_err(|e| {
        // where the text stops being UTF-8, as a line and column
        let good = e.utf8_error().valid_up_to();
        let before = String::from_utf8_lossy(&e.as_bytes()[..good]);
        let (line, column) = crate::format::line_column(&before, before.len());
        io::Error::other(format!(
            "it is not UTF-8 text (line {line}, column {column} holds a byte that is not)"
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_folders_and_bytes_that_are_not_text() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let e = read_text_file(&root, "a queries file").unwrap_err();
        assert_eq!(e.to_string(), "it is a folder, not a queries file");
        let dir = std::env::temp_dir().join(format!("prm-scene-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bin = dir.join("x.csv");
        std::fs::write(&bin, b"1,2\n3,\xff\n").unwrap();
        let e = read_text_file(&bin, "a waypoints file").unwrap_err();
        assert_eq!(
            e.to_string(),
            "it is not UTF-8 text (line 2, column 3 holds a byte that is not)"
        );
        std::fs::write(&bin, "1,2\n").unwrap();
        assert_eq!(read_text_file(&bin, "a waypoints file").unwrap(), "1,2\n");
        std::fs::remove_dir_all(&dir).unwrap();
        let e = read_text_file(&root.join("missing.csv"), "a file").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
    }
}
