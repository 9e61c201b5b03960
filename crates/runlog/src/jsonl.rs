//! The JSON-lines file: one [`LogLine`] per line, UTF-8, `\n`-terminated;
//! written and read one line at a time.

use crate::check::Checker;
use crate::event::LogLine;
use crate::{LogError, MAX_LINE_BYTES};
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::path::Path;

/// What a UTF-8 byte-order mark looks like; one at the start is skipped.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// Writes log lines to `out` one at a time (buffer `out`: one write per line).
pub struct JsonlWriter<W: Write> {
    out: W,
    buf: Vec<u8>,
}

impl<W: Write> JsonlWriter<W> {
    /// A writer to `out`.
    pub fn new(out: W) -> Self {
        JsonlWriter { out, buf: Vec::with_capacity(512) }
    }

    /// Write one line; a line longer than [`MAX_LINE_BYTES`] is an error
    /// (the reader would refuse it).
    pub fn write(&mut self, l: &LogLine) -> Result<(), LogError> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, l)
            .map_err(|cause| LogError::Encode { what: format!("log line {}", l.seq), cause })?;
        if self.buf.len() > MAX_LINE_BYTES {
            return Err(LogError::LineTooLong {
                seq: l.seq,
                kind: l.event.kind(),
                len: self.buf.len(),
                limit: MAX_LINE_BYTES,
            });
        }
        self.buf.push(b'\n');
        self.out.write_all(&self.buf).map_err(LogError::Write)
    }

    /// Flush and hand back the output.
    pub fn finish(mut self) -> Result<W, LogError> {
        self.out.flush().map_err(LogError::Write)?;
        Ok(self.out)
    }
}

/// Write `lines` as JSON lines to `out` (buffer it: one write per line).
pub fn write_jsonl<W: Write>(out: W, lines: &[LogLine]) -> Result<(), LogError> {
    let mut w = JsonlWriter::new(out);
    lines.iter().try_for_each(|l| w.write(l))?;
    w.finish().map(drop)
}

/// A log file being written at `path` (created or truncated), one line at
/// a time; errors name the file.
pub struct JsonlFile {
    path: std::path::PathBuf,
    writer: JsonlWriter<BufWriter<File>>,
}

impl JsonlFile {
    /// Create (or truncate) the file.
    pub fn create(path: &Path) -> Result<JsonlFile, LogError> {
        let f = File::create(path)
            .map_err(|cause| LogError::File { path: path.to_path_buf(), cause })?;
        Ok(JsonlFile { path: path.to_path_buf(), writer: JsonlWriter::new(BufWriter::new(f)) })
    }

    /// Write one line.
    pub fn write(&mut self, l: &LogLine) -> Result<(), LogError> {
        self.writer.write(l).map_err(|e| self.named(e))
    }

    /// Flush what was written so far to the file (a run killed after it
    /// leaves every line up to here readable).
    pub fn flush(&mut self) -> Result<(), LogError> {
        self.writer.out.flush().map_err(|cause| LogError::File { path: self.path.clone(), cause })
    }

    /// Flush the file.
    pub fn finish(self) -> Result<(), LogError> {
        let path = self.path;
        self.writer.finish().map(drop).map_err(|e| named(&path, e))
    }

    fn named(&self, e: LogError) -> LogError {
        named(&self.path, e)
    }
}

fn named(path: &Path, e: LogError) -> LogError {
    match e {
        LogError::Write(cause) => LogError::File { path: path.to_path_buf(), cause },
        e => e,
    }
}

/// Write `lines` to the file at `path` (created or truncated).
pub fn save_jsonl(path: &Path, lines: &[LogLine]) -> Result<(), LogError> {
    let mut f = JsonlFile::create(path)?;
    lines.iter().try_for_each(|l| f.write(l))?;
    f.finish()
}

/// Read a whole log, checking every rule of the schema (see
/// [`LineReader`]). Errors name the 1-based line number.
pub fn read_jsonl<R: BufRead>(input: R) -> Result<Vec<LogLine>, LogError> {
    LineReader::new(input).map(|item| item.map(|(_, l)| l)).collect()
}

/// Open the log file at `path` for reading line by line.
pub fn open_jsonl(path: &Path) -> Result<LineReader<BufReader<File>>, LogError> {
    let f = File::open(path).map_err(|cause| LogError::Open { path: path.to_path_buf(), cause })?;
    Ok(LineReader::new(BufReader::new(f)))
}

