//! The stream a problem's simulated world draws from.

/// The stream of a run's seed that the world of the problem read from
/// `source` (its file in the reference, each domain's `Problem::source`)
/// draws from: `base` (the domain's world stream, apart from the actor's
/// and the planner's) with the problem mixed in.
///
/// Why the problem enters: with the seed's stream alone, every problem run
/// with seed `s` drew the same numbers in the same order, so a table over
/// problems at seeds 1..5 saw five worlds, not five per problem. In rescue
/// the first draw of most runs is the drone's `changeAltitude` (0.8 to
/// succeed); seeds 1 to 5 all succeed there, and ours succeeded 1.000 at
/// UPOM 1000 where the reference, whose every run draws afresh, succeeds
/// 0.883. Keyed by the problem, runs of different problems draw independent
/// worlds, as the reference's do; a problem and a seed still give one run.
pub fn problem_stream(base: u64, source: &str) -> u64 {
    // FNV-1a: stable across builds and platforms (std's hasher is not
    // promised to be), so a seed means the same run everywhere.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in source.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    base ^ h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stream_is_the_base_xor_fnv1a_of_the_source() {
        // FNV-1a 64 of "a" and of "" (the published test values): the key
        // of a problem never changes with the build.
        assert_eq!(problem_stream(7, "a"), 7 ^ 0xaf63_dc4c_8601_ec8c);
        assert_eq!(problem_stream(7, ""), 7 ^ 0xcbf2_9ce4_8422_2325);
        assert_ne!(problem_stream(7, "auto/problem43"), problem_stream(7, "auto/problem47"));
    }
}
