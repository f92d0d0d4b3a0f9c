//! Precompiled components on disk, so a host that has seen a strategy once loads it in a
//! fraction of a millisecond instead of compiling it again.
//!
//! Deserialising precompiled code is unsafe: wasmtime trusts it as machine code. So the host
//! only ever deserialises bytes it wrote itself: each file carries a keyed BLAKE3 tag made with
//! a secret kept in the cache directory (created on first use, readable only by its owner), and
//! the tag is checked on the bytes in memory before they are handed to wasmtime. A file that
//! fails the check is ignored and recompiled.

use std::fs;
use std::hash::{Hash, Hasher};
use std::io::Write;
use std::path::{Path, PathBuf};

use wasmtime::Engine;
use wasmtime::component::Component;

/// Bytes of the tag that prefixes each cached file.
const TAG: usize = 32;

/// The largest cache file read back.
const MAX_FILE: u64 = 256 << 20;

/// Who may have written a file, and so whether the host may trust it, as ssh judges its keys.
#[derive(Clone, Copy)]
struct Owner {
    /// The user the host runs as.
    uid: u32,
}

impl Owner {
    /// The user this process runs as.
    fn this_process() -> Owner {
        #[cfg(unix)]
        // SAFETY: geteuid has no preconditions and cannot fail.
        let uid = unsafe { libc::geteuid() };
        #[cfg(not(unix))]
        let uid = 0;
        Owner { uid }
    }

    /// Why the key file `meta` may not be trusted: it must be a regular file of this user's
    /// that only its owner can read or write.
    fn distrusts_key(self, meta: &fs::Metadata) -> Option<String> {
        if !meta.is_file() {
            return Some("the key is not a regular file".into());
        }
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            if meta.uid() != self.uid {
                return Some(format!(
                    "the key belongs to user {}, not to {}",
                    meta.uid(),
                    self.uid
                ));
            }
            if meta.mode() & 0o077 != 0 {
                return Some("the key is readable or writable by others".into());
            }
        }
        None
    }

    /// Why directory `meta` may not hold the cache (`own`: the cache directory itself, which
    /// must be this user's; an ancestor may also be root's, or shared with the sticky bit, as
    /// /tmp is, where nobody can rename another's entries).
    fn distrusts_dir(self, meta: &fs::Metadata, own: bool) -> Option<String> {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            let owner = meta.uid();
            if owner != self.uid && (own || owner != 0) {
                return Some(format!("it belongs to user {owner}, not to {}", self.uid));
            }
            let sticky = meta.mode() & 0o1000 != 0;
            if meta.mode() & 0o022 != 0 && (own || !sticky) {
                return Some("group or others can write to it".into());
            }
        }
        let _ = (self, meta, own);
        None
    }

    /// Why the cache in `dir` (existing) may not be trusted: the first directory on the way
    /// up from it that another user could have changed.
    /// Both the way named and the way links lead are walked.
    fn distrusts_cache_dir(self, dir: &Path) -> Option<String> {
        let named = std::path::absolute(dir).ok()?;
        let real = fs::canonicalize(dir).ok()?;
        for path in [named, real] {
            for (i, ancestor) in path.ancestors().enumerate() {
                let Ok(meta) = fs::metadata(ancestor) else { continue };
                if let Some(why) = self.distrusts_dir(&meta, i == 0) {
                    return Some(format!("{}: {why}", ancestor.display()));
                }
            }
        }
        None
    }
}

/// A directory of precompiled components, keyed by component content and engine settings.
pub struct ComponentCache {
    dir: PathBuf,
    key: [u8; 32],
}

/// Where a loaded component came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Deserialised from a file this host wrote.
    Cache,
    /// Compiled now (and written to the cache).
    Compiled,
}

impl ComponentCache {
    /// Opens (creating if needed, private to this user) the cache in `dir`. A cache another
    /// user could have written to is refused, as ssh refuses such keys: the directory must be
    /// this user's and writable by nobody else (its ancestors this user's or root's, or
    /// sticky), and the key a regular file that only this user can read or write.
    pub fn open(dir: &Path) -> std::io::Result<ComponentCache> {
        Self::open_as(dir, Owner::this_process())
    }

