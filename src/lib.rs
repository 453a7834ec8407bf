//! trackvib: vertical vibration of a ballasted railway track (Mazilu, "On vertical analysis of
//! railway track vibrations"): an infinite Timoshenko rail on periodic discrete supports,
//! solved exactly in the frequency domain.
//!
//! Modules follow the physics: [`rail`] (Timoshenko beam transfer matrix), [`support`]
//! (5-dof support, eq. 2.3–2.4), [`periodic`] (exact infinite periodic track, Floquet waves),
//! [`finite`] (the paper's truncated N-bay track), [`green`] (time-domain Green's functions),
//! [`moving`] (moving loads: H_V, histories, the Green's matrix), [`receptance`] (tables over frequency and
//! position). The CLI ([`cli`]) and the wasm API (`wasm`) are thin layers on top.
//!
//! Conventions (design.md): complex amplitudes for exp(+i 2π f t); w positive along the force;
//! SI units throughout.

pub mod api;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod defects;
pub mod dispersion;
pub mod error;
pub mod features;
pub mod finite;
pub mod fit;
pub mod green;
pub mod grid;
pub mod interaction;
pub mod loss;
pub mod models;
pub mod moving;
pub mod params;
pub mod periodic;
pub mod rail;
pub mod receptance;
pub mod roughness;
pub mod support;
pub mod support_forces;
pub mod sweep;
pub mod table;
#[cfg(target_arch = "wasm32")]
pub mod wasm;
pub mod wheel;

pub use error::Error;
pub use params::Params;
