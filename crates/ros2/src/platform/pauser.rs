//! Pausing the robot's `/clock` with the actor: a thread calling the
//! robot's clock pause service.

use crate::error::Ros2Error;
use crate::msgs::{SetPausedRequest, SetPausedResponse};
use crate::node::{self, Logger, RosNode};
use ros2_client::ServiceMapping;
use std::sync::mpsc::{self, Sender};
use std::time::{Duration, Instant};

/// How long a clock pause request waits for its answer.
const PAUSE_ANSWER: Duration = Duration::from_secs(2);

/// A thread that calls the robot's clock pause service `service` with each
/// value sent to it, and says on stderr when the robot does not answer.
pub(super) fn start_clock_pauser(
    ros: &mut RosNode,
    service: &str,
    logger: Logger,
) -> Result<(Sender<bool>, std::thread::JoinHandle<()>), Ros2Error> {
    let client = ros
        .node
        .create_client::<SetPausedRequest, SetPausedResponse>(
            ServiceMapping::Enhanced,
            &node::name(service)?,
            &ros2_client::ServiceTypeName::new("rae_interfaces", "SetPaused"),
            node::reliable(10),
            node::reliable(10),
        )
        .map_err(|e| Ros2Error::Ros(format!("service client {service}: {e:?}")))?;
    let (tx, rx) = mpsc::channel::<bool>();
    let service = service.to_string();
    let handle = std::thread::Builder::new()
        .name("clock pauser".into())
        .spawn(move || {
            let mut warned = false;
            for paused in rx {
                let what = if paused { "pause" } else { "run" };
                if let Err(e) = client.send_request(SetPausedRequest { paused }) {
                    logger.warn(&format!("asking {service} to {what} the robot's clock: {e:?}"));
                    continue;
                }
                let until = Instant::now() + PAUSE_ANSWER;
                let mut answer = None;
                while answer.is_none() && Instant::now() < until {
                    match client.receive_response() {
                        Ok(Some((_, r))) => answer = Some(r),
                        _ => std::thread::sleep(Duration::from_millis(5)),
                    }
                }
                match answer {
                    Some(r) if r.ok => logger.info(&format!("{service}: {}", r.message)),
                    Some(r) => logger.warn(&format!("{service} refused to {what}: {}", r.message)),
                    None if !warned => {
                        warned = true;
                        logger.warn(&format!(
                            "{service} did not answer within {} s: the robot's /clock runs on \
                             while the actor is paused",
                            PAUSE_ANSWER.as_secs_f64()
                        ));
                    }
                    None => {}
                }
            }
        })
        .map_err(|e| Ros2Error::Ros(format!("cannot start the clock pauser: {e}")))?;
    Ok((tx, handle))
}