    fn open_as(dir: &Path, owner: Owner) -> std::io::Result<ComponentCache> {
        let mut builder = fs::DirBuilder::new();
        builder.recursive(true);
        #[cfg(unix)]
        std::os::unix::fs::DirBuilderExt::mode(&mut builder, 0o700);
        builder.create(dir)?;
        if let Some(why) = owner.distrusts_cache_dir(dir) {
            return Err(std::io::Error::other(format!("not a private directory ({why})")));
        }
        let key_path = dir.join("key");
        let refuse = |why: String| {
            std::io::Error::other(format!(
                "{}: {why}; remove it to start afresh",
                key_path.display()
            ))
        };
        let key = match fs::symlink_metadata(&key_path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => write_new_key(&key_path)?,
            Err(e) => return Err(e),
            Ok(meta) => {
                if let Some(why) = owner.distrusts_key(&meta) {
                    return Err(refuse(why));
                }
                let bytes = fs::read(&key_path)?;
                bytes.try_into().map_err(|_| refuse("not a 32-byte key".into()))?
            }
        };
        Ok(ComponentCache { dir: dir.to_path_buf(), key })
    }

    /// The default location: `$XDG_CACHE_HOME/profeta/components` or `~/.cache/...`; `None`
    /// when neither variable is set (a shared temporary directory would not be safe).
    pub fn default_dir() -> Option<PathBuf> {
        let base = std::env::var_os("XDG_CACHE_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|home| Path::new(&home).join(".cache")))?;
        Some(base.join("profeta").join("components"))
    }

    /// The file for `bytes` compiled by `engine`: content hash, then engine compatibility.
    fn path_for(&self, engine: &Engine, bytes: &[u8]) -> PathBuf {
        let mut compat = std::collections::hash_map::DefaultHasher::new();
        engine.precompile_compatibility_hash().hash(&mut compat);
        let content = blake3::hash(bytes).to_hex();
        self.dir.join(format!("{}-{:016x}.cwasm", &content[..32], compat.finish()))
    }

    /// The component for `bytes`: from the cache if this host wrote a valid entry for it,
    /// otherwise compiled with `compile` and stored.
    pub fn get_or_compile<E>(
        &self,
        engine: &Engine,
        bytes: &[u8],
        compile: impl FnOnce() -> Result<Component, E>,
    ) -> Result<(Component, Source), E> {
        let path = self.path_for(engine, bytes);
        if let Some(component) = self.read(engine, &path) {
            return Ok((component, Source::Cache));
        }
        let component = compile()?;
        // A cache that cannot be written only costs speed.
        if let Ok(code) = component.serialize() {
            let _ = self.write(&path, &code);
        }
        Ok((component, Source::Compiled))
    }

    fn read(&self, engine: &Engine, path: &Path) -> Option<Component> {
        // Only a regular file of sane size: not a FIFO, a device or a link somewhere else.
        let meta = fs::symlink_metadata(path).ok()?;
        if !meta.is_file() || meta.len() > MAX_FILE {
            return None;
        }
        let file = fs::read(path).ok()?;
        let (tag, code) = file.split_at_checked(TAG)?;
        let expected = self.tag(path, code);
        // blake3::Hash compares in constant time.
        if expected != blake3::Hash::from_bytes(tag.try_into().ok()?) {
            return None;
        }
        // SAFETY: `code` carries a tag only this host's key can produce, so these are bytes
        // this host serialised from a component it compiled with a compatible engine.
        unsafe { Component::deserialize(engine, code) }.ok()
    }

    /// The tag of `code` stored as `path`: it covers the entry's name (content hash and
    /// engine), so one entry's file cannot stand in for another's.
    fn tag(&self, path: &Path, code: &[u8]) -> blake3::Hash {
        let mut hasher = blake3::Hasher::new_keyed(&self.key);
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        hasher.update(name.as_bytes()).update(&[0]).update(code);
        hasher.finalize()
    }

    fn write(&self, path: &Path, code: &[u8]) -> std::io::Result<()> {
        let tag = self.tag(path, code);
        let mut unique = [0u8; 8];
        getrandom::fill(&mut unique).map_err(|e| std::io::Error::other(e.to_string()))?;
        let temp = path.with_extension(format!("tmp{}", u64::from_le_bytes(unique)));
        // create_new: never follow a link or reuse a file someone else put there.
        let mut file = fs::OpenOptions::new().write(true).create_new(true).open(&temp)?;
        file.write_all(tag.as_bytes())?;
        file.write_all(code)?;
        file.sync_all()?;
        fs::rename(temp, path)
    }
}

fn write_new_key(path: &Path) -> std::io::Result<[u8; 32]> {
    let mut key = [0u8; 32];
    getrandom::fill(&mut key).map_err(|e| std::io::Error::other(e.to_string()))?;
    let mut options = fs::OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
    options.open(path)?.write_all(&key)?;
    Ok(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The smallest component there is.
    const EMPTY_COMPONENT: &[u8] = b"\0asm\x0d\0\x01\0";

    fn engine() -> Engine {
        Engine::default()
    }

    #[test]
    fn second_load_comes_from_the_cache_and_tampering_is_refused() {
        let dir = std::env::temp_dir().join(format!("profeta-cache-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let cache = ComponentCache::open(&dir).unwrap();
        let engine = engine();
        let compile = || Component::new(&engine, EMPTY_COMPONENT);
        assert_eq!(
            cache.get_or_compile(&engine, EMPTY_COMPONENT, compile).unwrap().1,
            Source::Compiled
        );
        let compile = || Component::new(&engine, EMPTY_COMPONENT);
        assert_eq!(
            cache.get_or_compile(&engine, EMPTY_COMPONENT, compile).unwrap().1,
            Source::Cache
        );

        // Flip one byte of the code: the tag no longer matches, so it is compiled again.
        let path = cache.path_for(&engine, EMPTY_COMPONENT);
        let mut file = fs::read(&path).unwrap();
        let last = file.len() - 1;
        file[last] ^= 1;
        fs::write(&path, &file).unwrap();
        let compile = || Component::new(&engine, EMPTY_COMPONENT);
        assert_eq!(
            cache.get_or_compile(&engine, EMPTY_COMPONENT, compile).unwrap().1,
            Source::Compiled
        );

        // Another key (another host) cannot vouch for this host's files.
        let other = ComponentCache { dir: dir.clone(), key: [7u8; 32] };
        assert!(other.read(&engine, &path).is_none());

        // One entry's file under another entry's name is refused too.
        let compile = || Component::new(&engine, EMPTY_COMPONENT);
        cache.get_or_compile(&engine, EMPTY_COMPONENT, compile).unwrap();
        let elsewhere = dir.join("0000-0000.cwasm");
        fs::copy(&path, &elsewhere).unwrap();
        assert!(cache.read(&engine, &elsewhere).is_none());

        // A key others may write is not trusted.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            fs::set_permissions(dir.join("key"), fs::Permissions::from_mode(0o666)).unwrap();
            let refused = ComponentCache::open(&dir).err().expect("refused");
            assert!(refused.to_string().contains("readable or writable by others"), "{refused}");
        }
        let _ = fs::remove_dir_all(&dir);
    }

    /// Another user's key, a directory others can write to, or one inside such a directory:
    /// refused, naming the path and the reason.
    #[cfg(unix)]
    #[test]
    fn a_cache_another_user_could_have_written_is_refused() {
        use std::os::unix::fs::PermissionsExt;
        let me = Owner::this_process();
        let dir = std::env::temp_dir().join(format!("profeta-cache-own-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        ComponentCache::open(&dir).expect("a fresh private cache opens");
        let mode = |path: &Path| fs::metadata(path).unwrap().permissions().mode() & 0o7777;
        assert_eq!(mode(&dir), 0o700, "created private");

        // The same files, judged by a host running as another user.
        let stranger = Owner { uid: me.uid.wrapping_add(1) };
        let refused = ComponentCache::open_as(&dir, stranger).err().expect("refused");
        let text = refused.to_string();
        assert!(text.contains(&format!("belongs to user {}", me.uid)), "{text}");
        assert!(text.contains(&dir.display().to_string()), "{text}");

        // Writable by others: the directory itself, then a parent without the sticky bit.
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o777)).unwrap();
        let text = ComponentCache::open(&dir).err().expect("refused").to_string();
        assert!(text.contains("group or others can write to it"), "{text}");
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o700)).unwrap();
        let inner = dir.join("inner");
        ComponentCache::open(&inner).expect("opens inside a private directory");
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o770)).unwrap();
        let text = ComponentCache::open(&inner).err().expect("refused").to_string();
        assert!(text.contains(&format!("{}: group or others", dir.display())), "{text}");
        // Sticky, as /tmp is: nobody can rename another's entries, so it may hold caches.
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o1777)).unwrap();
        ComponentCache::open(&inner).expect("opens inside a sticky directory");

        // A key that is not this user's.
        let key = fs::metadata(inner.join("key")).unwrap();
        assert!(stranger.distrusts_key(&key).is_some_and(|why| why.contains("belongs to user")));
        assert_eq!(me.distrusts_key(&key), None);
        let _ = fs::remove_dir_all(&dir);
    }
}
