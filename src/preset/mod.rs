//! Reading and validating presets (TOML, serde): birds, optimisation studies,
//! scans and wake studies, and building any of them with overrides into a
//! [`crate::study::AnyStudy`] ([`any`]).
//!
//! Above `study` (see `docs/architecture.md`): it owns the preset files and
//! their names, the built-in presets and the bird resolver the run layer
//! injects into studies ([`bird::resolve`]); the values themselves are
//! checked by the studies' own `--set` code, so a preset file and `--set`
//! refuse the same values with the same words. Errors are typed
//! ([`PresetError`], [`BuildError`]) and say whose fault they are (`kind()`).

pub mod any;
pub mod bird;
pub mod error;
pub mod provenance;
pub mod scan;
pub mod source;
pub mod study;
pub mod wake;

pub use error::{BuildError, PresetError};
