//! The wire types of `rae_ros2::msgs` against the interface files they
//! encode: every field's name, type and order (CDR is positional), into the
//! nested standard messages as the ROS 2 wheels' share folders define them
//! (the env of `ros2/env.sh`), and the constants the Rust side mirrors.
//! Either side edited alone fails here.

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration as StdDuration, Instant};

use rae_ros2::idl::{self, Kind, PackageDirs, Resolver, Value};
use rae_ros2::layout::{layout_of, type_of, Checker, LayoutError, StructLayout};
use rae_ros2::msgs::*;

/// Bound on `ros2/env.sh`: a first build (pip + colcon) takes minutes, and it
/// may first wait for a concurrent build's lock (its own limit is 1200 s).
const ENV_TIMEOUT: StdDuration = StdDuration::from_secs(2700);

fn repo() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    dir.canonicalize().unwrap_or(dir)
}

/// The source packages: their files are the ones the Rust types must match.
fn source_packages() -> Vec<(String, PathBuf)> {
    let ros2 = repo().join("ros2");
    vec![
        ("rae_interfaces".to_string(), ros2.join("rae_interfaces")),
        ("nav2_msgs".to_string(), ros2.join("test/nav2_msgs")),
    ]
}

/// Runs `ros2/env.sh --print-env` (bounded) and returns its install
/// prefixes (`AMENT_PREFIX_PATH`), or why that failed.
fn run_env_sh() -> Result<Vec<PathBuf>, String> {
    let script = repo().join("ros2/env.sh");
    if !script.is_file() {
        return Err(format!("{} is missing", script.display()));
    }
    let mut cmd = Command::new(&script);
    cmd.arg("--print-env").stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
    // Its own process group, so that a timeout stops pip/colcon as well.
    std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
    let mut child = cmd.spawn().map_err(|e| format!("cannot run {}: {e}", script.display()))?;
    let drain = |r: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut s = String::new();
            if let Some(mut r) = r {
                let _ = r.read_to_string(&mut s);
            }
            s
        })
    };
    let out = drain(child.stdout.take().map(|r| Box::new(r) as Box<dyn Read + Send>));
    let err = drain(child.stderr.take().map(|r| Box::new(r) as Box<dyn Read + Send>));
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if start.elapsed() < ENV_TIMEOUT => {
                std::thread::sleep(StdDuration::from_millis(200))
            }
            Ok(None) | Err(_) => {
                let group = format!("-{}", child.id());
                let _ = Command::new("kill").args(["-TERM", "--", &group]).status();
                let _ = child.wait();
                return Err(format!("{} took over {ENV_TIMEOUT:?}; stopped", script.display()));
            }
        }
    };
    let (out, err) = (out.join().unwrap_or_default(), err.join().unwrap_or_default());
    if !status.success() {
        return Err(format!("{} --print-env failed ({status}):\n{err}", script.display()));
    }
    let prefixes: Vec<PathBuf> = out
        .lines()
        .find_map(|l| l.strip_prefix("AMENT_PREFIX_PATH="))
        .unwrap_or("")
        .split(':')
        .filter(|p| !p.is_empty())
        .map(PathBuf::from)
        .collect();
    if prefixes.is_empty() {
        return Err(format!("{} printed no AMENT_PREFIX_PATH:\n{out}", script.display()));
    }
    eprintln!("ROS 2 env ({:.1} s): prefixes {prefixes:?}", start.elapsed().as_secs_f64());
    Ok(prefixes)
}

/// Source packages first, then the env's prefixes for the standard ones.
/// Panics (fails the test) if `ros2/env.sh` fails: without it the nested
/// standard messages cannot be checked against their real definitions.
fn resolver() -> PackageDirs {
    static PREFIXES: OnceLock<Result<Vec<PathBuf>, String>> = OnceLock::new();
    match PREFIXES.get_or_init(run_env_sh) {
        Ok(prefixes) => PackageDirs { packages: source_packages(), prefixes: prefixes.clone() },
        Err(e) => panic!("the ROS 2 env is needed for the standard messages' layouts: {e}"),
    }
}

/// One element per `Vec`, so that the element types are seen.
fn one<T: Default>() -> Vec<T> {
    vec![T::default()]
}

/// `(package, kind, type name, part, Rust layout)`.
type Case = (&'static str, Kind, &'static str, usize, Result<StructLayout, LayoutError>);

/// Every wire type with the interface part it encodes.
fn cases() -> Vec<Case> {
    use Kind::{Action, Msg, Srv};
    let (rae, nav2) = ("rae_interfaces", "nav2_msgs");
    let run_task_feedback = RunTaskFeedback { stack: one(), ..Default::default() };
    vec![
        (rae, Action, "RunTask", 0, layout_of(&RunTaskGoal::default())),
        (rae, Action, "RunTask", 1, layout_of(&RunTaskResult::default())),
        (rae, Action, "RunTask", 2, layout_of(&run_task_feedback)),
        (rae, Action, "Command", 0, layout_of(&CommandGoal::default())),
        (rae, Action, "Command", 1, layout_of(&CommandResult::default())),
        (rae, Action, "Command", 2, layout_of(&CommandFeedback::default())),
        (rae, Msg, "EStop", 0, layout_of(&EStop::default())),
        (rae, Msg, "ObjectSighting", 0, layout_of(&ObjectSighting::default())),
        (rae, Msg, "Event", 0, layout_of(&Event::default())),
        (rae, Msg, "Progress", 0, layout_of(&Progress { stack: one(), ..Default::default() })),
        (rae, Srv, "SetPaused", 0, layout_of(&SetPausedRequest::default())),
        (rae, Srv, "SetPaused", 1, layout_of(&SetPausedResponse::default())),
        (nav2, Action, "NavigateToPose", 0, layout_of(&NavigateToPoseGoal::default())),
        (nav2, Action, "NavigateToPose", 1, layout_of(&NavigateToPoseResult::default())),
        (nav2, Action, "NavigateToPose", 2, layout_of(&NavigateToPoseFeedback::default())),
    ]
}

