use std::io::{ErrorKind, Write};

/// Standard output for tables and summaries. When the reader goes away (`janus validate | head`)
/// printing stops quietly and the run goes on (reports and recordings are still written); any
/// other write error is reported once on stderr.
#[derive(Debug, Default)]
pub struct Stdout {
    closed: bool,
}

impl Stdout {
    pub fn print(&mut self, text: &str) {
        if self.closed {
            return;
        }
        let mut out = std::io::stdout().lock();
        if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
            self.closed = true;
            if e.kind() != ErrorKind::BrokenPipe {
                eprintln!("janus: cannot print to standard output: {e}; the run goes on without it");
            }
        }
    }
}
