//! The wheel–rail interaction: a wheel rolling over the track's Green's matrix
//! ([`crate::time::moving::moving_kernel`]) with non-linear Hertz contact and loss of contact.
//!
//! - [`wheel`]: the unsprung mass, wheel modes, Hertz contact, the exact step of the wheel's dofs.
//! - [`roughness`]: the excitation — smooth rail, harmonic, random (FRA classes, third-octave
//!   levels) or measured profiles.
//! - [`impacts`]: discrete irregularities — wheel flats, dipped joints, steps, gaps, welds.
//! - [`vehicle`]: the cars above the wheels (body, bogie frames, suspensions, wheelsets).
//! - [`interaction`]: the time stepping, its outputs (force, wheel and rail, spectra,
//!   sleeper-passing lines, extremes, contact loss, impact peaks) and the linear limit.
//! - [`sleeper_loads`]: what the sleeper nearest an impact passes on to ballast and subgrade.
//!
//! Uses [`crate::time`], [`crate::track`] and the bottom layer.
pub mod impacts;
pub mod interaction;
pub mod roughness;
pub mod sleeper_loads;
pub mod vehicle;
pub mod wheel;