/// Checks the file constant named like the Rust integer constant `$c`.
macro_rules! check_int_constant {
    ($checker:expr, $iface:expr, $part:expr, $c:expr) => {
        let ty = type_of(&$c).expect("an integer constant has a layout");
        let name = stringify!($c).replace(' ', "");
        $checker.check_constant(&$iface, $part, &name, &ty, &Value::Int(i128::from($c)));
    };
}

#[test]
fn wire_types_match_interface_files() {
    let resolver = resolver();
    let mut checker = Checker::new(&resolver);
    let mut problems = vec![];
    for (package, kind, name, part, rust) in cases() {
        let rust = match rust {
            Ok(r) => r,
            Err(e) => {
                problems.push(format!("{name}.{} part {part}: Rust sample: {e}", kind.extension()));
                continue;
            }
        };
        match resolver.interface(package, kind, name) {
            Ok(iface) => checker.check(&iface, part, &rust),
            Err(e) => problems.push(e.to_string()),
        }
    }
    match resolver.interface("rae_interfaces", Kind::Msg, "ObjectSighting") {
        Ok(i) => {
            check_int_constant!(checker, i, 0, ObjectSighting::SEEN);
            check_int_constant!(checker, i, 0, ObjectSighting::MOVED);
        }
        Err(e) => problems.push(e.to_string()),
    }
    match resolver.interface("nav2_msgs", Kind::Action, "NavigateToPose") {
        Ok(i) => {
            check_int_constant!(checker, i, 1, NavigateToPoseResult::NONE);
            check_int_constant!(checker, i, 1, NavigateToPoseResult::UNKNOWN);
            check_int_constant!(checker, i, 1, NavigateToPoseResult::TIMEOUT);
        }
        Err(e) => problems.push(e.to_string()),
    }
    problems.extend(checker.mismatches().iter().cloned());

    // Every struct of msgs.rs must have been compared (the standard ones
    // through the fields that use them), so a new wire type needs a case.
    let msgs = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/msgs.rs");
    let source = std::fs::read_to_string(&msgs).unwrap_or_else(|e| panic!("{msgs:?}: {e}"));
    let declared: BTreeSet<&str> = source
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("pub struct "))
        .filter_map(|rest| rest.split(|c: char| !c.is_alphanumeric() && c != '_').next())
        .collect();
    assert!(declared.len() >= 20, "found only {declared:?} in {msgs:?}");
    for s in declared.difference(checker.structs()) {
        problems.push(format!("msgs.rs struct {s} is compared with no interface file"));
    }
    for std_pkg in ["builtin_interfaces", "std_msgs", "geometry_msgs"] {
        eprintln!("{std_pkg}: {:?}", resolver.dir(std_pkg));
    }
    assert!(
        problems.is_empty(),
        "{} layout mismatch(es):\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn every_interface_part_has_a_rust_type() {
    let covered: BTreeSet<(String, String, usize)> = cases()
        .into_iter()
        .map(|(pkg, kind, name, part, _)| {
            (pkg.into(), format!("{name}.{}", kind.extension()), part)
        })
        .collect();
    let (mut found, mut unparsed) = (BTreeSet::new(), BTreeSet::new());
    let mut problems = vec![];
    for (pkg, dir) in source_packages() {
        for sub in ["msg", "srv", "action"] {
            let Ok(entries) = std::fs::read_dir(dir.join(sub)) else { continue };
            for path in entries.filter_map(|e| e.ok().map(|e| e.path())) {
                let file = path.file_name().and_then(|f| f.to_str()).unwrap_or("").to_string();
                match idl::parse_file(&path) {
                    Ok(iface) => {
                        found.extend((0..iface.parts.len()).map(|i| (pkg.clone(), file.clone(), i)))
                    }
                    Err(e) => {
                        problems.push(e.to_string());
                        unparsed.insert((pkg.clone(), file));
                    }
                }
            }
        }
    }
    for (pkg, file, part) in found.difference(&covered) {
        problems.push(format!("{pkg}/{file} part {part} has no Rust type in this test's cases"));
    }
    let missing =
        covered.difference(&found).filter(|(p, f, _)| !unparsed.contains(&(p.clone(), f.clone())));
    for (pkg, file, part) in missing {
        problems
            .push(format!("this test's cases name {pkg}/{file} part {part}, which no file has"));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The parser reads every interface file the env's packages install (the
/// standard ones included), as rosidl did when it built them.
#[test]
fn parser_reads_every_interface_file_of_the_env() {
    let mut files = 0;
    let mut problems = vec![];
    for prefix in &resolver().prefixes {
        let Ok(packages) = std::fs::read_dir(prefix.join("share")) else { continue };
        for package in packages.filter_map(|e| e.ok().map(|e| e.path())) {
            for sub in ["msg", "srv", "action"] {
                let Ok(entries) = std::fs::read_dir(package.join(sub)) else { continue };
                for path in entries.filter_map(|e| e.ok().map(|e| e.path())) {
                    if Kind::of(&path).is_some() {
                        files += 1;
                        if let Err(e) = idl::parse_file(&path) {
                            problems.push(e.to_string());
                        }
                    }
                }
            }
        }
    }
    eprintln!("parsed {files} interface files of the env");
    assert!(files >= 50, "only {files} interface files in the env's share folders");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
