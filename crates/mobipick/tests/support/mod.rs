//! Helpers the domain's test files share.

use mobipick::{Mobipick, Params, State, Task};
use opmodel::{instances, Domain};

/// (method name, params) of every applicable instance of `task`.
pub fn offered(d: &Mobipick, task: Task, s: &State) -> Vec<(String, Params)> {
    instances(d, &task, s)
        .into_iter()
        .map(|i| (d.methods()[i.method.0 as usize].name().to_string(), i.params))
        .collect()
}
