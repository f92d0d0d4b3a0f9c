//! Reading the files a person or a strategy's author hands the host (components, AgentSpeak
//! sources, scenarios, replays, tournament results): regular files only, their size checked on
//! the open handle and read with a cap. A FIFO, a device, a directory or a symlink to one is
//! refused at once, instead of hanging the host (a FIFO blocks its reader until a writer comes)
//! or reading until memory runs out (`/dev/zero` says it is 0 bytes long).

use std::fs::{File, OpenOptions};
use std::io::Read;
use std::path::Path;

/// The most a text input (a scenario, a replay, a results file, a source) may hold: far above
/// any real one (a replay of a noisy 90 s match is about 20 MB).
pub const TEXT_LIMIT: u64 = 256 << 20;

/// Why a file was not read.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// Opening or reading it failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// It is not a regular file; what it is.
    #[error("it is {0}, not a regular file")]
    NotRegular(&'static str),
    /// It holds more than the limit.
    #[error("it holds {bytes} bytes, over the limit of {limit}")]
    TooLarge {
        /// What it holds (at least; reading stops past the limit).
        bytes: u64,
        /// The limit.
        limit: u64,
    },
    /// It is not UTF-8 text.
    #[error("it is not UTF-8 text")]
    NotText,
}

/// The bytes of the regular file at `path`, at most `limit` of them.
pub fn read_capped(path: &Path, limit: u64) -> Result<Vec<u8>, FileError> {
    let file = open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(FileError::NotRegular(kind(&meta.file_type())));
    }
    if meta.len() > limit {
        return Err(FileError::TooLarge { bytes: meta.len(), limit });
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // The file may grow while it is read: one byte past the limit says so.
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(FileError::TooLarge { bytes: bytes.len() as u64, limit });
    }
    Ok(bytes)
}

/// The text of the regular file at `path`, at most [`TEXT_LIMIT`] bytes of UTF-8.
pub fn read_text(path: &Path) -> Result<String, FileError> {
    String::from_utf8(read_capped(path, TEXT_LIMIT)?).map_err(|_| FileError::NotText)
}

/// Opens `path` for reading without waiting: a FIFO opens at once (and is then refused).
fn open(path: &Path) -> std::io::Result<File> {
    let mut options = OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    options.open(path)
}

/// What a file that is not a regular one is, in words.
fn kind(file_type: &std::fs::FileType) -> &'static str {
    if file_type.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_char_device() {
            return "a character device";
        }
        if file_type.is_block_device() {
            return "a block device";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    "not a file"
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("profeta-files-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_regular_file_is_read_within_its_limit() {
        let dir = scratch("regular");
        let path = dir.join("a.json");
        std::fs::write(&path, "{}").unwrap();
        assert_eq!(read_text(&path).unwrap(), "{}");
        let err = read_capped(&path, 1).unwrap_err().to_string();
        assert_eq!(err, "it holds 2 bytes, over the limit of 1");
        std::fs::write(&path, [0xff, 0xfe]).unwrap();
        assert_eq!(read_text(&path).unwrap_err().to_string(), "it is not UTF-8 text");
    }

    #[test]
    fn a_directory_is_refused() {
        let dir = scratch("dir");
        let err = read_text(&dir).unwrap_err().to_string();
        assert_eq!(err, "it is a directory, not a regular file");
    }

    #[cfg(unix)]
    #[test]
    fn devices_fifos_and_symlinks_to_them_are_refused_at_once() {
        let dir = scratch("special");
        let err = read_capped(Path::new("/dev/zero"), 1 << 20).unwrap_err().to_string();
        assert_eq!(err, "it is a character device, not a regular file");
        let link = dir.join("zero.wasm");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let err = read_capped(&link, 1 << 20).unwrap_err().to_string();
        assert_eq!(err, "it is a character device, not a regular file");
        // No writer ever opens it: a blocking open would wait forever.
        let fifo = dir.join("x.wasm");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
        assert!(made.success(), "mkfifo {}", fifo.display());
        let err = read_capped(&fifo, 1 << 20).unwrap_err().to_string();
        assert_eq!(err, "it is a FIFO, not a regular file");
    }
}
