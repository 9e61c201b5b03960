//! # learn: decision datasets and learned method choice
//!
//! This room is for the data that learning takes from planning and the
//! models learnt from it. The rows of a run's planner decisions
//! ([`rae::examples::DecisionRow`]: the domain's context and candidate
//! features, each candidate's Q and visits, the choice, and the utility
//! its root task then earned), with the facts of the run they came from
//! ([`RunInfo`]), are written as one Arrow IPC file ([`write_file`])
//! whose columns are documented in `docs/learning-data.md` and which
//! Python opens in one line (`pyarrow.ipc.open_file(path).read_all()`).
//! A folder of them is read back ([`read_dir`]) to train a policy
//! ([`train`]: a per-candidate scorer, softmax over a decision's
//! candidates), stored as safetensors ([`write_model`]) and loaded as the
//! actor's [`rae::Policy`] ([`load_policy`]).
//!
//! It must not know about any domain, command line or way of generating
//! problems: the `rae learn` commands run the problems and hand the rows
//! here; a model sees only feature vectors and their schema.

mod columns;
mod dataset;
mod file;
pub mod model;
mod modelfile;
mod policy;
mod train;

pub use columns::{batch, RunInfo, RunRows};
pub use dataset::{dataset_files, read_dir, Dataset, Decision, SourceFile};
pub use file::{read_file, write_file, DataError, Meta, FORMAT, FORMAT_VERSION, META_KEY};
pub use modelfile::{
    from_bytes, read_model, read_model_for, schema_hash, to_bytes, write_model, Kind, ModelError,
    ModelFile, ModelMeta, ARCHITECTURE, MODEL_FORMAT, MODEL_FORMAT_VERSION,
};
pub use policy::{load_policy, LearnedPolicy};
pub use train::{heldout_runs, metrics, train, Metrics, TrainError, TrainSettings, Trained};
