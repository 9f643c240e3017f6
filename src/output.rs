//! Output files are written whole or not at all: to a temporary file in the same folder,
//! renamed over the target when complete, so that a killed run or a full disk never leaves
//! a truncated file under the name a user's script reads.

use std::path::{Path, PathBuf};

/// The temporary name beside `path`: `.NAME.partial-PID.EXT`, keeping the extension (the
/// plot backends choose the format by it).
pub fn partial_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("output");
    let name = match path.extension().and_then(|e| e.to_str()) {
        Some(ext) => format!(".{stem}.partial-{}.{ext}", std::process::id()),
        None => format!(".{stem}.partial-{}", std::process::id()),
    };
    path.with_file_name(name)
}

/// Write `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: impl AsRef<Path>, bytes: impl AsRef<[u8]>) -> std::io::Result<()> {
    produce_atomic(
        path.as_ref(),
        |tmp| std::fs::write(tmp, bytes.as_ref()),
        |e| e,
    )
}

/// Let `make` write the temporary file, then rename it to `path` (a failed rename becomes
/// `io_error(e)`); on any failure the temporary file is removed and `path` is left as it
/// was.
pub fn produce_atomic<E>(
    path: &Path,
    make: impl FnOnce(&Path) -> Result<(), E>,
    io_error: impl FnOnce(std::io::Error) -> E,
) -> Result<(), E> {
    let tmp = partial_path(path);
    let done = make(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(io_error));
    if done.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    done
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_files_and_leaves_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        write_atomic(&p, b"x,y\n1,2\n").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "x,y\n1,2\n");
        // A failing producer leaves the old file and no temporary one.
        let r: Result<(), std::io::Error> = produce_atomic(
            &p,
            |tmp| {
                std::fs::write(tmp, b"half")?;
                Err(std::io::Error::other("disk full"))
            },
            |e| e,
        );
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "x,y\n1,2\n");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        assert!(partial_path(&p).to_string_lossy().ends_with(".csv"));
    }
}
