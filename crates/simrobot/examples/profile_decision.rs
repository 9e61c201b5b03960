//! Plan the benchmark decision (trial 1.1's first collection decision) once
//! with N rollouts on one thread, with the scenario's settings or another
//! tree expansion: the program to run under a profiler.
//!
//! ```sh
//! cargo build --release -p simrobot --example profile_decision
//! valgrind --tool=callgrind ./target/release/examples/profile_decision 2000 [one|all]
//! ```

use mobipick::{Mobipick, Scenario};
use std::error::Error;
use std::path::PathBuf;
use upom::Decision;

fn main() -> Result<(), Box<dyn Error>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = Scenario::load(&root.join("scenarios/1.1-box-used.toml"))?;
    let dec: Decision<Mobipick> =
        Decision::load_for(&sc.domain(), &root.join("benches/data/decision-1.1.json"))?;
    let arg = std::env::args().nth(1).unwrap_or_else(|| "10000".to_string());
    let rollouts: u32 = arg.parse().map_err(|e| format!("rollouts `{arg}`: {e}"))?;
    let mut settings = simrobot::bench::settings_of(&sc, rollouts, 1);
    match std::env::args().nth(2).as_deref() {
        None => {}
        Some("one") => settings.expansion = upom::Expansion::One,
        Some("all") => settings.expansion = upom::Expansion::All,
        Some(other) => return Err(format!("expansion `{other}`: say one or all").into()),
    }
    let t = std::time::Instant::now();
    let answer = upom::plan(&sc.domain(), &sc.utility(), &dec, &settings)?;
    let secs = t.elapsed().as_secs_f64();
    println!(
        "{rollouts} rollouts in {secs:.3} s ({:.0} per second), {} tree nodes",
        f64::from(rollouts) / secs,
        answer.tree_nodes
    );
    Ok(())
}
