//! Analyses built on the track: notable frequencies of a curve ([`features`]), simpler models
//! for comparison ([`models`]), parameter sweeps ([`sweep`]), fitting to measured data
//! ([`fit`]) and the track's deflection shape under a harmonic load ([`shape`]).
//!
//! Uses [`crate::track`], [`crate::time`] (the support's rows) and the bottom layer.
pub mod features;
pub mod fit;
pub mod models;
pub mod shape;
pub mod sweep;
