//! A pseudo-terminal pair, so the serial transport is tested end to end without hardware.

use std::ffi::{CStr, OsStr};
use std::fs::{File, OpenOptions};
use std::io;
use std::os::fd::{AsRawFd, FromRawFd};
use std::os::unix::ffi::OsStrExt;
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

/// A new pseudo-terminal in raw mode, echo off: its controller (master) end, and the path of
/// its device (slave) end, which nothing has opened yet. Until something opens the device a
/// read on the controller waits; once the last opener closes it, the controller reads `EIO`.
pub fn open() -> io::Result<(File, PathBuf)> {
    let flags = libc::O_RDWR | libc::O_NOCTTY | libc::O_CLOEXEC;
    // SAFETY: plain calls on a descriptor this function owns; `name` and `termios` are
    // local buffers that outlive the calls writing them.
    unsafe {
        let fd = libc::posix_openpt(flags);
        if fd < 0 {
            return Err(io::Error::last_os_error());
        }
        let controller = File::from_raw_fd(fd);
        check(libc::grantpt(fd))?;
        check(libc::unlockpt(fd))?;
        let mut name = [0 as libc::c_char; 64];
        let failed = libc::ptsname_r(fd, name.as_mut_ptr(), name.len());
        if failed != 0 {
            return Err(io::Error::from_raw_os_error(failed));
        }
        // On Linux the settings made through the controller are the device's. Echo would
        // send each line back to its writer, and canonical mode would rewrite line ends.
        let mut termios = std::mem::zeroed();
        check(libc::tcgetattr(controller.as_raw_fd(), &mut termios))?;
        libc::cfmakeraw(&mut termios);
        check(libc::tcsetattr(controller.as_raw_fd(), libc::TCSANOW, &termios))?;
        let path = PathBuf::from(OsStr::from_bytes(CStr::from_ptr(name.as_ptr()).to_bytes()));
        Ok((controller, path))
    }
}

fn check(result: libc::c_int) -> io::Result<()> {
    if result < 0 { Err(io::Error::last_os_error()) } else { Ok(()) }
}

/// Opens the device end, as a serial port is opened (never as the controlling terminal).
pub fn open_device(path: &Path) -> io::Result<File> {
    let mut options = OpenOptions::new();
    options.read(true).write(true).custom_flags(libc::O_NOCTTY);
    options.open(path)
}
