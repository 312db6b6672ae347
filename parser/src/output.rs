//! Output files written whole or not at all.
//!
//! Every tool of the workspace that writes a result file (plans, generated
//! missions, campaign tables, figures) goes through [`write_atomically`]: the
//! bytes go to a temporary file beside the destination, which is then renamed
//! over it, so a reader, a crash or a signal sees the old file or the new one,
//! never half of one.
//!
//! A rename replaces whatever the destination path names. That is right for a
//! regular file and wrong for anything else: renamed over `/dev/null` by a
//! process running as root, it leaves a regular file in its place, and every
//! later program that writes to `/dev/null` fills that file (one such file once
//! broke the project's CI, whose compiler probes read `/dev/null` as input).
//! So a destination that exists and is not a regular file (a character or block
//! device, a FIFO, a socket) is written in place, and a symbolic link is
//! followed, so the link stays and the file it names is replaced.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes `bytes` to `path`: through a temporary file renamed into place when
/// `path` is (or will be) a regular file, in place when it names a device, a
/// FIFO or a socket. No fsync: it guards only against power loss, and on a
/// busy disk one can stall a planner for seconds per improved plan.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let target = match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() => return write_in_place(path, bytes),
        Ok(_) => resolve_links(path),
        Err(_) => path.to_path_buf(),
    };
    let tmp = temporary_beside(&target);
    let written = std::fs::File::create(&tmp).and_then(|mut file| file.write_all(bytes));
    let renamed = written.and_then(|()| std::fs::rename(&tmp, &target));
    if renamed.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    renamed
}

fn write_in_place(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut file = std::fs::OpenOptions::new().write(true).open(path)?;
    file.write_all(bytes)?;
    file.flush()
}

/// The regular file a path finally names (the path itself when it is no link).
fn resolve_links(path: &Path) -> PathBuf {
    match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => {
            std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
        }
        _ => path.to_path_buf(),
    }
}

/// `.NAME.tmp.PID.N` in the destination's folder: unique per process and call,
/// so two threads writing the same destination never share a temporary file.
fn temporary_beside(target: &Path) -> PathBuf {
    static CALLS: AtomicU64 = AtomicU64::new(0);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let call = CALLS.fetch_add(1, Ordering::Relaxed);
    let file = format!(".{name}.tmp.{}.{call}", std::process::id());
    match target.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) => dir.join(file),
        None => PathBuf::from(file),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_new_file_is_written_and_no_temporary_file_stays() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("plan.txt");
        write_atomically(&path, b"0.000: (a) [1.000]\n").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"0.000: (a) [1.000]\n");
        write_atomically(&path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        assert_eq!(entries(dir.path()), ["plan.txt"]);
    }

    #[test]
    fn a_symbolic_link_is_kept_and_the_file_it_names_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.txt");
        let link = dir.path().join("link.txt");
        std::fs::write(&real, "old").unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_atomically(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
        assert_eq!(entries(dir.path()), ["link.txt", "real.txt"]);
    }

    #[test]
    fn a_fifo_is_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("mkfifo is not available here; the FIFO case is not checked");
            return;
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        write_atomically(&fifo, b"through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(kind.is_fifo(), "the FIFO was replaced by a {kind:?}");
        assert_eq!(entries(dir.path()), ["pipe"]);
    }

    #[test]
    fn a_missing_folder_is_an_error_and_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("absent").join("plan.txt");
        assert!(write_atomically(&path, b"x").is_err());
        assert_eq!(entries(dir.path()), Vec::<String>::new());
    }
}
