//! The README's picture of the lab: runs trial 1.1 on the simulated
//! Mobipick, writes its MCAP export, and draws the recorded scene at the
//! robot's first table perception after its exploration tour (or at the
//! time given), as the project draws it without Foxglove.
//!
//! `cargo run --release -p mobipick-foxglove --example scene_picture -- OUT.png [T|auto [WxH]]`

use mobipick::{Command, Scenario};
use mobipick_foxglove::render::{self, View};
use mobipick_foxglove::{save_mcap, Truth, TruthLog};
use rae::Platform;
use runlog::{Event, LogLine, RunHeader};
use std::path::{Path, PathBuf};

/// The commands a run sent: time and command.
fn commands(lines: &[LogLine]) -> Vec<(f64, Command)> {
    lines
        .iter()
        .filter_map(|l| match &l.event {
            Event::CommandDispatched { command, .. } => {
                serde_json::from_value::<Command>(command.clone()).ok().map(|c| (l.t, c))
            }
            _ => None,
        })
        .collect()
}

/// The first table perception after the exploration tour: the tour
/// perceives each table once, so the first perception of a table seen
/// before.
fn after_tour(cmds: &[(f64, Command)]) -> Option<f64> {
    let mut seen = Vec::new();
    for &(t, c) in cmds {
        if let Command::PerceiveTable(_, tb, ..) = c {
            if seen.contains(&tb) {
                return Some(t);
            }
            seen.push(tb);
        }
    }
    None
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(args.next().ok_or("usage: scene_picture OUT.png [T]")?);
    let at: Option<f64> = args.next().filter(|a| a != "auto").map(|a| a.parse()).transpose()?;
    let (w, h) = match args.next() {
        Some(s) => {
            let (w, h) = s.split_once('x').ok_or("the size is WIDTHxHEIGHT")?;
            (w.parse()?, h.parse()?)
        }
        None => render::PICTURE_SIZE,
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = Scenario::load(&root.join("scenarios/1.1-box-used.toml"))?;
    let mut truth = TruthLog::default();
    let run = simrobot::run_observed(&sc, &simrobot::RunOptions::default(), &mut |a| {
        truth.note(a.platform().now().0, Truth::of(&a.platform().world))
    })?;
    let header = RunHeader {
        trial: sc.trial.clone(),
        name: sc.name.clone(),
        seed: run.result.seed,
        domain: "mobipick".into(),
        ..Default::default()
    };
    let lines = runlog::events(&header, &run.report)?;
    let cmds = commands(&lines);
    for (t, c) in cmds.iter().filter(|(_, c)| matches!(c, Command::PerceiveTable(..))) {
        eprintln!("{t:8.2} s  {c:?}");
    }
    let t = match at {
        Some(t) => t,
        None => after_tour(&cmds).ok_or("the run never perceived a table twice")?,
    };
    let mcap = std::env::temp_dir().join(format!("scene_picture-{}.mcap", std::process::id()));
    save_mcap(&mcap, &sc, &lines, &[], Some(&truth))?;
    let bytes = std::fs::read(&mcap)?;
    std::fs::remove_file(&mcap)?;
    let scene = render::scene_at(&bytes, Some(t))?;
    // From the south-south-east: the robot, at table_2 then, in front.
    let view = View { azimuth_deg: 295.0, elevation_deg: 40.0, ..View::default() };
    render::draw_scene_from(&scene, &view, &out, w, h)?;
    eprintln!("the scene at {t:.2} s: {}", out.display());
    Ok(())
}
