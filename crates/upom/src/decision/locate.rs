//! Places in JSON text, for error messages: which JSON path a parse error's
//! position lies in, and where the value at a JSON path starts. A tolerant
//! scan (it stops where the text stops being JSON) over the raw text; keys
//! are taken as written, escapes and all.

/// One step of a JSON path: an object's key or an array's index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Seg<'a> {
    Key(&'a str),
    Index(usize),
}

/// Deepest nesting the scan follows (serde_json itself stops at 128).
const MAX_DEPTH: usize = 256;

/// What the scan reports to its visitor; `false` from the visitor stops it.
enum Event {
    /// A value starts at this byte.
    Start(usize),
    /// The value that started at the first byte ended before the second.
    End(usize, usize),
    /// An object's key spans these bytes (quotes included); the path
    /// passed along ends with it.
    Key(usize, usize),
}

/// Why a scan ended early.
struct Stop;

struct Scan<'a, F> {
    b: &'a [u8],
    text: &'a str,
    pos: usize,
    path: Vec<Seg<'a>>,
    visit: F,
}

impl<'a, F: FnMut(Event, &[Seg<'a>]) -> bool> Scan<'a, F> {
    fn emit(&mut self, e: Event) -> Result<(), Stop> {
        if (self.visit)(e, &self.path) {
            Ok(())
        } else {
            Err(Stop)
        }
    }

    fn ws(&mut self) {
        while self.b.get(self.pos).is_some_and(|c| c.is_ascii_whitespace()) {
            self.pos += 1;
        }
    }

    fn value(&mut self) -> Result<(), Stop> {
        self.ws();
        let start = self.pos;
        if self.path.len() > MAX_DEPTH {
            return Err(Stop);
        }
        self.emit(Event::Start(start))?;
        match self.b.get(self.pos) {
            Some(b'{') => self.object()?,
            Some(b'[') => self.array()?,
            Some(b'"') => {
                self.string()?;
            }
            Some(_) => {
                // A number or a literal, taken loosely (NaN included).
                let n = self.b[self.pos..]
                    .iter()
                    .take_while(|c| c.is_ascii_alphanumeric() || b"+-.".contains(c))
                    .count();
                if n == 0 {
                    return Err(Stop);
                }
                self.pos += n;
            }
            None => return Err(Stop),
        }
        self.emit(Event::End(start, self.pos))
    }

    /// A string; its contents between the quotes.
    fn string(&mut self) -> Result<&'a str, Stop> {
        let start = self.pos + 1;
        let mut i = start;
        while let Some(&c) = self.b.get(i) {
            match c {
                b'\\' => i += 2,
                b'"' => {
                    self.pos = i + 1;
                    return self.text.get(start..i).ok_or(Stop);
                }
                _ => i += 1,
            }
        }
        self.pos = self.b.len();
        Err(Stop)
    }

    fn object(&mut self) -> Result<(), Stop> {
        self.pos += 1;
        self.ws();
        if self.b.get(self.pos) == Some(&b'}') {
            self.pos += 1;
            return Ok(());
        }
        loop {
            self.ws();
            if self.b.get(self.pos) != Some(&b'"') {
                return Err(Stop);
            }
            let key_start = self.pos;
            let key = self.string()?;
            self.path.push(Seg::Key(key));
            self.emit(Event::Key(key_start, self.pos))?;
            self.ws();
            if self.b.get(self.pos) != Some(&b':') {
                return Err(Stop);
            }
            self.pos += 1;
            self.value()?;
            self.path.pop();
            if self.close(b'}')? {
                return Ok(());
            }
        }
    }

    fn array(&mut self) -> Result<(), Stop> {
        self.pos += 1;
        self.ws();
        if self.b.get(self.pos) == Some(&b']') {
            self.pos += 1;
            return Ok(());
        }
        for i in 0.. {
            self.path.push(Seg::Index(i));
            self.value()?;
            self.path.pop();
            if self.close(b']')? {
                break;
            }
        }
        Ok(())
    }

    /// After a member: `,` (more follow) or the closing bracket (done).
    fn close(&mut self, bracket: u8) -> Result<bool, Stop> {
        self.ws();
        match self.b.get(self.pos) {
            Some(b',') => {
                self.pos += 1;
                Ok(false)
            }
            Some(&c) if c == bracket => {
                self.pos += 1;
                Ok(true)
            }
            _ => Err(Stop),
        }
    }
}

