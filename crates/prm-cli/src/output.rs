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

/// The input files read so far, canonical, each with what it is (`the scene`, `the
/// waypoints file`): no output may replace one.
static INPUTS: std::sync::Mutex<Vec<(std::path::PathBuf, String)>> =
    std::sync::Mutex::new(Vec::new());

/// Records `path` as an input of the command (`what` it is, for the message), which
/// [`write_atomic`], roadmap saving and [`check_output`] then refuse to write over. (A
/// roadmap file is not recorded: `query --save` and `update` write it back on purpose.)
pub fn note_input(path: &Path, what: impl Into<String>) {
    if let (Ok(p), Ok(mut inputs)) = (std::fs::canonicalize(path), INPUTS.lock()) {
        inputs.push((p, what.into()));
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
    let clash = INPUTS.lock().ok().and_then(|inputs| {
        inputs
            .iter()
            .find(|(p, _)| *p == target)
            .map(|(_, what)| what.clone())
    });
    if let Some(what) = clash {
        return Err(CliError::input(format!(
            "cannot write {}: it is an input of this command ({what}), which would be replaced; choose another output",
            path.display()
        )));
    }
    Ok(())
}

/// `n` and `word`, plural unless `n` is 1: `1 waypoint`, `3 waypoints`, `2 queries`.
pub fn count(n: impl Into<f64>, word: &str) -> String {
    let n = n.into();
    if n == 1.0 {
        return format!("{n} {word}");
    }
    // a consonant then y: -ies (query, queries; but key, keys)
    match word.strip_suffix('y') {
        Some(stem) if !stem.ends_with(['a', 'e', 'i', 'o', 'u']) && !stem.is_empty() => {
            format!("{n} {stem}ies")
        }
        _ => format!("{n} {word}s"),
    }
}

/// A path length for the text summaries: 4 decimals, or 5 significant digits below 0.001,
/// which 4 decimals would show as 0.0000 (a scene at the micrometre scale).
pub fn length(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:.4e}")
    } else {
        format!("{x:.4}")
    }
}

/// Where an output named on the command line goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// Standard output: `-`, or a name of it (`/dev/stdout`, `/dev/fd/1`,
    /// `/proc/self/fd/1`), written through the process's own descriptor, so that what the
    /// shell redirected it to (a file, with what was written before and after) is written at
    /// its place and not replaced.
    Stdout,
    /// Standard error: `/dev/stderr`, `/dev/fd/2`, `/proc/self/fd/2`.
    Stderr,
    /// Something that is not a regular file, or is reached through a link in `/dev` or
    /// `/proc` (a terminal, `/dev/null`, a pipe, another open descriptor): opened for writing
    /// and written in place, without a temporary file (appending to a regular file).
    Direct,
    /// A regular file, or none yet: written atomically (temporary file and rename).
    File,
}

