//! What the paper's tables and figures need: manifests (`manifest`: runs, profiles, checks,
//! claims) and the fixed starts of Figures 9–10 (`scenario`), validated before anything runs.

pub mod manifest;
pub mod scenario;
