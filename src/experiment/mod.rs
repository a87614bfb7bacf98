//! What the paper's tables and figures need: manifests (`manifest`: runs, checks, claims,
//! composed with the profiles declared once in `profiles` and validated before anything runs),
//! their runs for one profile (`runs`: resolved `RunSpec`s named by the hash of their training
//! spec) and the fixed starts of Figures 9–10 (`scenario`).

pub mod manifest;
pub mod peers;
pub mod profiles;
pub mod runs;
// Fixed starts belong to the simulator crate (the Python environments read them too).
pub use repro_sim::scenario;

pub use repro_io::InputError;