/// Read the log file at `path` (see [`read_jsonl`]).
pub fn load_jsonl(path: &Path) -> Result<Vec<LogLine>, LogError> {
    open_jsonl(path)?.map(|item| item.map(|(_, l)| l)).collect()
}

/// Lines of a log one at a time, with their 1-based line numbers, each
/// checked against the schema's rules as it comes (`SCHEMA.md`, "Rules"):
/// a log too large to hold can be read. Blank lines are skipped; a UTF-8
/// byte-order mark at the start is skipped; a line over [`MAX_LINE_BYTES`]
/// is refused unparsed. The end of the input without the `run_ended`
/// trailer is an error too. After an error it yields nothing more.
pub struct LineReader<R> {
    input: R,
    line: usize,
    buf: Vec<u8>,
    failed: bool,
    checker: Checker,
    /// Whether the line in `buf` ended the input without its `\n`.
    unterminated: bool,
}

impl<R: BufRead> LineReader<R> {
    /// Read lines from `input`.
    pub fn new(input: R) -> Self {
        LineReader {
            input,
            line: 0,
            buf: Vec::new(),
            failed: false,
            checker: Checker::default(),
            unterminated: false,
        }
    }

    /// The number of the last line read.
    pub fn line(&self) -> usize {
        self.line
    }

    /// The next line's bytes in `buf` (without its `\n`), `None` at the end.
    fn read_line(&mut self) -> Result<Option<()>, LogError> {
        self.buf.clear();
        self.line += 1;
        let line = self.line;
        let limit = MAX_LINE_BYTES as u64 + 1; // room for the `\n`
        let n = (&mut self.input)
            .take(limit)
            .read_until(b'\n', &mut self.buf)
            .map_err(|cause| LogError::Read { line, cause })?;
        if n == 0 {
            return Ok(None);
        }
        self.unterminated = self.buf.last() != Some(&b'\n');
        if !self.unterminated {
            self.buf.pop();
        } else if n as u64 == limit {
            return Err(LogError::TooLong { line, limit: MAX_LINE_BYTES });
        }
        if self.buf.last() == Some(&b'\r') {
            self.buf.pop();
        }
        if line == 1 && self.buf.starts_with(BOM) {
            self.buf.drain(..BOM.len());
        }
        Ok(Some(()))
    }

    fn next_line(&mut self) -> Option<Result<(usize, LogLine), LogError>> {
        loop {
            match self.read_line() {
                Err(e) => return Some(Err(e)),
                Ok(None) => return self.checker.end(self.line - 1).err().map(Err),
                Ok(Some(())) => {}
            }
            let line = self.line;
            let text = match std::str::from_utf8(&self.buf) {
                Ok(text) => text,
                Err(e) => return Some(Err(LogError::NotUtf8 { line, byte: e.valid_up_to() })),
            };
            if text.trim().is_empty() {
                continue;
            }
            let parsed = serde_json::from_str(text);
            if parsed.is_err() && self.unterminated {
                // Half a last line: the writer was stopped while writing it.
                return Some(Err(LogError::Truncated { line: line - 1 }));
            }
            let checked = parsed
                .map_err(|cause| {
                    // serde_json counts columns in characters from 1 on one line.
                    let offset: usize = text
                        .char_indices()
                        .nth(cause.column().saturating_sub(1))
                        .map_or(text.len(), |(i, _)| i + 1);
                    let field = match upom::json_path_at(text, offset) {
                        p if !p.is_empty() => p,
                        // A whole-line error of the tagged line: the value
                        // the message quotes names the field, else `type`.
                        _ => serde_json::from_str::<serde_json::Value>(text)
                            .ok()
                            .and_then(|v| crate::guess::field_of(&v, &cause.to_string()))
                            .unwrap_or_else(|| "type".to_string()),
                    };
                    LogError::Parse { line, field, cause }
                })
                .and_then(|mut l: LogLine| self.checker.line(line, &mut l).map(|()| l));
            return Some(checked.map(|l| (line, l)));
        }
    }
}

impl<R: BufRead> Iterator for LineReader<R> {
    type Item = Result<(usize, LogLine), LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        let item = self.next_line();
        self.failed = !matches!(item, Some(Ok(_)));
        item
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::toy;

