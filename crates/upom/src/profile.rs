//! What a search built: the shape of one worker's tree after a planner
//! call (nodes by depth, how many outcome children the command nodes got,
//! how deep the rollouts stayed on the tree). For finding out why two
//! settings plan apart; [`crate::plan`] does not pay for it.

use crate::tree::{Tree, NONE};
use crate::{Decision, PlanError, Settings};
use opmodel::{Domain, Utility};
use serde::Serialize;

/// The shape of a search tree (one worker's, [`profile`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TreeProfile {
    /// Rollouts run.
    pub rollouts: u32,
    /// Nodes, the root included.
    pub nodes: usize,
    /// Choice nodes (method instances chosen) at each choice depth: entry
    /// `d` counts those with `d` choices above them.
    pub choices_by_depth: Vec<usize>,
    /// Command nodes with outcome children: entry `k` counts those with
    /// `k` distinct outcome children (entry 0 unused).
    pub outcome_children: Vec<usize>,
    /// Visits (summed over the choices right below it) of every outcome
    /// node that has a sibling, largest first: how thin the statistics
    /// behind each sampled outcome are where outcomes are told apart.
    pub split_visits: Vec<u32>,
    /// For each rollout, how many choices it made on the tree (its path):
    /// entry `d` counts the rollouts whose path was `d` choices long.
    pub path_lengths: Vec<u32>,
    /// Rollouts whose one new node (under one-node expansion) was an
    /// outcome node, not a choice: past it they chose at random.
    pub expanded_at_outcome: u32,
}

/// Plan `decision` on one worker as [`crate::plan`] would (same seed,
/// settings and rollouts), and describe the tree it built.
pub fn profile<D: Domain>(
    domain: &D,
    utility: &Utility,
    decision: &Decision<D>,
    settings: &Settings,
) -> Result<TreeProfile, PlanError> {
    let one = Settings { workers: 1, ..settings.clone() };
    let (mut paths, mut at_outcome) = (Vec::new(), 0);
    let searched = crate::plan::search(domain, utility, decision, &one, &mut |sim| {
        paths.push(sim.last_path);
        at_outcome += u32::from(sim.last_expanded_outcome);
    })?;
    let sim = &searched.sim;
    let mut p = TreeProfile {
        rollouts: searched.done,
        nodes: sim.tree.node_count(),
        ..TreeProfile::default()
    };
    walk(&sim.tree, 0, 0, &mut p);
    p.split_visits.sort_unstable_by(|a, b| b.cmp(a));
    paths.sort_unstable();
    if let Some(&longest) = paths.last() {
        p.path_lengths = vec![0; longest as usize + 1];
        for d in paths {
            p.path_lengths[d as usize] += 1;
        }
    }
    p.expanded_at_outcome = at_outcome;
    Ok(p)
}

/// Count `node`'s subtree into `p`; `depth` choices lie above `node`.
fn walk<P: Eq + std::hash::Hash + Clone>(
    tree: &Tree<P>,
    node: u32,
    depth: usize,
    p: &mut TreeProfile,
) {
    let kids: Vec<u32> = tree.children(node).collect();
    let outcomes: Vec<u32> = kids
        .iter()
        .copied()
        .filter(|&c| Tree::<P>::instance_id(tree.get(c).key).is_none())
        .collect();
    if !outcomes.is_empty() {
        if p.outcome_children.len() <= outcomes.len() {
            p.outcome_children.resize(outcomes.len() + 1, 0);
        }
        p.outcome_children[outcomes.len()] += 1;
        if outcomes.len() > 1 {
            for &o in &outcomes {
                p.split_visits.push(tree.children(o).map(|c| tree.get(c).n).sum());
            }
        }
    }
    for c in kids {
        let below = if Tree::<P>::instance_id(tree.get(c).key).is_some() {
            if p.choices_by_depth.len() <= depth {
                p.choices_by_depth.resize(depth + 1, 0);
            }
            p.choices_by_depth[depth] += 1;
            depth + 1
        } else {
            depth
        };
        debug_assert_ne!(c, NONE);
        walk(tree, c, below, p);
    }
}

#[cfg(test)]
mod tests {
    use super::profile;
    use crate::exact::random::RandomTree;
    use crate::{Expansion, OutcomeKeys, Settings};

    #[test]
    fn the_profile_counts_every_rollout_and_node_of_the_tree_plan_builds() {
        let d = RandomTree::generate(3);
        let u = RandomTree::utility();
        let decision = d.decision();
        for expansion in [Expansion::One, Expansion::All] {
            let settings = Settings { expansion, ..Settings::default().with_rollouts(300) };
            let p = profile(&d, &u, &decision, &settings).expect("plans");
            let answer = crate::plan(&d, &u, &decision, &settings).expect("plans");
            assert_eq!(p.nodes, answer.tree_nodes, "{expansion:?}: the same search");
            assert_eq!(p.rollouts, 300);
            assert_eq!(p.path_lengths.iter().sum::<u32>(), 300, "one path per rollout");
            assert_eq!(p.choices_by_depth[0], answer.candidates.len(), "every root child tried");
            // Every node but the root is a choice or an outcome.
            let choices: usize = p.choices_by_depth.iter().sum();
            let outcomes: usize = p.outcome_children.iter().enumerate().map(|(k, n)| k * n).sum();
            assert_eq!(1 + choices + outcomes, p.nodes, "{expansion:?}");
            assert!(p.split_visits.windows(2).all(|w| w[0] >= w[1]), "largest first");
            let at_outcome = p.expanded_at_outcome;
            match expansion {
                Expansion::All => assert_eq!(at_outcome, 0),
                // Each outcome has a label of its own: new ones keep coming.
                Expansion::One => assert!(at_outcome > 0 && at_outcome < 300, "{at_outcome}"),
            }
        }
        let state = Settings { outcome_keys: OutcomeKeys::State, ..Settings::default() };
        assert!(profile(&d, &u, &decision, &state).is_ok());
    }
}
