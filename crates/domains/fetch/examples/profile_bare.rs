//! Run N rollouts of the bare loop ([`domain_fetch::BareLoop`]) on the
//! fetch benchmark decision ([`domain_fetch::bench`]): the floor of the
//! engine's cost per rollout, the program to run under a profiler beside
//! `examples/profile_engine.rs`.
//!
//! ```sh
//! cargo build --release -p domain-fetch --example profile_bare
//! valgrind --tool=callgrind ./target/release/examples/profile_bare 2000
//! ```

use domain_fetch::bench::BenchDecision;
use opmodel::Rng;
use std::error::Error;

fn main() -> Result<(), Box<dyn Error>> {
    let arg = std::env::args().nth(1).unwrap_or_else(|| "10000".to_string());
    let rollouts: u32 = arg.parse().map_err(|e| format!("rollouts `{arg}`: {e}"))?;
    let b = BenchDecision::new()?;
    let settings = BenchDecision::settings(rollouts, 1);
    let mut bare = b.bare_loop(&settings)?;
    // The planner's first worker draws from this stream too.
    let mut rng = Rng::stream(settings.seed, 0);
    let (mut sum, mut commands) = (0.0, 0u64);
    let t = std::time::Instant::now();
    for _ in 0..rollouts {
        sum += bare.rollout(&mut rng);
        commands += u64::from(bare.commands());
    }
    let secs = t.elapsed().as_secs_f64();
    println!(
        "{rollouts} rollouts in {secs:.3} s ({:.0} per second), mean utility {:.5}, {:.2} commands per rollout",
        f64::from(rollouts) / secs,
        sum / f64::from(rollouts),
        commands as f64 / f64::from(rollouts)
    );
    Ok(())
}
