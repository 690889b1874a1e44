//! Output files are written atomically: a temp file in the same folder, flushed and synced,
//! then renamed over the target, so a crash leaves either the old file or the new one.

use std::path::Path;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{CliError, CliResult};

/// Set once standard output is closed (a broken pipe, as with `| head`): what is printed
/// after is dropped, and the command goes on (its files are still written).
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// The first error writing standard output other than a closed pipe (a full disk, say),
/// reported when the command ends.
static STDOUT_ERROR: OnceLock<String> = OnceLock::new();

/// Writes to standard output, never panicking (what `print!` would do on a closed pipe or a
/// full device): a closed pipe silences the rest of the output, any other error is kept for
/// [`stdout_error`].
pub fn write_stdout(bytes: &[u8]) {
    use std::io::Write;
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut so = std::io::stdout().lock();
    if let Err(e) = so.write_all(bytes).and_then(|()| so.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
        } else {
            let _ = STDOUT_ERROR.set(e.to_string());
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
        }
    }
}

/// Writes to standard error, ignoring errors (there is nowhere left to report them).
pub fn write_stderr(bytes: &[u8]) {
    use std::io::Write;
    let mut se = std::io::stderr().lock();
    let _ = se.write_all(bytes).and_then(|()| se.flush());
}

/// The error that stopped standard output, if any (not a closed pipe).
pub fn stdout_error() -> Option<&'static str> {
    STDOUT_ERROR.get().map(String::as_str)
}

/// The input files read so far (scenes), canonical: no output may replace one.
static INPUTS: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Records `path` as an input of the command, which [`write_atomic`], roadmap saving and
/// [`check_output`] then refuse to write over.
pub fn note_input(path: &Path) {
    if let (Ok(p), Ok(mut inputs)) = (std::fs::canonicalize(path), INPUTS.lock()) {
        inputs.push(p);
    }
}

/// An error when writing `path` would replace an input file of the command (`-o
/// scene.toml` given the scene itself).
///
/// # Errors
/// A [`CliError`] (exit 2) naming the file.
pub fn not_an_input(path: &Path) -> CliResult {
    let Ok(target) = std::fs::canonicalize(path) else {
        return Ok(()); // nothing there yet
    };
    let clash = INPUTS.lock().is_ok_and(|inputs| inputs.contains(&target));
    if clash {
        return Err(CliError::input(format!(
            "cannot write {}: it is an input of this command (the scene), which would be replaced; choose another output",
            path.display()
        )));
    }
    Ok(())
}

/// `n` and `word`, plural unless `n` is 1: `1 waypoint`, `3 waypoints`.
pub fn count(n: impl Into<f64>, word: &str) -> String {
    let n = n.into();
    format!("{n} {word}{}", if n == 1.0 { "" } else { "s" })
}

/// Writes `bytes` to `path` atomically (temp file in the same folder, fsync, rename).
///
/// # Errors
/// A [`CliError`] (exit 2) naming the file when it cannot be written.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult {
    not_an_input(path)?;
    // One implementation serves roadmap files and every other output.
    prm_core::roadmap::io::write_atomic(path, bytes)
        .map_err(|e| CliError::input(format!("cannot write {}: {e}", path.display())))
}

/// Checks, before any work, that `path` can be an output: its folder exists and nothing but
/// a regular file (or a link to one) is there already. A command with several outputs checks
/// them all first, so that a bad last one does not leave the first ones written and the run
/// wasted.
///
/// # Errors
/// A [`CliError`] (exit 2) naming `flag` and the path.
pub fn check_output(flag: &str, path: &Path) -> CliResult {
    not_an_input(path)?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(CliError::input(format!(
            "{flag} {}: the folder {} does not exist",
            path.display(),
            dir.display()
        )));
    }
    if path.exists() && !path.is_file() {
        return Err(CliError::input(format!(
            "{flag} {}: it exists and is not a regular file",
            path.display()
        )));
    }
    Ok(())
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
    fn outputs_are_checked_up_front() {
        let dir = tempfile::tempdir().unwrap();
        assert!(check_output("-o", &dir.path().join("new.csv")).is_ok());
        let e = check_output("--picture", &dir.path().join("nodir/x.png")).unwrap_err();
        assert!(e.message.starts_with("--picture ") && e.message.contains("does not exist"));
        let e = check_output("-o", dir.path()).unwrap_err();
        assert!(e.message.contains("not a regular file"), "{}", e.message);
    }

    #[test]
    fn missing_folder_is_input_error() {
        let e = write_atomic(Path::new("/nonexistent-dir-xyz/out.txt"), b"x").unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_BAD_INPUT);
        assert!(e.message.contains("/nonexistent-dir-xyz/out.txt"));
    }
}
