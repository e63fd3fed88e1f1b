//! Declared brake variants of brake-squeal, one `brake_model!` invocation per file.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
//!
//! Each type is generated at compile time (see the `model-macros` crate docs for the grammar):
//! its matrices combine Galerkin integrals evaluated in closed form with runtime coefficients,
//! which are public fields with the declared values as `Default`.
//!
//! ```
//! use model_core::Model;
//! let mut brake = specs::HeavyVehicleAirDisc::default(); // the paper's brake, 66 dofs
//! assert_eq!(specs::HeavyVehicleAirDisc::NDOF, 66);
//! brake.mu = 0.5; // runtime coefficients are fields
//! let k = brake.stiffness(); // nalgebra SMatrix<f64, 66, 66>
//! assert_eq!(k.nrows(), 66);
//! assert_eq!(brake.spec().params[0].value, 0.5);
//! let ei = brake.slot("bodies.disc.ei").unwrap(); // the runtime road's names, resolved once
//! brake.set(ei, 7.0e4).unwrap(); // checked against the field's rule
//! assert_eq!(brake.disc_ei, 7.0e4);
//! ```

/// The macro itself, for crates that depend on `specs` (and `model-core`) only.
pub use model_macros::brake_model;

mod abutment_other_end;
mod damped;
mod heavy_vehicle_air_disc;
mod heavy_vehicle_air_disc_appendix_b;
mod offset_pads;
mod reduced;
mod short_pads;
mod simple_beam;
mod single_pad_rig;

pub use abutment_other_end::AbutmentOtherEnd;
pub use damped::HeavyVehicleAirDiscDamped;
pub use heavy_vehicle_air_disc::HeavyVehicleAirDisc;
pub use heavy_vehicle_air_disc_appendix_b::HeavyVehicleAirDiscAppendixB;
pub use offset_pads::OffsetPads;
pub use reduced::HeavyVehicleAirDiscReduced;
pub use short_pads::ShortPads;
pub use simple_beam::SimpleBeam;
pub use single_pad_rig::SinglePadRig;