    fn text() -> String {
        let lines = crate::events(&toy::header(), &toy::report()).unwrap();
        let mut out = Vec::new();
        write_jsonl(&mut out, &lines).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn one_object_per_line() {
        let t = text();
        assert!(t.ends_with('\n'));
        for l in t.lines() {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            assert!(v["type"].is_string() && v["seq"].is_u64() && v["t"].is_number(), "{l}");
        }
        assert!(t.lines().next().unwrap().contains(r#""type":"run","schema_version":2"#));
    }

    #[test]
    fn write_then_read_is_the_same() {
        let lines = crate::events(&toy::header(), &toy::report()).unwrap();
        assert_eq!(read_jsonl(text().as_bytes()).unwrap(), lines);
    }

    #[test]
    fn a_malformed_line_is_named() {
        let t = text();
        let mut v: Vec<&str> = t.lines().collect();
        v[4] = r#"{"seq":4,"t":0,"type":"rollout","decision":0"#;
        let e = read_jsonl(v.join("\n").as_bytes()).unwrap_err();
        assert!(matches!(e, LogError::Parse { line: 5, .. }), "{e:?}");
        assert!(e.to_string().starts_with("line 5, field `decision`: "), "{e}");
        // A wrong field type and an unknown `type` too.
        v[4] = r#"{"seq":4,"t":0,"type":"teleported"}"#;
        let e = read_jsonl(v.join("\n").as_bytes()).unwrap_err();
        assert!(
            e.to_string().starts_with("line 5, field `") && e.to_string().contains("teleported")
        );
        v[4] = r#"{"seq":4,"t":"soon","type":"problem","problem":{"kind":"step_budget","root":0}}"#;
        let e = read_jsonl(v.join("\n").as_bytes()).unwrap_err();
        assert!(matches!(&e, LogError::Parse { line: 5, field, .. } if field == "t"), "{e:?}");
    }

    #[test]
    fn a_parse_error_does_not_quote_a_megabyte() {
        let t = text();
        let mut v: Vec<String> = t.lines().map(String::from).collect();
        v[4] = format!(r#"{{"seq":4,"t":0,"type":"{}"}}"#, "x".repeat(500_000));
        let e = read_jsonl(v.join("\n").as_bytes()).unwrap_err();
        assert!(matches!(e, LogError::Parse { line: 5, .. }), "{e:?}");
        assert!(e.to_string().len() < 1000, "{} bytes", e.to_string().len());
    }

    #[test]
    fn unknown_fields_are_ignored() {
        let t = text().replacen(
            r#""type":"root_submitted","#,
            r#""type":"root_submitted","new":[1],"#,
            1,
        );
        assert_eq!(read_jsonl(t.as_bytes()).unwrap(), read_jsonl(text().as_bytes()).unwrap());
    }

    #[test]
    fn blank_lines_count_but_are_skipped() {
        let t = text().replacen('\n', "\n\n\r\n", 1);
        let lines = read_jsonl(t.as_bytes()).unwrap();
        assert_eq!(lines.len(), text().lines().count());
        let t = t.replacen(r#""type":"root_submitted""#, r#""type":"root_submitted","#, 1);
        assert!(matches!(read_jsonl(t.as_bytes()), Err(LogError::Parse { line: 4, .. })));
    }

    #[test]
    fn the_header_is_checked() {
        assert!(matches!(read_jsonl(&b""[..]), Err(LogError::Empty)));
        assert!(matches!(read_jsonl(&b"\n \n"[..]), Err(LogError::Empty)));
        let t = text();
        let body: String = t.lines().skip(1).map(|l| format!("{l}\n")).collect();
        let e = read_jsonl(body.as_bytes()).unwrap_err();
        assert!(matches!(e, LogError::Header { line: 1, .. }), "{e}");
        assert!(e.to_string().contains("root_submitted"), "{e}");
        let first = t.lines().next().unwrap();
        let twice = format!("{first}\n{t}");
        assert!(matches!(read_jsonl(twice.as_bytes()), Err(LogError::Header { line: 2, .. })));
    }

    #[test]
    fn other_versions_are_refused_naming_the_accepted_ones() {
        let t = text();
        for found in [1, 3] {
            let other =
                t.replacen(r#""schema_version":2"#, &format!(r#""schema_version":{found}"#), 1);
            let e = read_jsonl(other.as_bytes()).unwrap_err();
            assert!(matches!(e, LogError::Version { line: 1, found: f } if f == found), "{e}");
            assert!(e.to_string().ends_with("this reader accepts version 2"), "{e}");
        }
    }

    #[test]
    fn invalid_utf8_is_named() {
        let mut bytes = text().into_bytes();
        let second = bytes.iter().position(|&b| b == b'\n').unwrap() + 1;
        bytes[second + 2] = 0xff;
        let e = read_jsonl(&bytes[..]).unwrap_err();
        assert!(matches!(e, LogError::NotUtf8 { line: 2, byte: 2 }), "{e:?}");
    }

    #[test]
    fn a_byte_order_mark_at_the_start_is_skipped() {
        let t = format!("\u{feff}{}", text());
        assert_eq!(read_jsonl(t.as_bytes()).unwrap(), read_jsonl(text().as_bytes()).unwrap());
        // Anywhere else it is not JSON.
        let t = text().replacen("\n", "\n\u{feff}", 1);
        assert!(matches!(read_jsonl(t.as_bytes()), Err(LogError::Parse { line: 2, .. })));
    }

    #[test]
    fn a_line_over_the_limit_is_refused_unparsed() {
        let t = text();
        let mut v: Vec<String> = t.lines().map(String::from).collect();
        // Padded with spaces (valid JSON) to exactly the limit: read.
        let pad = MAX_LINE_BYTES - v[1].len();
        v[1].push_str(&" ".repeat(pad));
        let joined = |v: &[String]| v.iter().map(|l| format!("{l}\n")).collect::<String>();
        assert_eq!(read_jsonl(joined(&v).as_bytes()).unwrap().len(), v.len());
        // One byte more: refused, and the same without a final newline.
        v[1].push(' ');
        let e = read_jsonl(joined(&v).as_bytes()).unwrap_err();
        assert!(matches!(e, LogError::TooLong { line: 2, limit: MAX_LINE_BYTES }), "{e:?}");
        let last = v[1].clone();
        assert!(matches!(read_jsonl(last.as_bytes()), Err(LogError::TooLong { line: 1, .. })));
        // The writer will not make such a line either.
        let mut lines = crate::events(&toy::header(), &toy::report()).unwrap();
        let long = serde_json::json!("s".repeat(MAX_LINE_BYTES));
        let crate::Event::Run { header, .. } = &mut lines[0].event else { unreachable!() };
        header.settings = long;
        let e = write_jsonl(Vec::new(), &lines).unwrap_err();
        assert!(matches!(e, LogError::LineTooLong { seq: 0, kind: "run", .. }), "{e}");
    }

    #[test]
    fn half_a_last_line_is_a_cut_log() {
        let t = text();
        let cut = &t[..t.len() - 20];
        let n = cut.lines().count();
        let e = read_jsonl(cut.as_bytes()).unwrap_err();
        assert!(matches!(e, LogError::Truncated { line } if line == n - 1), "{e}");
        // Inside the text, a broken line is a parse error still.
        let broken = t.replacen("\n", "}\n", 2);
        assert!(matches!(read_jsonl(broken.as_bytes()), Err(LogError::Parse { .. })));
    }

    #[test]
    fn the_line_reader_streams_and_stops_after_an_error() {
        let t = format!("{}garbage\n{}", text(), text());
        let mut r = LineReader::new(t.as_bytes());
        let n = text().lines().count();
        for k in 1..=n {
            assert_eq!(r.next().unwrap().unwrap().0, k);
        }
        assert!(matches!(r.next(), Some(Err(LogError::Parse { line, .. })) if line == n + 1));
        assert!(r.next().is_none());
        assert_eq!(r.line(), n + 1);
    }

    #[test]
    fn files_round_trip_and_missing_files_are_named() {
        let dir = std::env::temp_dir().join(format!("runlog-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("run.jsonl");
        let lines = crate::events(&toy::header(), &toy::report()).unwrap();
        save_jsonl(&path, &lines).unwrap();
        assert_eq!(load_jsonl(&path).unwrap(), lines);
        let missing = dir.join("nope.jsonl");
        let e = load_jsonl(&missing).unwrap_err();
        assert!(matches!(e, LogError::Open { .. }) && e.is_bad_input(), "{e}");
        // The path once, the cause once, and no `source` to print it again.
        let msg = e.to_string();
        assert!(msg.starts_with(&missing.display().to_string()), "{msg}");
        assert_eq!(msg.matches("No such file").count(), 1, "{msg}");
        assert!(std::error::Error::source(&e).is_none());
        let e = save_jsonl(&dir.join("no/such/dir.jsonl"), &lines).unwrap_err();
        assert!(matches!(e, LogError::File { .. }) && !e.is_bad_input(), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
