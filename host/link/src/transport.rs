//! Byte streams a link runs over: a TCP connection or a serial device, read line by line on a
//! thread of its own so the host can wait for a line with a deadline of its own.

use std::fs::OpenOptions;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::net::{Shutdown, TcpStream, ToSocketAddrs};
use std::path::Path;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::thread;
use std::time::Instant;

/// What the reading thread hands over: a line, or the end of the stream and why.
#[derive(Debug)]
pub enum Incoming {
    /// One line, without its newline.
    Line(String),
    /// The stream ended (closed by the other side, or a read error).
    Closed(String),
}

/// Why no line came.
#[derive(Debug, PartialEq, Eq)]
pub enum Wait {
    /// The deadline passed first.
    Stalled,
    /// The stream has ended.
    Closed(String),
}

/// One open byte stream, lines in and out.
pub struct Transport {
    lines: Receiver<Incoming>,
    writer: Box<dyn Write + Send>,
    close: Option<Box<dyn FnOnce() + Send>>,
    ended: Option<String>,
}

impl Transport {
    /// A transport over `reader` and `writer`; `close` (if any) unblocks the reading thread
    /// when the transport is dropped.
    pub fn new(
        reader: impl Read + Send + 'static,
        writer: impl Write + Send + 'static,
        close: Option<Box<dyn FnOnce() + Send>>,
    ) -> Transport {
        let (tx, lines) = mpsc::channel();
        thread::spawn(move || {
            let why = read_lines(BufReader::new(reader), &tx);
            let _ = tx.send(Incoming::Closed(why));
        });
        Transport { lines, writer: Box::new(writer), close, ended: None }
    }

    /// A TCP connection to `addr`.
    pub fn tcp(addr: impl ToSocketAddrs) -> io::Result<Transport> {
        Transport::from_tcp(TcpStream::connect(addr)?)
    }

    /// A transport over an accepted or connected TCP stream.
    pub fn from_tcp(stream: TcpStream) -> io::Result<Transport> {
        stream.set_nodelay(true)?;
        let reader = stream.try_clone()?;
        let closer = stream.try_clone()?;
        let close: Box<dyn FnOnce() + Send> = Box::new(move || {
            let _ = closer.shutdown(Shutdown::Both);
        });
        Ok(Transport::new(reader, stream, Some(close)))
    }

    /// A serial device (`/dev/ttyUSB0`) opened for reading and writing. The line settings
    /// (speed, raw mode) are the system's: set them beforehand, e.g. with `stty`.
    pub fn serial(path: &Path) -> io::Result<Transport> {
        let device = OpenOptions::new().read(true).write(true).open(path)?;
        let reader = device.try_clone()?;
        Ok(Transport::new(reader, device, None))
    }

    /// Writes `line` (newline included) and flushes it.
    pub fn send(&mut self, line: &str) -> io::Result<()> {
        self.writer.write_all(line.as_bytes())?;
        self.writer.flush()
    }

    /// The next line, waiting until `deadline` at most.
    pub fn recv(&mut self, deadline: Instant) -> Result<String, Wait> {
        if let Some(why) = &self.ended {
            return Err(Wait::Closed(why.clone()));
        }
        let left = deadline.saturating_duration_since(Instant::now());
        match self.lines.recv_timeout(left) {
            Ok(Incoming::Line(line)) => Ok(line),
            Ok(Incoming::Closed(why)) => {
                self.ended = Some(why.clone());
                Err(Wait::Closed(why))
            }
            Err(RecvTimeoutError::Timeout) => Err(Wait::Stalled),
            Err(RecvTimeoutError::Disconnected) => Err(Wait::Closed("the reader stopped".into())),
        }
    }
}

impl Drop for Transport {
    fn drop(&mut self) {
        if let Some(close) = self.close.take() {
            close();
        }
    }
}

/// Forwards lines until the stream ends; returns why it ended.
fn read_lines(reader: impl BufRead, tx: &mpsc::Sender<Incoming>) -> String {
    for line in reader.lines() {
        match line {
            Ok(line) => {
                if tx.send(Incoming::Line(line)).is_err() {
                    return "the transport was dropped".into();
                }
            }
            Err(e) => return format!("read error: {e}"),
        }
    }
    "the connection was closed".into()
}
