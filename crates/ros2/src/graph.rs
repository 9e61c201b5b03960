//! Who else is on the domain: read from the participant's discovery
//! tables, the faults a robot's logs would not show. A server of the
//! robot's that is now answered by another participant (the robot was
//! restarted), two participants answering one action (two robots, or a
//! robot started twice), and another participant sending goals to the
//! robot's servers (two actors on one domain id).

use crate::reply::{prefix_of, Prefix};
use ros2_client::dds::rustdds::{DomainParticipant, RTPSEntity};
use std::collections::{BTreeMap, BTreeSet};

fn shown(p: &Prefix) -> String {
    p.iter().map(|b| format!("{b:02x}")).collect()
}

/// What a look at the graph found.
#[derive(Clone, Debug, PartialEq)]
pub enum Finding {
    /// A server that was answered is now answered by a participant new to it.
    Restarted(String),
    /// Something to warn of that changes no command.
    Warning(String),
}

/// The robot's servers as seen in discovery, and what was said of them.
pub(crate) struct GraphWatch {
    participant: DomainParticipant,
    own: Prefix,
    /// Each action server's full name and the participants last seen
    /// answering it (never emptied: a robot that went away and came back
    /// as another participant is a restarted one).
    servers: BTreeMap<String, BTreeSet<Prefix>>,
    /// Findings already reported (each once).
    said: BTreeSet<String>,
}

impl GraphWatch {
    /// A watch over the action servers `servers` (full names).
    pub(crate) fn new(participant: DomainParticipant, servers: &[String]) -> GraphWatch {
        let own = prefix_of(participant.guid());
        let servers = servers.iter().map(|s| (s.clone(), BTreeSet::new())).collect();
        GraphWatch { participant, own, servers, said: BTreeSet::new() }
    }

    fn writers_on(&self, topic: &str) -> BTreeSet<Prefix> {
        self.participant
            .discovered_writers()
            .iter()
            .filter(|w| *w.publication_topic_data.topic_name() == topic)
            .map(|w| prefix_of(w.writer_proxy.remote_writer_guid))
            .filter(|p| *p != self.own)
            .collect()
    }

    /// Look at the discovery tables; what is new since the last look.
    pub(crate) fn look(&mut self) -> Vec<Finding> {
        let mut found = Vec::new();
        let mut renewed = Vec::new();
        // The servers by the participants seen answering or asking them.
        let mut doubled: BTreeMap<Vec<Prefix>, Vec<String>> = BTreeMap::new();
        let mut asked: BTreeMap<Vec<Prefix>, Vec<String>> = BTreeMap::new();
        let names: Vec<String> = self.servers.keys().cloned().collect();
        for name in names {
            let answering = self.writers_on(&format!("rr{name}/_action/send_goalReply"));
            if answering.len() > 1 {
                doubled.entry(answering.iter().copied().collect()).or_default().push(name.clone());
            }
            let asking = self.writers_on(&format!("rq{name}/_action/send_goalRequest"));
            if !asking.is_empty() {
                asked.entry(asking.into_iter().collect()).or_default().push(name.clone());
            }
            let before = &self.servers[&name];
            if !answering.is_empty() {
                // A participant new to a server already answered: the robot
                // was restarted (its old participant may linger in discovery
                // until its lease ends), or a second one came.
                if !before.is_empty() && !answering.is_subset(before) {
                    renewed.push(name.clone());
                }
                self.servers.insert(name, answering);
            }
        }
        let who = |ps: &[Prefix]| ps.iter().map(shown).collect::<Vec<_>>().join(", ");
        for (ps, names) in doubled {
            found.push(Finding::Warning(format!(
                "{} participants ({}) answer the actions {}: two robots or one started twice on \
                 this domain id (goals go to either), or a restarted robot whose old participant \
                 is not gone yet",
                ps.len(),
                who(&ps),
                names.join(", ")
            )));
        }
        for (ps, names) in asked {
            found.push(Finding::Warning(format!(
                "another participant ({}) is an action client of {}: two actors on one domain \
                 id command the same robot",
                who(&ps),
                names.join(", ")
            )));
        }
        if !renewed.is_empty() {
            found.push(Finding::Restarted(format!(
                "the robot's identity changed: {} answered by a participant new to it",
                renewed.join(", ")
            )));
        }
        // Each finding once; a restart is told every time it happens.
        found.retain(|f| match f {
            Finding::Restarted(_) => true,
            Finding::Warning(w) => self.said.insert(w.clone()),
        });
        found
    }
}
