//! `repro world`: the world settings a study may change, as flags and as manifest fields.

use std::error::Error;

use repro_sim::env::WorldOverlay;

/// `repro world`'s flags: none.
#[derive(clap::Args)]
pub struct Args {}

/// Prints one line per setting, tab-separated: its flag, its manifest field, what it is (with
/// SPEC's value).
pub fn run(_: Args) -> Result<(), Box<dyn Error>> {
    let text: String = WorldOverlay::settings()
        .into_iter()
        .map(|s| format!("{}\t{}\t{}\n", s.flag, s.field, s.about))
        .collect();
    super::print_piped(&text)?;
    Ok(())
}
