//! Naming the dofs a [`SolveError`] points at: the solve sees only matrices, so its errors hold
//! 0-based rows; the entry points that have the model label them `body: function`, and without
//! labels (a model given as matrices) the message counts dofs from 1, as the tables do.

use super::error::SolveError;

impl SolveError {
    /// The same error with the dofs it names labelled from `labels` (one `body: function` per
    /// dof, [`crate::model::Model::dof_labels`]), so it points at the input, not a matrix row.
    pub fn with_labels(self, labels: &[String]) -> Self {
        let pick = |dofs: &[usize]| match dofs.iter().all(|&i| i < labels.len()) {
            true => dofs.iter().map(|&i| labels[i].clone()).collect(),
            false => Vec::new(),
        };
        match self {
            SolveError::NonFinite {
                matrix,
                row,
                col,
                value,
                ..
            } => SolveError::NonFinite {
                matrix,
                row,
                col,
                value,
                labels: pick(&[row, col]),
            },
            SolveError::MassNotPositive { dof, .. } => SolveError::MassNotPositive {
                dof,
                labels: dof.map_or(Vec::new(), |d| pick(&[d])),
            },
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::eigen::check_residuals;
    use super::super::error::SolveError;
    use num_complex::Complex64;

    fn labels() -> Vec<String> {
        ["disc: cos 3", "outer: 5", "finger: pitch"]
            .map(String::from)
            .to_vec()
    }

    #[test]
    fn a_non_finite_entry_names_its_dofs() {
        let e = SolveError::NonFinite {
            matrix: "stiffness",
            row: 0,
            col: 1,
            value: f64::INFINITY,
            labels: Vec::new(),
        };
        // Without labels (a model given as matrices): dofs counted from 1.
        assert_eq!(
            e.to_string(),
            "the stiffness matrix holds a non-finite entry (inf at dof 1 / dof 2)"
        );
        let e = e.with_labels(&labels());
        assert_eq!(
            e.to_string(),
            "the stiffness matrix holds a non-finite entry (inf at disc: cos 3 / outer: 5)"
        );
        // Labels that do not cover the dofs are not guessed at.
        let e = SolveError::NonFinite {
            matrix: "mass",
            row: 62,
            col: 2,
            value: f64::NAN,
            labels: Vec::new(),
        }
        .with_labels(&labels());
        assert_eq!(
            e.to_string(),
            "the mass matrix holds a non-finite entry (NaN at dof 63 / dof 3)"
        );
    }

    #[test]
    fn a_non_positive_mass_names_its_dof() {
        let e = SolveError::MassNotPositive {
            dof: Some(2),
            labels: Vec::new(),
        };
        assert!(e
            .to_string()
            .ends_with("(the diagonal entry of dof 3 is not positive)"));
        let e = e.with_labels(&labels());
        assert_eq!(
            e.to_string(),
            "the mass matrix is not symmetric positive definite \
             (the diagonal entry of finger: pitch is not positive)"
        );
        let e = SolveError::MassNotPositive {
            dof: None,
            labels: Vec::new(),
        };
        assert_eq!(
            e.with_labels(&labels()).to_string(),
            "the mass matrix is not symmetric positive definite"
        );
    }

    #[test]
    fn an_inaccurate_mode_is_counted_from_1() {
        let s = [Complex64::new(0.0, 1.0), Complex64::new(0.0, 2.0)];
        let e = check_residuals(&s, &[1e-12, 1e-3], &[]).unwrap_err();
        assert!(matches!(e, SolveError::Inaccurate { mode: 2, .. }), "{e}");
        let e = check_residuals(&s, &[1e-3, 1e-12], &[]).unwrap_err();
        assert!(e.to_string().starts_with("mode 1 (s = "), "{e}");
        // Labelling leaves a mode error as it is.
        assert_eq!(e.clone().with_labels(&labels()), e);
    }
}
