//! Headless Chromium for the viewer tests: Debian's `chromium` loads a replay page and we read
//! what it shows from the DOM it dumps.
//!
//! Chromium must be installed (`tests/replay-viewer/setup.sh` installs it); without it a test
//! fails and says so. `PROFETA_CHROMIUM` overrides `/usr/bin/chromium`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

const DEFAULT_CHROMIUM: &str = "/usr/bin/chromium";

/// The Chromium binary: `PROFETA_CHROMIUM`, or Debian's; fails the test if it is missing.
pub fn chromium() -> PathBuf {
    let path = std::env::var_os("PROFETA_CHROMIUM").map_or(DEFAULT_CHROMIUM.into(), PathBuf::from);
    assert!(
        path.is_file(),
        "the replay viewer test needs Chromium, and {} does not exist: run \
         tests/replay-viewer/setup.sh (it installs Debian's chromium package), or set \
         PROFETA_CHROMIUM to a Chromium binary",
        path.display()
    );
    path
}

/// A fresh directory for one browser run, removed when the test passes.
pub struct Scratch(pub PathBuf);

impl Default for Scratch {
    fn default() -> Scratch {
        Scratch::new()
    }
}

impl Scratch {
    /// A new directory under the system's temporary directory.
    pub fn new() -> Scratch {
        let nanos = SystemTime::now().duration_since(UNIX_EPOCH).unwrap().as_nanos();
        let dir = std::env::temp_dir()
            .join(format!("profeta-replay-viewer-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("kept {} for a look", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// Runs headless Chromium on `url` with `extra` arguments, with a deadline.
pub fn run_chromium(scratch: &Path, url: &str, extra: &[&str]) -> Output {
    let profile = scratch.join(format!("profile-{}", extra.len()));
    let mut child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=2000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("chromium starts");
    // Read the pipes on threads so a full pipe cannot stall the browser.
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut stdout, &mut v).map(|_| v)
    });
    let err = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut stderr, &mut v).map(|_| v)
    });
    let deadline = Instant::now() + Duration::from_secs(60);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 60 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let output = Output {
        status,
        stdout: out.join().unwrap().unwrap(),
        stderr: err.join().unwrap().unwrap(),
    };
    assert!(
        output.status.success(),
        "chromium failed ({}) on {url}:\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// The outer HTML of the element with `id` (same-name nesting counted).
pub fn by_id<'a>(dom: &'a str, id: &str) -> &'a str {
    let attr = format!("id=\"{id}\"");
    let at = dom.find(&attr).unwrap_or_else(|| panic!("no #{id} in the page"));
    let start = dom[..at].rfind('<').unwrap();
    let name: String = dom[start + 1..].chars().take_while(|c| c.is_ascii_alphanumeric()).collect();
    let (open, close) = (format!("<{name}"), format!("</{name}>"));
    let mut depth = 0;
    let mut i = start;
    loop {
        let next_open = dom[i..]
            .find(&open)
            .map(|o| i + o)
            .filter(|&o| matches!(dom.as_bytes().get(o + open.len()), Some(b' ' | b'>' | b'/')));
        let next_close = i + dom[i..].find(&close).expect("a closing tag");
        match next_open {
            Some(o) if o < next_close => {
                depth += 1;
                i = o + open.len();
            }
            _ => {
                depth -= 1;
                i = next_close + close.len();
                if depth == 0 {
                    return &dom[start..i];
                }
            }
        }
    }
}

/// The text of an HTML fragment: tags dropped, the serializer's escapes undone.
pub fn text(html: &str) -> String {
    let mut out = String::new();
    let mut in_tag = false;
    for c in html.chars() {
        match c {
            '<' => in_tag = true,
            '>' if in_tag => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    out.replace("&lt;", "<").replace("&gt;", ">").replace("&nbsp;", "\u{a0}").replace("&amp;", "&")
}

/// The `<li>` elements of a list (not nested), as (opening tag, inner HTML).
pub fn items(list: &str) -> Vec<(&str, &str)> {
    let mut found = Vec::new();
    let mut rest = list;
    while let Some(start) = rest.find("<li") {
        let open_end = start + rest[start..].find('>').unwrap() + 1;
        let close = open_end + rest[open_end..].find("</li>").unwrap();
        found.push((&rest[start..open_end], &rest[open_end..close]));
        rest = &rest[close + 5..];
    }
    found
}
