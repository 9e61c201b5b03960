//! Standard output that a closed pipe ends quietly: `rae sweep | head`
//! stops with exit code 0 and nothing on stderr, instead of a panic.

use std::fmt;
use std::io::{self, Write};

/// The reader of standard output went away (a closed pipe): stop quietly.
#[derive(Debug)]
pub struct Closed;

impl fmt::Display for Closed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("standard output was closed")
    }
}

impl std::error::Error for Closed {}

/// Write formatted text to standard output (no newline added); a closed
/// pipe becomes [`Closed`], any other failure an I/O error.
pub fn write(args: fmt::Arguments<'_>) -> anyhow::Result<()> {
    let mut out = io::stdout().lock();
    out.write_fmt(args).and_then(|()| out.flush()).map_err(|e| match e.kind() {
        io::ErrorKind::BrokenPipe => anyhow::Error::new(Closed),
        _ => anyhow::Error::new(e).context("writing to standard output"),
    })
}

/// Whether an error means standard output was closed.
pub fn is_closed(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.is::<Closed>())
}

/// `println!` that returns [`Closed`] on a closed pipe instead of panicking.
#[macro_export]
macro_rules! outln {
    () => { $crate::output::write(format_args!("\n")) };
    ($($t:tt)*) => { $crate::output::write(format_args!("{}\n", format_args!($($t)*))) };
}