/// Scan `text`, reporting to `visit`.
fn scan<'a>(text: &'a str, visit: impl FnMut(Event, &[Seg<'a>]) -> bool) {
    let mut s = Scan { b: text.as_bytes(), text, pos: 0, path: Vec::new(), visit };
    let _ = s.value();
}

fn render(path: &[Seg<'_>]) -> String {
    let mut out = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) if out.is_empty() => out.push_str(k),
            Seg::Key(k) => {
                out.push('.');
                out.push_str(k);
            }
            Seg::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// `record.entries[6].on` as path steps.
fn parse_path(path: &str) -> Vec<Seg<'_>> {
    let mut out = Vec::new();
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let (key, rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !key.is_empty() {
            out.push(Seg::Key(key));
        }
        for index in rest.split('[').filter(|p| !p.is_empty()) {
            match index.trim_end_matches(']').parse() {
                Ok(i) => out.push(Seg::Index(i)),
                Err(_) => return out,
            }
        }
    }
    out
}

/// The JSON path of the innermost value (or key) around a parse error that
/// serde_json reports at byte `offset` (it counts the bytes it consumed, so
/// the last one is at `offset - 1`, and a value it only peeked at starts at
/// `offset`); empty for the whole text.
pub fn path_at<'a>(text: &'a str, offset: usize) -> String {
    let last = offset.saturating_sub(1);
    let covers = |start: usize, end: usize| (start <= last && last < end) || start == offset;
    let mut best: Option<Vec<Seg<'a>>> = None;
    let mut keep = |path: Vec<Seg<'a>>| {
        if best.as_ref().is_none_or(|b| path.len() > b.len()) {
            best = Some(path);
        }
    };
    // Values still open where the scan stopped, with their starts.
    let mut open: Vec<(usize, Vec<Seg<'a>>)> = Vec::new();
    scan(text, |e, path| match e {
        Event::Start(p) if p > offset => false,
        Event::Start(p) => {
            open.push((p, path.to_vec()));
            true
        }
        Event::End(start, end) => {
            open.pop();
            if covers(start, end) {
                keep(path.to_vec());
            }
            true
        }
        Event::Key(start, end) => {
            if covers(start, end) {
                keep(path.to_vec());
            }
            true
        }
    });
    // An unfinished value spans to the end of the text.
    for (start, path) in open {
        if covers(start, usize::MAX) {
            keep(path);
        }
    }
    best.map(|p| render(&p)).unwrap_or_default()
}

/// The byte where the value at JSON `path` starts, or, when the text has
/// no such value, where the deepest value on the way to it starts.
pub(crate) fn offset_of(text: &str, path: &str) -> usize {
    let target = parse_path(path);
    let (mut best, mut depth) = (0, 0);
    scan(text, |e, at| {
        if let Event::Start(p) = e {
            if at.len() >= depth && target.starts_with(at) {
                (best, depth) = (p, at.len());
                return at.len() < target.len();
            }
        }
        true
    });
    best
}

/// 1-based line and column (in characters) of byte `offset`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset.min(text.len())).unwrap_or(text);
    let line = 1 + before.matches('\n').count();
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, 1 + before[line_start..].chars().count())
}

/// The byte offset of serde_json's 1-based `line` and byte `column`.
pub(crate) fn offset_at(text: &str, line: usize, column: usize) -> usize {
    let line_start: usize =
        text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum();
    (line_start + column).min(text.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: &str = "{\"a\":\"xyz\",\n \"b\":[1, {\"c\": [true, null]}],\"d\":{\"X\":-1}}";

    fn at(text: &str, prefix: &str) -> String {
        path_at(text, prefix.len())
    }

    #[test]
    fn paths_at_the_positions_serde_json_reports() {
        // Type errors: serde_json has consumed the bad token.
        assert_eq!(at(T, "{\"a\":\"xyz\""), "a");
        assert_eq!(at(T, "{\"a\":\"xyz\",\n \"b\":[1"), "b[0]");
        assert_eq!(at(T, "{\"a\":\"xyz\",\n \"b\":[1, {\"c\": [true"), "b[1].c[0]");
        assert_eq!(
            at(T, "{\"a\":\"xyz\",\n \"b\":[1, {\"c\": [true, null]}],\"d\":{\"X\":-1"),
            "d.X"
        );
        // A value only peeked at.
        assert_eq!(at(T, "{\"a\":\"xyz\",\n \"b\":"), "b");
        // A missing field: at the end of its object.
        assert_eq!(at(T, "{\"a\":\"xyz\",\n \"b\":[1, {\"c\": [true, null]}"), "b[1]");
        // A duplicate field: at the end of its key.
        assert_eq!(at("{\"a\":1,\"a\"", "{\"a\":1,\"a\""), "a");
        // Cut short: the deepest open value.
        assert_eq!(at("{\"a\":[1,", "{\"a\":[1,"), "a[1]");
        assert_eq!(at("", ""), "");
        assert_eq!(at("{\"a\":1} x", "{\"a\":1} x"), "");
    }

    #[test]
    fn offsets_of_paths_and_their_lines() {
        let o = offset_of(T, "b[1].c[1]");
        assert_eq!(&T[o..o + 4], "null");
        assert_eq!(line_column(T, o), (2, 23));
        // The deepest value on the way when the path goes further than the text.
        let o = offset_of(T, "d.X.Y[3]");
        assert_eq!(&T[o..o + 2], "-1");
        assert_eq!(offset_of(T, "nothing"), 0);
        assert_eq!(offset_at(T, 2, 3), "{\"a\":\"xyz\",\n".len() + 3);
        assert_eq!(parse_path("a.b[2][3].c"), {
            use Seg::*;
            vec![Key("a"), Key("b"), Index(2), Index(3), Key("c")]
        });
    }

    #[test]
    fn hostile_text_ends_the_scan_quietly() {
        let deep = "[".repeat(100_000);
        assert_eq!(path_at(&deep, deep.len()).matches('[').count(), MAX_DEPTH);
        for t in ["\"unterminated", "{\"a\" 1}", "{\"a\":}", "[1 2]", "\\", "{\"\\"] {
            let _ = path_at(t, t.len());
            let _ = offset_of(t, "a[0]");
        }
    }
}
