//! The one reader of every file the product reads (spec files, variant bases, matrix manifests
//! and Matrix Market files, scatter files, propensity shards), and the record of what it read.
//!
//! A path is refused before it is opened unless it is a regular file (a FIFO would block the
//! open for ever, a device such as /dev/zero never ends, a directory has no text) no larger than
//! the caller's limit, and the read never goes past that limit should the file grow meanwhile.
//! Every file read is recorded by canonical path and (device, inode): [`files_read`] is the
//! process's input set, which a writer consults so that no output replaces an input, whatever
//! symlink or hard link leads to it.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The identity of a file: its canonical path and, on Unix, its (device, inode), which a hard
/// link shares.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileId {
    /// The path with every symlink and `..` resolved.
    pub canonical: PathBuf,
    /// (device, inode) on Unix; `None` elsewhere, where the canonical path alone identifies it.
    pub inode: Option<(u64, u64)>,
}

impl FileId {
    /// The identity of the file at `path` (following symlinks).
    pub fn of(path: &Path) -> std::io::Result<FileId> {
        let meta = std::fs::metadata(path)?;
        Ok(FileId {
            canonical: std::fs::canonicalize(path)?,
            inode: inode(&meta),
        })
    }

    /// Whether both name the same file: the same canonical path or the same (device, inode).
    pub fn same_file(&self, other: &FileId) -> bool {
        self.canonical == other.canonical || (self.inode.is_some() && self.inode == other.inode)
    }
}

/// (device, inode) of a file's metadata.
#[cfg(unix)]
fn inode(meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    Some((meta.dev(), meta.ino()))
}

/// (device, inode) of a file's metadata: none off Unix.
#[cfg(not(unix))]
fn inode(_meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    None
}

/// Every file this process has read through [`read_text`], in reading order, once each.
static READ: Mutex<Vec<FileId>> = Mutex::new(Vec::new());

/// The input set: every file read so far by this process, each once.
pub fn files_read() -> Vec<FileId> {
    READ.lock().map(|r| r.clone()).unwrap_or_default()
}

/// Adds a file to the input set.
fn record(id: FileId) {
    if let Ok(mut read) = READ.lock() {
        if !read.contains(&id) {
            read.push(id);
        }
    }
}

/// Why a file could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// The operating system refused (no such file, no permission, an I/O error).
    Io(std::io::Error),
    /// A directory, a device, a FIFO or a socket.
    NotRegular,
    /// Larger than the limit (`size` is what was found: the file's length, or what was read).
    TooLarge {
        /// Bytes found.
        size: u64,
        /// The caller's limit.
        limit: u64,
    },
    /// Not UTF-8 text; `at` is the offset of the first bad byte.
    NotUtf8 {
        /// Byte offset of the first invalid sequence.
        at: usize,
    },
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "{e}"),
            ReadError::NotRegular => f.write_str("not a regular file"),
            ReadError::TooLarge { size, limit } => {
                write!(f, "{size} bytes, more than the limit of {limit} bytes")
            }
            ReadError::NotUtf8 { at } => write!(f, "not UTF-8 text (byte {at})"),
        }
    }
}

impl std::error::Error for ReadError {}

/// Reads the regular file at `path`, at most `limit` bytes, as UTF-8 text, and records it in
/// the input set ([`files_read`]).
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    String::from_utf8(read_bytes(path, limit)?).map_err(|e| ReadError::NotUtf8 {
        at: e.utf8_error().valid_up_to(),
    })
}

/// Reads the regular file at `path`, at most `limit` bytes, and records it ([`read_text`]).
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    // Checked before the open: opening a FIFO for reading blocks until a writer comes.
    let meta = std::fs::metadata(path).map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular);
    }
    if meta.len() > limit {
        return Err(ReadError::TooLarge {
            size: meta.len(),
            limit,
        });
    }
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    // The file opened may not be the one checked (replaced in between): check it again.
    let opened = file.metadata().map_err(ReadError::Io)?;
    if !opened.is_file() {
        return Err(ReadError::NotRegular);
    }
    let mut bytes = Vec::new();
    // `take` bounds the read should the file grow after the size check.
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            size: bytes.len() as u64,
            limit,
        });
    }
    record(FileId {
        canonical: std::fs::canonicalize(path).map_err(ReadError::Io)?,
        inode: inode(&opened),
    });
    Ok(bytes)
}

/// A path as a message shows it: control characters (ANSI escapes, NUL, newlines) escaped, so
/// that a file name cannot rewrite the terminal or forge lines of the message, and a path
/// longer than [`MAX_SHOWN_PATH`] characters cut in the middle, so the message stays short.
pub fn shown(path: &Path) -> String {
    let text = escape_controls(&path.display().to_string());
    let n = text.chars().count();
    if n <= MAX_SHOWN_PATH {
        return text;
    }
    // Both ends say which file it is: the folder it starts in and the file name.
    let half = (MAX_SHOWN_PATH - 3) / 2;
    let head: String = text.chars().take(half).collect();
    let tail: String = text.chars().skip(n - half).collect();
    format!("{head}...{tail}")
}

