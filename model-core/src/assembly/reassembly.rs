//! Re-assembly of the stiffness parts into caller-owned buffers, touching only the parts whose
//! groups use a coefficient that changed: what both roads (runtime and `brake_model!`) share.

use super::groups::Groups;
use super::plan::Part;
use crate::model::StiffnessParts;
use nalgebra::DMatrix;

/// Reused buffers of a re-assembly: the stiffness parts and the coefficient values each part
/// was last written with.
#[derive(Clone, Debug)]
pub struct Reassembly {
    parts: StiffnessParts,
    /// Coefficient values `K0`, `K_FF`, `K_LD` were written with (`None`: never, or by a road
    /// without groups).
    summed: [Option<Vec<f64>>; 3],
    /// Which groups wrote the buffers (their build, and the address and length of their
    /// values): buffers written by other groups are zeroed and rewritten, so a pattern never
    /// meets another model's entries, nor a part another model's tables.
    source: Option<(u64, usize, usize)>,
}

/// The stiffness parts in [`Reassembly`] order.
const PARTS: [Part; 3] = [Part::K0, Part::Kff, Part::Kld];

impl Reassembly {
    /// Empty buffers for an `n`-dof model: the first re-assembly writes every part.
    pub fn new(n: usize) -> Self {
        Reassembly {
            parts: StiffnessParts {
                k0: DMatrix::zeros(n, n),
                kff: DMatrix::zeros(n, n),
                kld: DMatrix::zeros(n, n),
            },
            summed: [None, None, None],
            source: None,
        }
    }

    /// The parts as last re-assembled.
    pub fn parts(&self) -> &StiffnessParts {
        &self.parts
    }

    /// The parts, taking them out of the buffers.
    pub fn into_parts(self) -> StiffnessParts {
        self.parts
    }

    /// Stores parts a model assembled without groups (the next re-assembly writes every part).
    pub fn replace(&mut self, parts: StiffnessParts) -> &StiffnessParts {
        self.parts = parts;
        self.summed = [None, None, None];
        self.source = None;
        &self.parts
    }

    /// Re-writes the parts of `groups` with coefficient `values`: only those with a group that
    /// uses a coefficient changed since these buffers last saw the same groups, each over its
    /// own pattern ([`Groups::write_part`], the road of `stiffness_parts` on both roads, so the
    /// result equals it bit for bit).
    pub fn update(&mut self, groups: Groups<'_>, values: &[f64]) -> &StiffnessParts {
        let n = groups.n;
        let source = Some((
            groups.build,
            groups.values.as_ptr() as usize,
            groups.values.len(),
        ));
        let same_source = self.source == source;
        self.source = source;
        for (k, part) in PARTS.into_iter().enumerate() {
            let m = match part {
                Part::K0 => &mut self.parts.k0,
                Part::Kff => &mut self.parts.kff,
                _ => &mut self.parts.kld,
            };
            let resized = m.nrows() != n || m.ncols() != n;
            let stale = resized
                || !same_source
                || match &self.summed[k] {
                    None => true,
                    Some(old) => {
                        old.len() != values.len() || groups.part_changed(part, old, values)
                    }
                };
            if !stale {
                continue;
            }
            if resized {
                *m = DMatrix::zeros(n, n);
            } else if !same_source || self.summed[k].is_none() {
                // Entries outside this pattern may hold another model's (or road's) values.
                m.fill(0.0);
            }
            groups.write_part(part, values, m.as_mut_slice(), n);
            match &mut self.summed[k] {
                Some(old) if old.len() == values.len() => old.copy_from_slice(values),
                slot => *slot = Some(values.to_vec()),
            }
        }
        &self.parts
    }
}