/// The descriptor a name of one of this process's open files means: `/dev/stdout` (1),
/// `/dev/stderr` (2), `/dev/stdin` (0), `/dev/fd/N`, `/proc/self/fd/N`, `/proc/thread-self/fd/N`
/// and `/proc/PID/fd/N` of this process.
fn descriptor_of(path: &Path) -> Option<u32> {
    let text = path.to_str()?;
    match text {
        "/dev/stdin" => return Some(0),
        "/dev/stdout" => return Some(1),
        "/dev/stderr" => return Some(2),
        _ => {}
    }
    let pid = format!("/proc/{}/fd/", std::process::id());
    [
        "/dev/fd/",
        "/proc/self/fd/",
        "/proc/thread-self/fd/",
        pid.as_str(),
    ]
    .iter()
    .find_map(|prefix| text.strip_prefix(prefix))
    .filter(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
    .and_then(|n| n.parse().ok())
}

/// Whether `dir` (canonical) is in `/dev` or `/proc`, where a link names an open file or a
/// device rather than a file to replace (`/dev/shm`, a folder for ordinary files, is not).
fn in_system_folder(dir: &Path) -> bool {
    (dir.starts_with("/dev") && !dir.starts_with("/dev/shm")) || dir.starts_with("/proc")
}

/// Where `path` goes (see [`Target`]): `-` and the names of standard output and error are
/// those descriptors; a chain of links is followed, and one that is itself in `/dev` or
/// `/proc` makes the output [`Target::Direct`], as does a character device or a pipe at the
/// end; a regular file (or nothing) elsewhere is a [`Target::File`].
///
/// # Errors
/// Why it cannot be an output, for a message that names the path: something else is there (a
/// folder, a block device, a socket), or a new file would be made in `/dev` (a mistyped
/// device name, or `/dev/null.csv`).
pub fn target_of(path: &Path) -> Result<Target, String> {
    if path.as_os_str() == "-" {
        return Ok(Target::Stdout);
    }
    let mut current = path.to_path_buf();
    let mut through_system = false;
    for _ in 0..40 {
        match descriptor_of(&current) {
            Some(1) => return Ok(Target::Stdout),
            Some(2) => return Ok(Target::Stderr),
            Some(_) => {
                through_system = true;
                break;
            }
            None => {}
        }
        let Ok(meta) = std::fs::symlink_metadata(&current) else {
            break;
        };
        if !meta.file_type().is_symlink() {
            break;
        }
        let folder = folder_of(&current).to_path_buf();
        let folder = std::fs::canonicalize(&folder).unwrap_or(folder);
        through_system |= in_system_folder(&folder);
        let Ok(next) = std::fs::read_link(&current) else {
            break;
        };
        current = if next.is_relative() {
            folder.join(next)
        } else {
            next
        };
    }
    match std::fs::metadata(path) {
        Ok(m) => {
            let t = m.file_type();
            if is_device_or_pipe(&t) || (t.is_file() && through_system) {
                Ok(Target::Direct)
            } else if t.is_file() {
                Ok(Target::File)
            } else if t.is_dir() {
                Err("it is a folder, not a file".to_string())
            } else {
                Err("it exists and is not a regular file (nor a terminal, a pipe or a character device such as /dev/null)".to_string())
            }
        }
        Err(_) => {
            // nothing there: a new file, but not one in /dev (a device's name mistyped, or
            // `/dev/null.csv`, which would otherwise be made there)
            let folder = folder_of(path).to_path_buf();
            let folder = std::fs::canonicalize(&folder).unwrap_or(folder);
            if in_system_folder(&folder) {
                return Err(format!(
                    "nothing is there, and a new file is not made in {}, a folder of devices; name a device (/dev/null, /dev/stdout), - for standard output, or a file elsewhere",
                    folder.display()
                ));
            }
            Ok(Target::File)
        }
    }
}

/// Whether `t` is a character device (a terminal, `/dev/null`) or a pipe, written in place.
#[cfg(unix)]
fn is_device_or_pipe(t: &std::fs::FileType) -> bool {
    use std::os::unix::fs::FileTypeExt;
    t.is_char_device() || t.is_fifo()
}

/// Whether `t` is a character device or a pipe (never, where they cannot be told apart).
#[cfg(not(unix))]
fn is_device_or_pipe(_: &std::fs::FileType) -> bool {
    false
}

/// Writes `bytes` to a [`Target::Direct`] output: opened for writing (appending to a regular
/// file reached through `/dev` or `/proc`, which is not truncated), not created.
fn write_direct(path: &Path, bytes: &[u8]) -> CliResult {
    use std::io::Write;
    let regular = std::fs::metadata(path).is_ok_and(|m| m.is_file());
    std::fs::OpenOptions::new()
        .write(!regular)
        .append(regular)
        .open(path)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.flush()))
        .map_err(|e| {
            CliError::input(format!(
                "cannot write {}: {}",
                path.display(),
                io_reason(&e)
            ))
        })
}

/// Why `path` must not be replaced by a trajectory, a picture or a page: an existing file
/// that is a prm roadmap (its first bytes are the roadmap magic, as [`check_roadmap_output`]
/// requires the other way round) or a `.toml` file (a scene), named as given or as a link
/// resolves. `None` when nothing is there or the file may be replaced.
fn protected(path: &Path) -> Option<String> {
    let is_toml = |p: &Path| {
        p.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    };
    let meta = std::fs::metadata(path).ok().filter(|m| m.is_file())?;
    let resolved = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    if meta.len() > 0 && prm_core::roadmap::io::is_roadmap_file(path).unwrap_or(false) {
        return Some(
            "it is a prm roadmap (its first bytes are the roadmap magic), so it is not replaced; choose another file".to_string(),
        );
    }
    if is_toml(path) || is_toml(&resolved) {
        return Some(
            "it is a .toml file (a scene, say), so it is not replaced; choose another file"
                .to_string(),
        );
    }
    None
}

