//! What the host prints: text a strategy, a scenario or a robot put in a string never reaches
//! a terminal raw.
//!
//! Two layers. [`one_line`] escapes a piece of such text where it is placed in a line (a
//! `.print`, an action, a belief, a fault), newlines included, so that it cannot start a line
//! of its own and fake an action or a summary. [`Escaped`] wraps every stream the host writes
//! to and lets through nothing but printable text and line ends: a control sequence that
//! slipped past the first layer still cannot move the cursor, recolour the terminal, set its
//! title or overwrite what is shown.

use std::io::{self, Write};

/// Whether `c` must not reach a terminal as it is: a control character (C0, DEL, C1 such as
/// NEL), a line or paragraph separator, a bidirectional override or isolate (which reorder
/// what is shown), or a zero-width character or byte-order mark (which hide text).
pub fn is_unsafe(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{200b}'..='\u{200f}' | '\u{2028}'..='\u{202e}' | '\u{2060}'..='\u{206f}')
        || c == '\u{feff}'
}

/// `text` with line breaks and every other [unsafe](is_unsafe) character escaped (`\n`,
/// `\u{1b}`), so that text a strategy wrote stays on its line and shows as what it is.
pub fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if is_unsafe(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A stream that escapes every [unsafe](is_unsafe) character written to it but the line
/// end `\n`, and every byte that is not UTF-8 (as `\x..`). Everything the `profeta` command
/// prints goes through one.
pub struct Escaped<W: Write> {
    inner: W,
    /// The start of a UTF-8 sequence that the next write completes.
    partial: Vec<u8>,
}

impl<W: Write> Escaped<W> {
    /// Escapes what is written before it reaches `inner`.
    pub fn new(inner: W) -> Escaped<W> {
        Escaped { inner, partial: Vec::new() }
    }

    /// Writes the valid UTF-8 `text`, escaped.
    fn text(&mut self, text: &str) -> io::Result<()> {
        let mut rest = text;
        while let Some(at) = rest.find(|c: char| c != '\n' && is_unsafe(c)) {
            let c = rest[at..].chars().next().expect("found a char");
            self.inner.write_all(&rest.as_bytes()[..at])?;
            write!(self.inner, "{}", c.escape_default())?;
            rest = &rest[at + c.len_utf8()..];
        }
        self.inner.write_all(rest.as_bytes())
    }
}

impl<W: Write> Write for Escaped<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut bytes = std::mem::take(&mut self.partial);
        bytes.extend_from_slice(buf);
        let mut rest = &bytes[..];
        loop {
            match std::str::from_utf8(rest) {
                Ok(text) => {
                    self.text(text)?;
                    break;
                }
                Err(e) => {
                    let (good, bad) = rest.split_at(e.valid_up_to());
                    self.text(std::str::from_utf8(good).expect("valid up to here"))?;
                    match e.error_len() {
                        // An incomplete sequence at the end: wait for the rest of it.
                        None => {
                            self.partial = bad.to_vec();
                            break;
                        }
                        Some(n) => {
                            for b in &bad[..n] {
                                write!(self.inner, "\\x{b:02x}")?;
                            }
                            rest = &bad[n..];
                        }
                    }
                }
            }
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

impl<W: Write> Drop for Escaped<W> {
    fn drop(&mut self) {
        // A sequence never completed is shown as the bytes it is.
        for b in std::mem::take(&mut self.partial) {
            let _ = write!(self.inner, "\\x{b:02x}");
        }
        let _ = self.inner.flush();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn escaped(pieces: &[&[u8]]) -> String {
        let mut out = Vec::new();
        {
            let mut stream = Escaped::new(&mut out);
            for piece in pieces {
                stream.write_all(piece).unwrap();
            }
        }
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn only_printable_text_and_line_ends_get_through() {
        let attack = "ok\r-- fake\x1b]0;title\x07 \x1b[2J\u{85}nel\u{2028}ls\u{202e}rtl\u{200b}\n";
        assert_eq!(
            escaped(&[attack.as_bytes()]),
            "ok\\r-- fake\\u{1b}]0;title\\u{7} \\u{1b}[2J\\u{85}nel\\u{2028}ls\\u{202e}rtl\\u{200b}\n"
        );
        assert_eq!(escaped(&["tab\there é ✓\n".as_bytes()]), "tab\\there é ✓\n");
    }

    #[test]
    fn a_character_split_between_writes_is_kept_whole_and_bad_bytes_are_shown() {
        let check = "✓".as_bytes();
        assert_eq!(escaped(&[&check[..1], &check[1..], b"\n"]), "✓\n");
        assert_eq!(escaped(&[b"a\xffb\xe2\x9c"]), "a\\xffb\\xe2\\x9c");
        // A line separator split between writes is still caught.
        let ls = "\u{2028}".as_bytes();
        assert_eq!(escaped(&[&ls[..2], &ls[2..]]), "\\u{2028}");
    }

    #[test]
    fn one_line_escapes_line_ends_too() {
        assert_eq!(one_line("a\nb\u{2029}c"), "a\\nb\\u{2029}c");
    }
}
