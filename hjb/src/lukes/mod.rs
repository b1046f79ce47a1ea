//! Lukes' power-series solution of the HJB equation (see the crate docs).

mod homogeneous;
mod law;
mod residual;
mod synthesis;
mod system;
mod system_json;

pub use law::Law;
pub use residual::{hjb_residual, residual_check, ResidualCheck};
pub use synthesis::{synthesise, Synthesis};
pub use system::PolySystem;
pub use system_json::SystemFile;
