//! Test functions of every body kind, each evaluable pointwise (for quadrature, point springs and
//! mode shapes) and as exponential terms (for the exact integrator).

pub mod cyclic;
pub mod free_free;
pub mod rigid;
pub mod terms;

pub use cyclic::CyclicBasis;
pub use free_free::FreeFreeBasis;
pub use rigid::RigidBasis;
pub use terms::ExpTerm;

/// The test functions of one body.
#[derive(Clone, Debug, PartialEq)]
pub enum Basis {
    /// Disc: sine/cosine pairs.
    Cyclic(CyclicBasis),
    /// Pad: rigid-body functions then free-free modes.
    FreeFree(FreeFreeBasis),
    /// Rigid body.
    Rigid(RigidBasis),
}

impl Basis {
    /// Number of functions (degrees of freedom of the body).
    pub fn len(&self) -> usize {
        match self {
            Basis::Cyclic(b) => b.n,
            Basis::FreeFree(b) => b.n,
            Basis::Rigid(b) => b.len(),
        }
    }

    /// Whether the body has no functions.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `d`-th derivative of function `j` at global `x`.
    pub fn eval(&self, j: usize, d: u32, x: f64) -> f64 {
        match self {
            Basis::Cyclic(b) => b.eval(j, d, x),
            Basis::FreeFree(b) => b.eval(j, d, x),
            Basis::Rigid(b) => {
                if d == 0 {
                    b.eval(j, x)
                } else if d == 1 && j == 1 {
                    2.0 / b.pitch_length.unwrap_or(f64::INFINITY)
                } else {
                    0.0
                }
            }
        }
    }

    /// [`Self::eval`] at every point of `xs` (the same values).
    pub fn eval_points(&self, j: usize, d: u32, xs: &[f64]) -> Vec<f64> {
        match self {
            Basis::FreeFree(b) => b.eval_points(j, d, xs),
            _ => xs.iter().map(|&x| self.eval(j, d, x)).collect(),
        }
    }

    /// `d`-th derivative of function `j` as exponential terms (distributed bodies only).
    pub fn terms(&self, j: usize, d: u32) -> Vec<ExpTerm> {
        match self {
            Basis::Cyclic(b) => b.terms(j, d),
            Basis::FreeFree(b) => b.terms(j, d),
            Basis::Rigid(_) => unreachable!("rigid bodies take part in point terms only"),
        }
    }

    /// Highest spatial rate (1/m) in function `j`: sets the quadrature order.
    pub fn wavenumber(&self, j: usize) -> f64 {
        match self {
            Basis::Cyclic(b) => b.wavenumber(j),
            Basis::FreeFree(b) => b.wavenumber(j),
            Basis::Rigid(_) => 0.0,
        }
    }

    /// Label of function `j`.
    pub fn label(&self, j: usize) -> String {
        match self {
            Basis::Cyclic(_) => CyclicBasis::label(j),
            Basis::FreeFree(_) => FreeFreeBasis::label(j),
            Basis::Rigid(_) => RigidBasis::label(j),
        }
    }
}
