//! Analyses built on the track: notable frequencies of a curve ([`features`]), simpler models
//! for comparison ([`models`]), parameter sweeps ([`sweep`]) and fitting to measured data
//! ([`fit`]).
//!
//! Uses [`crate::track`] and the bottom layer.
pub mod features;
pub mod fit;
pub mod models;
pub mod sweep;
