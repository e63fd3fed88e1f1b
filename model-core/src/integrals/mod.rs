//! The two integrators of Galerkin products: exact closed forms and Gauss-Legendre quadrature.

pub mod exact;
pub mod gauss;

pub use exact::integrate_product;
pub use gauss::GaussRule;
