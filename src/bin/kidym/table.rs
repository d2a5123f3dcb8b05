//! CSV in and out in bounded memory: a table is opened once (a file, or standard input for
//! `-` and `/dev/stdin`, so pipes and FIFOs work), read row by row, and every line it may
//! hold is bounded; results are written row by row as they are computed.

use crate::Failure;
use crate::csv_lines::{Counting, Lines, counting};
use std::fmt;
use std::io::{self, BufWriter, Read, Write};
use std::path::Path;

/// The longest line a CSV input may have: far beyond any table of numbers, and what keeps
/// a file without line breaks (`/dev/zero`) from being read into memory whole.
pub const MAX_LINE: usize = 1 << 20;

/// A CSV table being read: its header, then its records on demand.
pub struct Table {
    /// The name of the input in messages.
    pub file: String,
    /// The column names, trimmed.
    pub header: Vec<String>,
    reader: csv::Reader<Counting<LineLimit<Box<dyn Read>>>>,
    lines: Lines,
}

impl Table {
    /// Opens `path` (`-` or `/dev/stdin`: standard input) and reads its header; `what`
    /// names the input in the message if it cannot be opened ("states file").
    pub fn open(path: &Path, what: &str) -> Result<Table, Failure> {
        let file = path.display().to_string();
        let input: Box<dyn Read> = if file == "-" || file == "/dev/stdin" {
            Box::new(io::stdin())
        } else {
            let f = std::fs::File::open(path).map_err(|e| {
                let what = if what.is_empty() {
                    String::new()
                } else {
                    format!("{what} ")
                };
                Failure(format!("error: cannot read {what}`{file}`: {e}"))
            })?;
            Box::new(f)
        };
        // cells are trimmed by the caller, not the reader, so that the newlines inside
        // quoted fields can be counted for the line numbers
        let (input, lines) = counting(LineLimit::new(input));
        let mut reader = csv::ReaderBuilder::new().from_reader(input);
        let header = reader
            .headers()
            .map_err(|e| match e.kind() {
                csv::ErrorKind::Utf8 { err, .. } => Failure(format!(
                    "error: `{file}` line 1 (field {} of the header): the header is not valid UTF-8 text\n  = help: {}",
                    err.field() + 1,
                    crate::states::UTF8_HELP
                )),
                _ => Failure(format!("error: `{file}`: cannot read the header: {e}")),
            })?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        Ok(Table {
            file,
            header,
            reader,
            lines,
        })
    }

    /// The next record, `None` at the end.
    pub fn next_record(&mut self, record: &mut csv::StringRecord) -> Result<bool, csv::Error> {
        self.reader.read_record(record)
    }

    /// The physical line on which the input read so far ends (the last record's last line).
    pub fn last_line(&self) -> u64 {
        self.lines.last_line(self.reader.position().byte())
    }

    /// Forgets the newlines before the reader's position (bounded memory while streaming).
    pub fn forget_passed(&self) {
        self.lines.forget(self.reader.position().byte());
    }
}

/// A reader that fails on a line longer than [`MAX_LINE`] bytes instead of letting the CSV
/// reader grow its buffer without bound.
pub struct LineLimit<R> {
    inner: R,
    since_newline: usize,
}

impl<R> LineLimit<R> {
    fn new(inner: R) -> Self {
        LineLimit {
            inner,
            since_newline: 0,
        }
    }
}

impl<R: Read> Read for LineLimit<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in &buf[..n] {
            if b == b'\n' {
                self.since_newline = 0;
            } else {
                self.since_newline += 1;
                if self.since_newline > MAX_LINE {
                    return Err(io::Error::new(
                        io::ErrorKind::InvalidData,
                        format!(
                            "a line is longer than {MAX_LINE} bytes; a CSV file of numbers has one row per line (is this a CSV file?)"
                        ),
                    ));
                }
            }
        }
        Ok(n)
    }
}

/// Standard output, written row by row (buffered); remembers the first write error so that
/// a long computation stops as soon as nobody reads its results.
pub struct Sink {
    out: BufWriter<io::Stdout>,
    error: Option<io::Error>,
}

impl Sink {
    /// Standard output.
    pub fn stdout() -> Sink {
        Sink {
            out: BufWriter::new(io::stdout()),
            error: None,
        }
    }

    /// Whether writing has stopped: `Ok(true)` when the reader went away (a closed pipe is
    /// not an error: `kidym ik … | head`), an error for any other failure to write.
    pub fn stopped(&mut self) -> Result<bool, Failure> {
        match &self.error {
            None => Ok(false),
            Some(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(true),
            Some(e) => Err(Failure(format!("error: cannot write the output: {e}"))),
        }
    }

    /// Writes `s` (a failure is remembered for [`Sink::stopped`]).
    pub fn push_str(&mut self, s: &str) {
        let _ = fmt::Write::write_str(self, s);
    }

    /// Writes `c`.
    pub fn push(&mut self, c: char) {
        self.push_str(c.encode_utf8(&mut [0; 4]));
    }

    /// Passes what is buffered on now (a row that took a while to compute should not wait
    /// for the next ones).
    pub fn flush(&mut self) {
        if self.error.is_none()
            && let Err(e) = self.out.flush()
        {
            self.error = Some(e);
        }
    }

    /// Flushes what is buffered; the same outcome as [`Sink::stopped`] otherwise.
    pub fn finish(mut self) -> Result<String, Failure> {
        if self.error.is_none()
            && let Err(e) = self.out.flush()
        {
            self.error = Some(e);
        }
        self.stopped().map(|_| String::new())
    }
}

impl fmt::Write for Sink {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        if self.error.is_some() {
            return Err(fmt::Error);
        }
        self.out.write_all(s.as_bytes()).map_err(|e| {
            self.error = Some(e);
            fmt::Error
        })
    }
}
