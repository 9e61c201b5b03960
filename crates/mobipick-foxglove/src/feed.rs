//! What a run shows in Foxglove, as encoded messages on four topics: the
//! scene, the frames, the actor's log and the utility so far. A [`Feed`]
//! is told what happens (a belief, a command sent or ended, a decision, a
//! root task's end) and answers with the messages to write or send.

use crate::scene::LabScene;
use crate::truth::Truth;
use foxglove::messages::{log, FrameTransforms, Log, SceneUpdate};
use foxglove::{Encode, Schema};
use mobipick::{Command, Scenario, State};
use serde_json::json;

/// The topics of the well-known channels, in the order [`Topic::ALL`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Topic {
    /// `foxglove.SceneUpdate`: the lab.
    Scene,
    /// `foxglove.FrameTransforms`: the robot's frames.
    Frames,
    /// `foxglove.Log`: the actor's events and failures.
    Log,
    /// JSON `{"utility", "delivered"}`: the utility so far and the tools delivered (the box not counted), to plot.
    Utility,
}

impl Topic {
    /// Every topic, in channel order.
    pub const ALL: [Topic; 4] = [Topic::Scene, Topic::Frames, Topic::Log, Topic::Utility];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Topic::Scene => "/lab/scene",
            Topic::Frames => "/tf",
            Topic::Log => "/actor/log",
            Topic::Utility => "/actor/utility",
        }
    }

    /// Its index in [`Topic::ALL`].
    pub fn index(self) -> usize {
        Topic::ALL.iter().position(|&t| t == self).unwrap_or(0)
    }

    /// Its schema and message encoding, from the SDK for the well-known
    /// types.
    pub fn schema(self) -> (Schema, String) {
        let utility = || {
            let schema = json!({
                "title": "The utility earned so far",
                "type": "object",
                "properties": {"utility": {"type": "number"}, "delivered": {"type": "integer"}},
                "required": ["utility"]
            });
            Schema::new("mobipick.Utility", "jsonschema", schema.to_string().into_bytes())
        };
        // The SDK gives a schema for every well-known type: `None` would be a
        // broken SDK build.
        const WELL_KNOWN: &str = "the SDK's well-known types have schemas";
        match self {
            Topic::Scene => {
                (SceneUpdate::get_schema().expect(WELL_KNOWN), SceneUpdate::get_message_encoding())
            }
            Topic::Frames => (
                FrameTransforms::get_schema().expect(WELL_KNOWN),
                FrameTransforms::get_message_encoding(),
            ),
            Topic::Log => (Log::get_schema().expect(WELL_KNOWN), Log::get_message_encoding()),
            Topic::Utility => (utility(), "json".to_string()),
        }
    }
}

/// One encoded message.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// Where it goes.
    pub topic: Topic,
    /// Simulated time, s.
    pub t: f64,
    /// The encoded message.
    pub data: Vec<u8>,
}

fn encode<T: Encode>(topic: Topic, t: f64, msg: &T) -> Message {
    let mut data = Vec::with_capacity(msg.encoded_len().unwrap_or(256));
    // Encoding into a growable Vec cannot run out of room, prost's only error.
    msg.encode(&mut data).ok();
    Message { topic, t, data }
}

/// How much a log line matters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Commands sent.
    Debug,
    /// Decisions, root tasks, events.
    Info,
    /// Failed commands.
    Warning,
    /// Failed root tasks.
    Error,
}

/// The run as Foxglove messages.
pub struct Feed {
    lab: LabScene,
    belief: Option<State>,
    utility: Option<f64>,
}

impl Feed {
    /// A feed for the lab of `sc`.
    pub fn new(sc: &Scenario) -> Feed {
        Feed { lab: LabScene::new(sc), belief: None, utility: None }
    }

    /// The lab scene (perceptions shown).
    pub fn lab(&self) -> &LabScene {
        &self.lab
    }

    /// The latest belief, if any was given.
    pub fn belief(&self) -> Option<&State> {
        self.belief.as_ref()
    }

    /// The scene and the frames now, for the latest belief.
    pub fn snapshot(&self, t: f64, truth: Option<&Truth>, out: &mut Vec<Message>) {
        if let Some(s) = &self.belief {
            out.push(encode(Topic::Scene, t, &self.lab.scene(t, s, truth)));
            out.push(encode(Topic::Frames, t, &self.lab.frames(t, s, truth)));
        }
    }

    /// The scene message now (for a client that joins late).
    pub fn scene_now(&self, t: f64, truth: Option<&Truth>) -> Option<Message> {
        self.belief.as_ref().map(|s| encode(Topic::Scene, t, &self.lab.scene(t, s, truth)))
    }

    /// A new belief at `t` (a root task's start, the state after a
    /// command): the scene and frames.
    pub fn state(&mut self, t: f64, s: State, truth: Option<&Truth>, out: &mut Vec<Message>) {
        self.belief = Some(s);
        self.snapshot(t, truth, out);
    }

    /// A command sent at `t`: a perception's frustum joins the scene.
    pub fn sent(&mut self, t: f64, cmd: &Command, truth: Option<&Truth>, out: &mut Vec<Message>) {
        self.log(t, Level::Debug, format!("sent {cmd:?}"), out);
        let Some(s) = &self.belief else { return };
        if matches!(cmd, Command::PerceiveTable(..) | Command::ReadCurrentPose(..)) {
            self.lab.command(t, cmd, s, truth);
            self.snapshot(t, truth, out);
        }
    }

    /// A line of the actor's log.
    pub fn log(&mut self, t: f64, level: Level, message: String, out: &mut Vec<Message>) {
        let level = match level {
            Level::Debug => log::Level::Debug,
            Level::Info => log::Level::Info,
            Level::Warning => log::Level::Warning,
            Level::Error => log::Level::Error,
        };
        let msg = Log {
            timestamp: Some(crate::prim::stamp(t)),
            level: level as i32,
            message,
            name: "rae".into(),
            file: String::new(),
            line: 0,
        };
        out.push(encode(Topic::Log, t, &msg));
    }

    /// The utility so far, when it changed.
    pub fn utility(&mut self, t: f64, u: f64, out: &mut Vec<Message>) {
        if self.utility.is_some_and(|old| (old - u).abs() <= 1e-12) {
            return;
        }
        self.utility = Some(u);
        let delivered = self.belief.as_ref().map_or(0, |s| s.delivered_tools().count());
        let data = json!({"utility": u, "delivered": delivered}).to_string().into_bytes();
        out.push(Message { topic: Topic::Utility, t, data });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mobipick::ObjId;

    /// `/actor/utility` counts the tools delivered as the row does: the box
    /// (object 4 of trial 1.1) is no tool, the tools in it are.
    #[test]
    fn delivered_counts_tools_not_the_box() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/1.1-box-used.toml");
        let sc = Scenario::load(std::path::Path::new(path)).expect("trial 1.1");
        let mut s = sc.domain().initial_state();
        for o in [0, 4] {
            s.obj_mut(ObjId(o)).delivered = true;
        }
        for o in [1, 2, 3] {
            s.obj_mut(ObjId(o)).inside = Some(ObjId(4));
        }
        let (mut feed, mut out) = (Feed::new(&sc), Vec::new());
        feed.state(1.0, s, None, &mut out);
        feed.utility(1.0, 10.0, &mut out);
        let m = out.iter().find(|m| m.topic == Topic::Utility).expect("a utility message");
        let v: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
        assert_eq!(v["delivered"], 4, "{v}");
    }
}
