//! Learning: the networks (`nn`, with `adam`), the replay buffer, the three agents as one
//! configurable update (`agent`), the training loop of SPEC §4 (`train`, its checkpoint in
//! `checkpoint`) and the safetensors files of actors and checkpoints (`weights`). It knows
//! the simulator and nothing above it; dfdx holds `nn` and `agent` to the same bits in tests
//! (`dfdx_oracle`).

pub mod adam;
pub mod agent;
#[cfg(test)]
mod dfdx_oracle;
pub mod nn;
pub mod replay;
pub mod train;
pub mod weights;