/// Longest path a message shows whole, in characters.
pub const MAX_SHOWN_PATH: usize = 100;

/// Longest piece of user text (a unit string, a `--vary` declaration) a message echoes.
pub const MAX_ECHO: usize = 40;

/// User text as a message echoes it: control characters escaped and, past [`MAX_ECHO`]
/// characters, cut with `...`; enough to find it, short enough for one line.
pub fn echo(text: &str) -> String {
    let text = escape_controls(text);
    if text.chars().count() <= MAX_ECHO {
        return text;
    }
    let mut out: String = text.chars().take(MAX_ECHO - 3).collect();
    out.push_str("...");
    out
}

/// A TOML reader's error in one line, `line L, column C: what` (`text` is what it read): the
/// reader's own message draws the line with a caret over five lines, however long the line.
pub fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let what: Vec<&str> = e
        .message()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    let what = what.join("; ");
    // The message may quote the input (an unknown key): at most two echoes' worth.
    let what = if what.chars().count() > 2 * MAX_ECHO {
        let mut w: String = what.chars().take(2 * MAX_ECHO - 3).collect();
        w.push_str("...");
        w
    } else {
        what
    };
    match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
            format!("line {line}, column {column}: {what}")
        }
        None => what,
    }
}

/// `text` with every control character written as an escape (`\x1b`, `\0`, `\n`, `\u{85}`).
pub fn escape_controls(text: &str) -> String {
    if !text.chars().any(char::is_control) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        match c {
            '\0' => out.push_str("\\0"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() && (c as u32) < 0x80 => {
                out.push_str(&format!("\\x{:02x}", c as u32));
            }
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("squeal-reader-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_file_read_is_in_the_input_set_by_path_and_inode() {
        let dir = scratch("set");
        let file = dir.join("a.toml");
        std::fs::write(&file, "x = 1").unwrap();
        assert_eq!(read_text(&file, 100).unwrap(), "x = 1");
        let id = FileId::of(&file).unwrap();
        assert!(files_read().iter().any(|f| f.same_file(&id)));
        // A hard link is the same file under another path.
        let link = dir.join("b.toml");
        let _ = std::fs::remove_file(&link);
        std::fs::hard_link(&file, &link).unwrap();
        let linked = FileId::of(&link).unwrap();
        assert_ne!(linked.canonical, id.canonical);
        assert_eq!(cfg!(unix), linked.same_file(&id));
    }

    #[test]
    fn directories_large_files_and_bad_text_are_refused() {
        let dir = scratch("refuse");
        assert!(matches!(read_text(&dir, 100), Err(ReadError::NotRegular)));
        let big = dir.join("big");
        std::fs::write(&big, [b'a'; 101]).unwrap();
        assert!(matches!(
            read_text(&big, 100),
            Err(ReadError::TooLarge {
                size: 101,
                limit: 100
            })
        ));
        let bad = dir.join("bad");
        std::fs::write(&bad, [b'a', 0xff]).unwrap();
        assert!(matches!(
            read_text(&bad, 100),
            Err(ReadError::NotUtf8 { at: 1 })
        ));
        assert!(matches!(
            read_text(&dir.join("none"), 100),
            Err(ReadError::Io(_))
        ));
    }

    #[test]
    fn control_characters_in_paths_are_escaped() {
        let p = Path::new("a\u{1b}[31mred\0\n.toml");
        assert_eq!(shown(p), "a\\x1b[31mred\\0\\n.toml");
        assert_eq!(shown(Path::new("plain/µ file.toml")), "plain/µ file.toml");
        assert_eq!(escape_controls("x\u{85}"), "x\\u{85}");
    }

    #[test]
    fn long_paths_and_echoes_are_cut_and_toml_errors_take_one_line() {
        let long = format!("/d/{}.toml", "a".repeat(300));
        let s = shown(Path::new(&long));
        assert_eq!(s.chars().count(), MAX_SHOWN_PATH - 1);
        assert!(s.starts_with("/d/aaa") && s.ends_with("aaa.toml") && s.contains("..."));
        assert_eq!(echo("mu=normal(1,2)"), "mu=normal(1,2)");
        assert_eq!(echo(&"x".repeat(200)).chars().count(), MAX_ECHO);
        assert_eq!(echo("\u{1b}[31m"), "\\x1b[31m");
        let text = "a = 1\nthis is not TOML\n";
        let e = toml::from_str::<toml::Table>(text).unwrap_err();
        let m = toml_message(text, &e);
        assert!(m.starts_with("line 2, column "), "{m}");
        assert!(!m.contains('\n'), "{m}");
    }
}