/// Writes `bytes` to `path` atomically (temp file in the same folder, fsync, rename). An
/// existing prm roadmap or `.toml` file is not replaced (see [`check_output`]). `-` and the
/// names of standard output and error write there, and a terminal, a device such as
/// `/dev/null`, a pipe or an open file named through `/dev` or `/proc` is written in place
/// (see [`target_of`]).
///
/// # Errors
/// A [`CliError`] (exit 2) naming the file when it cannot be written.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult {
    let target = target_of(path)
        .map_err(|why| CliError::input(format!("cannot write {}: {why}", path.display())))?;
    match target {
        Target::Stdout => {
            write_stdout(bytes);
            return Ok(());
        }
        Target::Stderr => {
            write_stderr(bytes);
            return Ok(());
        }
        Target::Direct => return write_direct(path, bytes),
        Target::File => {}
    }
    not_an_input(path)?;
    if let Some(why) = protected(path) {
        return Err(CliError::input(format!(
            "cannot write {}: {why}",
            path.display()
        )));
    }
    // One implementation serves roadmap files and every other output.
    prm_core::roadmap::io::write_atomic(path, bytes)
        .map_err(|e| CliError::input(format!("cannot write {}: {e}", path.display())))
}

/// Checks, before any work, that `path` can be an output: its folder exists and nothing but
/// a regular file (or a link to one) is there already, and that file is neither a prm
/// roadmap nor a `.toml` file (a scene), which a trajectory, a picture or a page never
/// replaces. A command with several outputs checks them all first, so that a bad last one
/// does not leave the first ones written and the run wasted.
///
/// # Errors
/// A [`CliError`] (exit 2) naming `flag` and the path.
pub fn check_output(flag: &str, path: &Path) -> CliResult {
    match target_of(path) {
        Ok(Target::File) => {}
        // standard output or error, a device, a pipe: nothing to replace, and no folder to
        // make a file in (a pipe is not opened here: that would wait for its reader)
        Ok(_) => return Ok(()),
        Err(why) => {
            return Err(CliError::input(format!("{flag} {}: {why}", path.display())));
        }
    }
    if let Some(why) = protected(path) {
        return Err(CliError::input(format!("{flag} {}: {why}", path.display())));
    }
    check_writable(flag, path)
}

