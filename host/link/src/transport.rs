//! Byte streams a link runs over: a TCP connection or a serial device, read line by line on a
//! thread of its own so the host can wait for a line with a deadline of its own.

use std::fs::{File, OpenOptions};
use std::io::{self, BufRead, BufReader, Read, Write};
use std::net::{Shutdown, TcpStream, ToSocketAddrs};
use std::path::Path;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::thread;
use std::time::{Duration, Instant};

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
        Transport::spawn(reader, writer, close, "the connection was closed")
    }

    /// [`Transport::new`], saying `eof` when the reader reaches the end of its stream.
    fn spawn(
        reader: impl Read + Send + 'static,
        writer: impl Write + Send + 'static,
        close: Option<Box<dyn FnOnce() + Send>>,
        eof: &'static str,
    ) -> Transport {
        let (tx, lines) = mpsc::channel();
        thread::spawn(move || {
            let why = read_lines(BufReader::new(reader), &tx, eof);
            let _ = tx.send(Incoming::Closed(why));
        });
        Transport { lines, writer: Box::new(writer), close, ended: None }
    }

    /// A TCP connection to `addr`, given up after `timeout` (for each address it resolves
    /// to): a robot whose accept queue is full leaves a connection half-open for minutes.
    pub fn tcp(addr: impl ToSocketAddrs, timeout: Duration) -> io::Result<Transport> {
        let mut last = io::Error::new(io::ErrorKind::NotFound, "the address resolves to nothing");
        for addr in addr.to_socket_addrs()? {
            match TcpStream::connect_timeout(&addr, timeout) {
                Ok(stream) => return Transport::from_tcp(stream),
                Err(e) => last = e,
            }
        }
        Err(last)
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
        let mut options = OpenOptions::new();
        options.read(true).write(true);
        // Never the process's controlling terminal: its hang-up would be a SIGHUP, not a
        // dropped link.
        // Not blocking on the open either: a serial port waits for its carrier otherwise.
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::custom_flags(
            &mut options,
            libc::O_NOCTTY | libc::O_NONBLOCK,
        );
        let device = options.open(path)?;
        #[cfg(unix)]
        blocking(&device)?;
        Transport::from_device(device)
    }

    /// A transport over an open terminal device: a serial port, or either end of a
    /// pseudo-terminal. The end of the stream (end of file, or `EIO`, which a terminal whose
    /// other side is gone reports) reads as `the device hung up`. Dropping the transport
    /// closes the device, so the other side sees the hang-up too.
    #[cfg(unix)]
    pub fn from_device(device: File) -> io::Result<Transport> {
        let (woken, wake) = io::pipe()?;
        let reader = Device { device: device.try_clone()?, woken };
        let close: Box<dyn FnOnce() + Send> = Box::new(move || drop(wake));
        Ok(Transport::spawn(reader, device, Some(close), HUNG_UP))
    }

    /// A transport over an open device. Without `poll` the reading thread cannot be woken, so
    /// it keeps the device open until a read returns.
    #[cfg(not(unix))]
    pub fn from_device(device: File) -> io::Result<Transport> {
        let reader = device.try_clone()?;
        Ok(Transport::spawn(reader, device, None, HUNG_UP))
    }

    /// Writes `line` (newline included) and flushes it. On a device that hung up this fails
    /// with `EIO`.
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

/// The longest line read from a robot, in bytes: a reading of thousands of sightings fits;
/// a robot that sends more is cut off, not buffered without end.
pub const MAX_LINE: usize = 4 << 20;

/// Forwards lines until the stream ends; returns why it ended (`eof` at its end).
fn read_lines(mut reader: impl BufRead, tx: &mpsc::Sender<Incoming>, eof: &str) -> String {
    let mut bytes = Vec::new();
    loop {
        bytes.clear();
        let read = reader.by_ref().take(MAX_LINE as u64 + 1).read_until(b'\n', &mut bytes);
        match read {
            Ok(0) => return eof.into(),
            Ok(_) if bytes.len() > MAX_LINE => {
                return format!("the robot sent a line of more than {MAX_LINE} bytes");
            }
            Ok(_) => {}
            Err(e) => return format!("read error: {e}"),
        }
        if bytes.last() == Some(&b'\n') {
            bytes.pop();
        }
        let Ok(line) = String::from_utf8(std::mem::take(&mut bytes)) else {
            return "the robot sent a line that is not UTF-8".into();
        };
        if tx.send(Incoming::Line(line)).is_err() {
            return "the transport was dropped".into();
        }
    }
}

/// Clears `O_NONBLOCK` on an open device: reads wait in `poll`, writes may block.
#[cfg(unix)]
fn blocking(device: &File) -> io::Result<()> {
    use std::os::fd::AsRawFd;
    let fd = device.as_raw_fd();
    // SAFETY: fcntl on a descriptor this function's caller owns, with integer arguments.
    let flags = unsafe { libc::fcntl(fd, libc::F_GETFL) };
    // SAFETY: as above.
    if flags < 0 || unsafe { libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK) } < 0 {
        return Err(io::Error::last_os_error());
    }
    Ok(())
}

/// Why a device's stream ended.
pub(crate) const HUNG_UP: &str = "the device hung up";

/// Whether `e` is a terminal device saying that its other side is gone: `EIO`, which Linux
/// gives for a pseudo-terminal whose other end closed and for a serial adapter unplugged.
#[cfg(unix)]
pub(crate) fn hung_up(e: &io::Error) -> bool {
    e.raw_os_error() == Some(libc::EIO)
}

/// Whether `e` is a device hanging up: not told apart here.
#[cfg(not(unix))]
pub(crate) fn hung_up(_: &io::Error) -> bool {
    false
}

/// A terminal device read only once `poll` says it is readable, so that the transport's
/// drop (which closes `woken`'s other end) wakes a reader that would otherwise sit in a read
/// only the other side can end, holding the device open.
#[cfg(unix)]
struct Device {
    device: File,
    woken: io::PipeReader,
}

#[cfg(unix)]
impl Read for Device {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        use std::os::fd::AsRawFd;
        let pollfd = |fd: &dyn AsRawFd| libc::pollfd {
            fd: fd.as_raw_fd(),
            events: libc::POLLIN,
            revents: 0,
        };
        loop {
            let mut fds = [pollfd(&self.device), pollfd(&self.woken)];
            // SAFETY: `fds` is an array of two initialised `pollfd`s that outlives the call.
            if unsafe { libc::poll(fds.as_mut_ptr(), 2, -1) } < 0 {
                let e = io::Error::last_os_error();
                if e.kind() == io::ErrorKind::Interrupted {
                    continue;
                }
                return Err(e);
            }
            if fds[1].revents != 0 {
                return Ok(0); // the transport was dropped: let go of the device
            }
            if fds[0].revents != 0 {
                return match self.device.read(buf) {
                    Err(e) if hung_up(&e) => Ok(0),
                    read => read,
                };
            }
        }
    }
}
