//! Outputs never overwrite inputs: before a run writes its log and MCAP,
//! every output is compared with every input and with the other outputs,
//! as files (device and inode, through symlinks and hard links), not as
//! path strings. An output that does not exist yet is compared by its
//! folder's identity and its file name.

use rae_cli::exit::BadInput;
use std::ffi::OsString;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// What a path names, as a file system sees it.
#[derive(Clone, PartialEq, Eq, Debug)]
enum FileId {
    /// An existing file (symlinks followed).
    Inode { dev: u64, ino: u64 },
    /// A file still to be made: its folder's identity and its name.
    Named { dev: u64, ino: u64, name: OsString },
    /// Neither the file nor its folder exists: the path made absolute
    /// (creating it will fail anyway).
    Path(PathBuf),
}

fn file_id(path: &Path) -> FileId {
    if let Ok(m) = std::fs::metadata(path) {
        return FileId::Inode { dev: m.dev(), ino: m.ino() };
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match (std::fs::metadata(parent), path.file_name()) {
        (Ok(m), Some(name)) => FileId::Named { dev: m.dev(), ino: m.ino(), name: name.into() },
        _ => FileId::Path(std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())),
    }
}

/// A file a command reads or writes.
pub struct Role<'a> {
    /// The path as given (or made, for a trial's log).
    pub path: &'a Path,
    /// Its flag (`--log`, `--mcap`), or `scenario` for an input.
    pub flag: &'static str,
    /// The trial it is for, when one command runs several.
    pub trial: Option<&'a str>,
}

impl Role<'_> {
    fn name(&self) -> String {
        match self.trial {
            Some(t) => format!("{} of trial {t:?} ({})", self.flag, self.path.display()),
            None => format!("{} ({})", self.flag, self.path.display()),
        }
    }
}

/// Refuse (bad input, exit 2) when an output is an input or another
/// output, naming both.
pub fn check(inputs: &[Role<'_>], outputs: &[Role<'_>]) -> Result<(), BadInput> {
    let ins: Vec<FileId> = inputs.iter().map(|r| file_id(r.path)).collect();
    let outs: Vec<FileId> = outputs.iter().map(|r| file_id(r.path)).collect();
    for (k, (o, id)) in outputs.iter().zip(&outs).enumerate() {
        if let Some(j) = ins.iter().position(|i| i == id) {
            return Err(BadInput(format!(
                "{} is the scenario {}: an output never overwrites an input",
                o.name(),
                inputs[j].path.display()
            )));
        }
        if let Some(j) = outs[..k].iter().position(|p| p == id) {
            let first = &outputs[j];
            let why = if first.flag == o.flag {
                "would write one log: give the trials distinct ids (the file name keeps \
                 only ASCII letters, digits, `.`, `_` and `-` of an id)"
            } else {
                "are one file: --log and --mcap are one file, give each its own"
            };
            return Err(BadInput(format!("{} and {} {why}", first.name(), o.name())));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_compared_by_identity() {
        let d = std::env::temp_dir().join(format!("rae-clash-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let a = d.join("a");
        std::fs::write(&a, "x").unwrap();
        assert_eq!(file_id(&a), file_id(&d.join(".").join("a")));
        assert_eq!(
            file_id(&d.join("new")),
            file_id(&d.join("..").join(d.file_name().unwrap()).join("new"))
        );
        assert_ne!(file_id(&a), file_id(&d.join("new")));
        let role = |path, flag| Role { path, flag, trial: None };
        let (b, c, dot_a) = (d.join("b"), d.join("./b"), d.join("./a"));
        let e = check(&[role(&a, "scenario")], &[role(&dot_a, "--log")]).unwrap_err();
        assert!(e.0.contains("is the scenario"), "{e}");
        assert!(check(&[role(&a, "scenario")], &[role(&b, "--log")]).is_ok());
        let e = check(&[], &[role(&b, "--log"), role(&c, "--mcap")]).unwrap_err();
        assert!(e.0.contains("--log and --mcap are one file"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