/// [`check_output`] without refusing a roadmap or a `.toml` file there (a roadmap output
/// checks what it replaces itself).
fn check_writable(flag: &str, path: &Path) -> CliResult {
    not_an_input(path)?;
    // (`sub/` names a folder: its parent is the folder above, which exists, and the write
    // failed after the work with "Not a directory")
    if path
        .as_os_str()
        .to_string_lossy()
        .ends_with(std::path::MAIN_SEPARATOR)
    {
        return Err(CliError::input(format!(
            "{flag} {}: it names a folder (it ends with {}), not a file",
            path.display(),
            std::path::MAIN_SEPARATOR
        )));
    }
    let dir = folder_of(path);
    if !dir.is_dir() {
        let what = if dir.exists() {
            "is not a folder"
        } else {
            "does not exist"
        };
        return Err(CliError::input(format!(
            "{flag} {}: the folder {} {what}",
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
    // (the atomic write refuses it too, but after the work)
    if let Err(e) = std::fs::OpenOptions::new().write(true).open(path)
        && e.kind() == std::io::ErrorKind::PermissionDenied
    {
        return Err(CliError::input(format!(
            "{flag} {}: it is write-protected (this user may not write it), so it is not replaced",
            path.display()
        )));
    }
    // a file can be made in the folder (as the atomic write will, next to the output): a
    // folder without write permission, or one like /proc, is found before the work
    let probe = dir.join(format!(".prm-check-{}", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
        }
        // (a left-over probe of a process with the same id: the folder is writable)
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(e) => {
            return Err(CliError::input(format!(
                "{flag} {}: no file can be made in the folder {} ({})",
                path.display(),
                dir.display(),
                crate::output::io_reason(&e)
            )));
        }
    }
    Ok(())
}

/// [`check_output`] for a roadmap output (`prm build -o`, `--extend ... -o`, `prm update
/// -o`): also refuses to replace an existing file that is not a prm roadmap (a scene given as
/// the output by mistake), reading only its first bytes, before any work.
///
/// # Errors
/// A [`CliError`] (exit 2) naming `flag` and the path.
pub fn check_roadmap_output(flag: &str, path: &Path) -> CliResult {
    check_writable(flag, path)?;
    prm_core::roadmap::io::check_roadmap_target(path)
        .map_err(|e| CliError::input(format!("{flag} {}: {e}", path.display())))
}

/// An I/O error's cause in words, without the `(os error N)` suffix.
pub fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
        std::io::ErrorKind::ReadOnlyFilesystem => "read-only file system".to_string(),
        _ => {
            let text = e.to_string();
            match text.find(" (os error") {
                Some(i) => text[..i].to_lowercase(),
                None => text,
            }
        }
    }
}

/// The folder `path` is written in (`.` for a bare file name).
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// [`check_output`] for each output a command was given (`(flag, file)`, `None` when not
/// asked for), and that no two of them name the same file (one would replace the other).
///
/// # Errors
/// A [`CliError`] (exit 2) naming the flag (or the two flags) and the path.
pub fn check_outputs(outputs: &[(&str, Option<&Path>)]) -> CliResult {
    let mut seen: Vec<(&str, std::path::PathBuf)> = Vec::new();
    for &(flag, file) in outputs {
        let Some(path) = file else { continue };
        check_output(flag, path)?;
        // the same file whether or not it exists yet: the folder canonical, then the name;
        // standard output (or error) under any of its names
        let dir = folder_of(path);
        let stream = match target_of(path) {
            Ok(Target::Stdout) => Some("/dev/stdout"),
            Ok(Target::Stderr) => Some("/dev/stderr"),
            _ => None,
        };
        let key = stream.map(std::path::PathBuf::from).unwrap_or_else(|| {
            std::fs::canonicalize(path).unwrap_or_else(|_| {
                let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
                dir.join(path.file_name().unwrap_or_default())
            })
        });
        if let Some((other, _)) = seen.iter().find(|(_, k)| *k == key) {
            return Err(CliError::input(format!(
                "{other} and {flag} both name {}: one would replace the other; give each output its own file",
                path.display()
            )));
        }
        seen.push((flag, key));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_keep_their_digits_when_small() {
        assert_eq!(length(12.09514), "12.0951");
        assert_eq!(length(0.0), "0.0000");
        assert_eq!(length(0.001), "0.0010");
        assert_eq!(length(2.31234e-6), "2.3123e-6");
    }

    #[test]
    fn counts_are_plural_unless_one() {
        assert_eq!(count(1u32, "obstacle"), "1 obstacle");
        assert_eq!(count(0u32, "obstacle"), "0 obstacles");
        assert_eq!(count(2u32, "query"), "2 queries");
        assert_eq!(count(1u32, "query"), "1 query");
        assert_eq!(count(3u32, "key"), "3 keys");
    }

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
    fn links_are_written_through_and_devices_written_in_place() {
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
        // a device is written in place (it was refused as not a regular file), also
        // through a link
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
        let null = dir.path().join("null.csv");
        std::os::unix::fs::symlink("/dev/null", &null).unwrap();
        assert_eq!(target_of(&null), Ok(Target::Direct));
        write_atomic(&null, b"x").unwrap();
        assert!(check_output("-o", &null).is_ok());
        let e = write_atomic(dir.path(), b"x").unwrap_err();
        assert!(
            e.message.ends_with(": it is a folder, not a file"),
            "{}",
            e.message
        );
    }

    #[cfg(unix)]
    #[test]
    fn standard_streams_devices_and_files_are_told_apart() {
        let dir = tempfile::tempdir().unwrap();
        for (name, target) in [
            ("-", Target::Stdout),
            ("/dev/stdout", Target::Stdout),
            ("/dev/fd/1", Target::Stdout),
            ("/proc/self/fd/1", Target::Stdout),
            ("/dev/stderr", Target::Stderr),
            ("/dev/fd/2", Target::Stderr),
            ("/dev/null", Target::Direct),
        ] {
            assert_eq!(target_of(Path::new(name)), Ok(target), "{name}");
        }
        let mine = format!("/proc/{}/fd/2", std::process::id());
        assert_eq!(target_of(Path::new(&mine)), Ok(Target::Stderr));
        // a link to standard output is standard output, wherever it is
        let out = dir.path().join("out.csv");
        std::os::unix::fs::symlink("/dev/stdout", &out).unwrap();
        assert_eq!(target_of(&out), Ok(Target::Stdout));
        // another open descriptor (a link in /proc), here of a regular file: written in
        // place, appended to, not replaced
        let file = dir.path().join("f.csv");
        std::fs::write(&file, b"before\n").unwrap();
        assert_eq!(target_of(&file), Ok(Target::File));
        assert_eq!(target_of(&dir.path().join("new.csv")), Ok(Target::File));
        let held = std::fs::OpenOptions::new()
            .append(true)
            .open(&file)
            .unwrap();
        let fd = format!("/proc/self/fd/{}", std::os::fd::AsRawFd::as_raw_fd(&held));
        assert_eq!(target_of(Path::new(&fd)), Ok(Target::Direct));
        write_atomic(Path::new(&fd), b"after\n").unwrap();
        drop(held);
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "before\nafter\n");
        // nothing there in /dev: no file is made (a mistyped device, /dev/null.csv)
        for name in ["/dev/null.csv", "/dev/prm-no-such-device"] {
            let e = target_of(Path::new(name)).unwrap_err();
            assert!(e.contains("a new file is not made in /dev"), "{e}");
            let e = check_output("--trajectory", Path::new(name)).unwrap_err();
            assert!(
                e.message.starts_with(&format!("--trajectory {name}: ")),
                "{}",
                e.message
            );
            assert!(write_atomic(Path::new(name), b"x").is_err());
            assert!(!Path::new(name).exists());
        }
        // two names of standard output are one output
        let e = check_outputs(&[("-o", Some(Path::new("-"))), ("--plot", Some(&out))]).unwrap_err();
        assert!(
            e.message.starts_with("-o and --plot both name"),
            "{}",
            e.message
        );
    }

    #[test]
    fn outputs_are_checked_up_front() {
        let dir = tempfile::tempdir().unwrap();
        assert!(check_output("-o", &dir.path().join("new.csv")).is_ok());
        let e = check_output("--picture", &dir.path().join("nodir/x.png")).unwrap_err();
        assert!(e.message.starts_with("--picture ") && e.message.contains("does not exist"));
        let e = check_output("-o", dir.path()).unwrap_err();
        assert_eq!(
            e.message,
            format!("-o {}: it is a folder, not a file", dir.path().display())
        );
        // a name ending with a separator is a folder's (it failed after the work before)
        let sub = format!(
            "{}{}sub{}",
            dir.path().display(),
            std::path::MAIN_SEPARATOR,
            std::path::MAIN_SEPARATOR
        );
        let e = check_output("-o", Path::new(&sub)).unwrap_err();
        assert!(e.message.contains("it names a folder"), "{}", e.message);
    }

    #[test]
    fn two_outputs_cannot_share_a_file() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("t.csv");
        let b = dir.path().join(".").join("t.csv");
        let c = dir.path().join("p.svg");
        assert!(check_outputs(&[("-o", Some(&a)), ("--plot", Some(&c)), ("--html", None)]).is_ok());
        let e = check_outputs(&[("--trajectory", Some(&a)), ("--html", Some(&b))]).unwrap_err();
        assert!(
            e.message.starts_with("--trajectory and --html both name "),
            "{}",
            e.message
        );
        std::fs::write(&a, "x").unwrap();
        assert!(check_outputs(&[("-o", Some(&a)), ("--plot", Some(&b))]).is_err());
    }

    #[test]
    fn inputs_are_named_when_refused() {
        let dir = tempfile::tempdir().unwrap();
        let w = dir.path().join("wp.csv");
        std::fs::write(&w, "0,0\n1,1\n").unwrap();
        note_input(&w, "the waypoints file");
        let e = check_output("-o", &w).unwrap_err();
        assert!(e.message.contains("(the waypoints file)"), "{}", e.message);
        assert!(write_atomic(&w, b"x").is_err());
        assert_eq!(std::fs::read_to_string(&w).unwrap(), "0,0\n1,1\n");
    }

    #[test]
    fn missing_folder_is_input_error() {
        let e = write_atomic(Path::new("/nonexistent-dir-xyz/out.txt"), b"x").unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_BAD_INPUT);
        assert!(e.message.contains("/nonexistent-dir-xyz/out.txt"));
    }
}
