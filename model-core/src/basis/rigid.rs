//! Test functions of a rigid body: `1`, and `2 (x - centre) / Lp` when it pitches.

/// The rigid-body basis: translation and optional pitch.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBasis {
    /// Reference point, m.
    pub centre: f64,
    /// Pitch reference length `Lp`, m, when the body pitches.
    pub pitch_length: Option<f64>,
}

impl RigidBasis {
    /// Number of functions (1 or 2).
    pub fn len(&self) -> usize {
        1 + usize::from(self.pitch_length.is_some())
    }

    /// Always `false`: a rigid body translates at least.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Value of function `j` at `x`.
    pub fn eval(&self, j: usize, x: f64) -> f64 {
        match (j, self.pitch_length) {
            (0, _) => 1.0,
            (_, Some(lp)) => 2.0 * (x - self.centre) / lp,
            _ => 0.0,
        }
    }

    /// Label of function `j`.
    pub fn label(j: usize) -> String {
        if j == 0 {
            "translation".into()
        } else {
            "pitch".into()
        }
    }
}
