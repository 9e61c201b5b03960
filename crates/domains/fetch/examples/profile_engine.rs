//! Plan the fetch benchmark decision ([`domain_fetch::bench`]) once with N
//! rollouts on one thread: the engine's side of the bare-loop comparison,
//! the program to run under a profiler. `tree` (the default) is the
//! planner as it runs; `flat` gives it a tree of one node, so that its
//! rollouts are the bare loop's, draw for draw (`examples/profile_bare.rs`).
//!
//! ```sh
//! cargo build --release -p domain-fetch --example profile_engine
//! valgrind --tool=callgrind ./target/release/examples/profile_engine 2000 [tree|flat]
//! ```

use domain_fetch::bench::BenchDecision;
use std::error::Error;

fn main() -> Result<(), Box<dyn Error>> {
    let arg = std::env::args().nth(1).unwrap_or_else(|| "10000".to_string());
    let rollouts: u32 = arg.parse().map_err(|e| format!("rollouts `{arg}`: {e}"))?;
    let settings = match std::env::args().nth(2).as_deref() {
        None | Some("tree") => BenchDecision::settings(rollouts, 1),
        Some("flat") => BenchDecision::flat_settings(rollouts, 1),
        Some(other) => return Err(format!("`{other}`: say tree or flat").into()),
    };
    let b = BenchDecision::new()?;
    let t = std::time::Instant::now();
    let answer = upom::plan(&b.domain, &b.utility, &b.decision, &settings)?;
    let secs = t.elapsed().as_secs_f64();
    let qs: Vec<String> = answer.candidates.iter().map(|c| format!("{:.5}", c.q)).collect();
    println!(
        "{rollouts} rollouts in {secs:.3} s ({:.0} per second), {} tree nodes, Q {}",
        f64::from(rollouts) / secs,
        answer.tree_nodes,
        qs.join(" ")
    );
    Ok(())
}
