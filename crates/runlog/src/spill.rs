//! A run's recorded rollouts, kept in a temporary file while the run goes
//! on, so that a log can be written without holding them in memory: the
//! actor hands each decision's rollouts to [`Spill::push`] (through its
//! rollout sink), and the writer reads them back decision by decision.

use crate::LogError;
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{self, BufReader, BufWriter, Read, Seek, SeekFrom, Write};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use upom::{RolloutEnd, RolloutRecord};

/// Bytes of one rollout in the file: worker, choice, signature, utility
/// (little-endian) and the end as one byte.
const RECORD: usize = 4 + 4 + 8 + 8 + 1;

/// Where one decision's rollouts lie in the file.
#[derive(Clone, Copy, Debug)]
struct Span {
    offset: u64,
    count: usize,
}

enum Mode {
    Writing(BufWriter<File>),
    Reading { file: BufReader<File>, at: u64 },
    Failed,
}

/// Rollouts of a run, by decision, in a temporary file (removed when the
/// spill is dropped; on Unix it has no name from the start).
pub struct Spill {
    mode: Mode,
    spans: BTreeMap<usize, Span>,
    end: u64,
    error: Option<io::Error>,
    path: Option<PathBuf>,
}

impl Spill {
    /// A new, empty spill in the system's temporary folder.
    pub fn new() -> Result<Spill, LogError> {
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let path = std::env::temp_dir().join(format!(
            "runlog-rollouts-{}-{}.bin",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|cause| LogError::File { path: path.clone(), cause })?;
        // Where an open file can lose its name, it does at once: nothing is
        // left behind even if the process is killed.
        let path = std::fs::remove_file(&path).is_err().then_some(path);
        Ok(Spill {
            mode: Mode::Writing(BufWriter::with_capacity(1 << 16, file)),
            spans: BTreeMap::new(),
            end: 0,
            error: None,
            path,
        })
    }

    /// Keep decision `decision`'s rollouts. It cannot fail: the first I/O
    /// error is kept and reported by [`Spill::check`] and every read
    /// (a rollout sink has no way to fail).
    pub fn push(&mut self, decision: usize, records: &[RolloutRecord]) {
        if self.error.is_some() {
            return;
        }
        let Mode::Writing(out) = &mut self.mode else {
            self.error = Some(io::Error::other("rollouts pushed after reading began"));
            return;
        };
        let mut buf = [0u8; RECORD];
        for r in records {
            buf[0..4].copy_from_slice(&r.worker.to_le_bytes());
            buf[4..8].copy_from_slice(&r.choice.to_le_bytes());
            buf[8..16].copy_from_slice(&r.signature.to_le_bytes());
            buf[16..24].copy_from_slice(&r.utility.to_bits().to_le_bytes());
            buf[24] = end_code(r.end);
            if let Err(e) = out.write_all(&buf) {
                self.error = Some(e);
                return;
            }
        }
        if self.spans.insert(decision, Span { offset: self.end, count: records.len() }).is_some() {
            self.error = Some(io::Error::other(format!("decision {decision} pushed twice")));
        }
        self.end += (records.len() * RECORD) as u64;
    }

    /// The first error met so far, if any (it stays: later calls fail too).
    pub fn check(&self) -> Result<(), LogError> {
        match &self.error {
            Some(e) => Err(LogError::Spill(io::Error::new(e.kind(), e.to_string()))),
            None => Ok(()),
        }
    }

    /// How many rollouts decision `decision` has here, if it was pushed.
    pub fn count(&self, decision: usize) -> Option<usize> {
        self.spans.get(&decision).map(|s| s.count)
    }

    /// Call `f` on each of decision `decision`'s rollouts, in order (none
    /// if it was not pushed).
    pub fn for_each(
        &mut self,
        decision: usize,
        f: &mut dyn FnMut(RolloutRecord) -> Result<(), LogError>,
    ) -> Result<(), LogError> {
        self.check()?;
        let Some(span) = self.spans.get(&decision).copied() else { return Ok(()) };
        match self.read_span(span, f) {
            Ok(done) => done,
            Err(e) => Err(self.fail(e)),
        }
    }

    /// Read one span: I/O errors outside, the callback's inside.
    fn read_span(
        &mut self,
        span: Span,
        f: &mut dyn FnMut(RolloutRecord) -> Result<(), LogError>,
    ) -> io::Result<Result<(), LogError>> {
        let (file, at) = self.reader()?;
        if *at != span.offset {
            file.seek(SeekFrom::Start(span.offset))?;
            *at = span.offset;
        }
        let mut buf = [0u8; RECORD];
        for _ in 0..span.count {
            file.read_exact(&mut buf)?;
            *at += RECORD as u64;
            if let Err(e) = f(decode(&buf)?) {
                return Ok(Err(e));
            }
        }
        Ok(Ok(()))
    }

    /// The file, ready for reading (writing ends at the first read).
    fn reader(&mut self) -> io::Result<(&mut BufReader<File>, &mut u64)> {
        if let Mode::Writing(_) = self.mode {
            let Mode::Writing(out) = std::mem::replace(&mut self.mode, Mode::Failed) else {
                unreachable!("matched just above")
            };
            let mut file = out.into_inner().map_err(io::IntoInnerError::into_error)?;
            file.seek(SeekFrom::Start(0))?;
            self.mode = Mode::Reading { file: BufReader::with_capacity(1 << 16, file), at: 0 };
        }
        match &mut self.mode {
            Mode::Reading { file, at } => Ok((file, at)),
            _ => Err(io::Error::other("the file failed before")),
        }
    }

    /// Keep `e` as the spill's error and return it.
    fn fail(&mut self, e: io::Error) -> LogError {
        let out = LogError::Spill(io::Error::new(e.kind(), e.to_string()));
        self.error.get_or_insert(e);
        self.mode = Mode::Failed;
        out
    }
}

impl Drop for Spill {
    fn drop(&mut self) {
        self.mode = Mode::Failed; // closes the file first
        if let Some(path) = &self.path {
            let _ = std::fs::remove_file(path);
        }
    }
}

fn end_code(end: RolloutEnd) -> u8 {
    match end {
        RolloutEnd::Success => 0,
        RolloutEnd::Failure => 1,
        RolloutEnd::DepthCut => 2,
        RolloutEnd::TimeLimit => 3,
        RolloutEnd::StepBudget => 4,
    }
}

fn decode(buf: &[u8; RECORD]) -> io::Result<RolloutRecord> {
    let u32_at = |k: usize| u32::from_le_bytes([buf[k], buf[k + 1], buf[k + 2], buf[k + 3]]);
    let u64_at = |k: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&buf[k..k + 8]);
        u64::from_le_bytes(b)
    };
    let end = match buf[24] {
        0 => RolloutEnd::Success,
        1 => RolloutEnd::Failure,
        2 => RolloutEnd::DepthCut,
        3 => RolloutEnd::TimeLimit,
        4 => RolloutEnd::StepBudget,
        other => return Err(io::Error::other(format!("bad rollout end code {other}"))),
    };
    Ok(RolloutRecord {
        worker: u32_at(0),
        choice: u32_at(4),
        signature: u64_at(8),
        utility: f64::from_bits(u64_at(16)),
        end,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(k: u32) -> RolloutRecord {
        let ends = [
            RolloutEnd::Success,
            RolloutEnd::Failure,
            RolloutEnd::DepthCut,
            RolloutEnd::TimeLimit,
            RolloutEnd::StepBudget,
        ];
        RolloutRecord {
            worker: k % 3,
            choice: k % 7,
            signature: u64::MAX - u64::from(k),
            utility: f64::from(k) / 3.0 - 1.0,
            end: ends[k as usize % ends.len()],
        }
    }

    fn read(s: &mut Spill, d: usize) -> Vec<RolloutRecord> {
        let mut out = Vec::new();
        s.for_each(d, &mut |r| {
            out.push(r);
            Ok(())
        })
        .unwrap();
        out
    }

    #[test]
    fn rollouts_come_back_by_decision_in_any_order() {
        let mut s = Spill::new().unwrap();
        let a: Vec<_> = (0..1000).map(rec).collect();
        let b: Vec<_> = (1000..1010).map(rec).collect();
        s.push(0, &a);
        s.push(1, &[]);
        s.push(2, &b);
        s.check().unwrap();
        assert_eq!(
            (s.count(0), s.count(1), s.count(2), s.count(3)),
            (Some(1000), Some(0), Some(10), None)
        );
        assert_eq!(read(&mut s, 2), b);
        assert_eq!(read(&mut s, 0), a);
        assert_eq!(read(&mut s, 0), a, "twice");
        assert!(read(&mut s, 1).is_empty() && read(&mut s, 3).is_empty());
        // NaN and infinities keep their bits.
        let mut s = Spill::new().unwrap();
        let odd: Vec<_> = [f64::NAN, f64::INFINITY, -0.0]
            .into_iter()
            .map(|utility| RolloutRecord { utility, ..rec(1) })
            .collect();
        s.push(5, &odd);
        let back = read(&mut s, 5);
        assert!(back.iter().zip(&odd).all(|(x, y)| x.utility.to_bits() == y.utility.to_bits()));
    }

    #[test]
    fn misuse_is_reported_not_ignored() {
        let mut s = Spill::new().unwrap();
        s.push(0, &[rec(1)]);
        s.push(0, &[rec(2)]);
        let e = s.check().unwrap_err();
        assert!(e.to_string().contains("decision 0 pushed twice"), "{e}");
        assert!(!e.is_bad_input());
        let mut s = Spill::new().unwrap();
        s.push(0, &[rec(1)]);
        read(&mut s, 0);
        s.push(1, &[rec(2)]);
        assert!(s.for_each(0, &mut |_| Ok(())).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn the_file_has_no_name() {
        let s = Spill::new().unwrap();
        assert!(s.path.is_none());
    }
}
