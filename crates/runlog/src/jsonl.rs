//! The JSON-lines file: one [`LogLine`] per line, UTF-8, `\n`-terminated.

use crate::event::{Event, LogLine};
use crate::{LogError, SCHEMA_VERSION};
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::Path;

/// Write `lines` as JSON lines to `out` (buffer it: one write per line).
pub fn write_jsonl<W: Write>(mut out: W, lines: &[LogLine]) -> Result<(), LogError> {
    let mut buf = Vec::with_capacity(256);
    for l in lines {
        buf.clear();
        serde_json::to_writer(&mut buf, l)
            .map_err(|source| LogError::Encode { what: format!("log line {}", l.seq), source })?;
        buf.push(b'\n');
        out.write_all(&buf).map_err(LogError::Write)?;
    }
    out.flush().map_err(LogError::Write)
}

/// Write `lines` to the file at `path` (created or truncated).
pub fn save_jsonl(path: &Path, lines: &[LogLine]) -> Result<(), LogError> {
    let file = |source| LogError::File { path: path.to_path_buf(), source };
    let f = File::create(path).map_err(file)?;
    write_jsonl(BufWriter::new(f), lines).map_err(|e| match e {
        LogError::Write(source) => file(source),
        e => e,
    })
}

/// Read a whole log, checking its header: the first line must be the `run`
/// header of [`SCHEMA_VERSION`], and no other header may follow. Blank
/// lines are skipped. Errors name the 1-based line number.
pub fn read_jsonl<R: BufRead>(input: R) -> Result<Vec<LogLine>, LogError> {
    let mut out = Vec::new();
    for item in LineReader::new(input) {
        let (line, l) = item?;
        check_header(line, out.is_empty(), &l.event)?;
        out.push(l);
    }
    if out.is_empty() {
        return Err(LogError::Empty);
    }
    Ok(out)
}

/// Read the log file at `path` (see [`read_jsonl`]).
pub fn load_jsonl(path: &Path) -> Result<Vec<LogLine>, LogError> {
    let f =
        File::open(path).map_err(|source| LogError::File { path: path.to_path_buf(), source })?;
    read_jsonl(BufReader::new(f))
}

fn check_header(line: usize, first: bool, e: &Event) -> Result<(), LogError> {
    match e {
        Event::Run { schema_version, .. } if first => {
            if *schema_version == SCHEMA_VERSION {
                Ok(())
            } else {
                Err(LogError::Version { line, found: *schema_version, supported: SCHEMA_VERSION })
            }
        }
        Event::Run { .. } => Err(LogError::Header { line, what: "a second `run` header".into() }),
        e if first => Err(LogError::Header {
            line,
            what: format!("the log must open with a `run` header, not `{}`", e.kind()),
        }),
        _ => Ok(()),
    }
}

/// Lines of a log one at a time, with their 1-based line numbers, for
/// reading a log too large to hold at once. It checks each line on its own,
/// not the header (see [`read_jsonl`]); blank lines are skipped. After an
/// error it yields nothing more.
pub struct LineReader<R> {
    input: R,
    line: usize,
    buf: String,
    failed: bool,
}

impl<R: BufRead> LineReader<R> {
    /// Read lines from `input`.
    pub fn new(input: R) -> Self {
        LineReader { input, line: 0, buf: String::new(), failed: false }
    }

    /// The number of the last line read.
    pub fn line(&self) -> usize {
        self.line
    }
}

impl<R: BufRead> Iterator for LineReader<R> {
    type Item = Result<(usize, LogLine), LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        while !self.failed {
            self.buf.clear();
            self.line += 1;
            match self.input.read_line(&mut self.buf) {
                Ok(0) => return None,
                Ok(_) if self.buf.trim().is_empty() => continue,
                Ok(_) => {
                    let line = self.line;
                    let parsed = serde_json::from_str(self.buf.trim_end_matches(['\n', '\r']));
                    self.failed = parsed.is_err();
                    return Some(
                        parsed
                            .map(|l| (line, l))
                            .map_err(|source| LogError::Parse { line, source }),
                    );
                }
                Err(source) => {
                    self.failed = true;
                    return Some(Err(LogError::Read { line: self.line, source }));
                }
            }
        }
        None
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
        assert!(t.lines().next().unwrap().contains(r#""type":"run","schema_version":1"#));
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
        assert!(e.to_string().starts_with("line 5: "), "{e}");
        // A wrong field type and an unknown `type` too.
        v[4] = r#"{"seq":4,"t":0,"type":"teleported"}"#;
        let e = read_jsonl(v.join("\n").as_bytes()).unwrap_err();
        assert!(e.to_string().starts_with("line 5: ") && e.to_string().contains("teleported"));
        v[4] = r#"{"seq":4,"t":"soon","type":"problem","problem":{"kind":"step_budget","root":0}}"#;
        assert!(matches!(
            read_jsonl(v.join("\n").as_bytes()),
            Err(LogError::Parse { line: 5, .. })
        ));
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
        let twice = format!("{t}{}\n", t.lines().next().unwrap());
        let n = t.lines().count() + 1;
        assert!(
            matches!(read_jsonl(twice.as_bytes()), Err(LogError::Header { line, .. }) if line == n)
        );
        let v2 = t.replacen(r#""schema_version":1"#, r#""schema_version":2"#, 1);
        let e = read_jsonl(v2.as_bytes()).unwrap_err();
        assert!(matches!(e, LogError::Version { line: 1, found: 2, supported: 1 }), "{e}");
    }

    #[test]
    fn invalid_utf8_is_a_read_error() {
        let mut bytes = text().into_bytes();
        let second = bytes.iter().position(|&b| b == b'\n').unwrap() + 1;
        bytes[second + 2] = 0xff;
        let e = read_jsonl(&bytes[..]).unwrap_err();
        assert!(matches!(e, LogError::Read { line: 2, .. }), "{e:?}");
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
        assert!(matches!(e, LogError::File { .. }) && e.to_string().contains("nope.jsonl"));
        let e = save_jsonl(&dir.join("no/such/dir.jsonl"), &lines).unwrap_err();
        assert!(matches!(e, LogError::File { .. }), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
