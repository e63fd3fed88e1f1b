//! The serial tracking pass of a sweep: eigenvalue continuity, eigenvector continuity (MAC) and
//! the halving of ambiguous steps (module docs of the sweep, *Tracking*).

use super::*;

/// The serial tracking pass.
pub(super) struct Tracker<'a, M: Model> {
    pub(super) model: M,
    /// The swept coefficient's checked range and name.
    pub(super) range: Admitted,
    pub(super) name: String,
    pub(super) options: &'a SweepOptions,
    pub(super) layout: Layout,
    /// Current point and, per track, its index in it.
    pub(super) cur: Snapshot,
    pub(super) idx: Vec<usize>,
    /// Per track: `ds/dp` of the last step.
    pub(super) slope: Vec<Complex64>,
    pub(super) values: Vec<f64>,
    pub(super) on_grid: Vec<bool>,
    pub(super) paths: Vec<Vec<Complex64>>,
    pub(super) waves: Vec<Vec<Option<DiscWave>>>,
    pub(super) refinements: usize,
    pub(super) vector_solves: usize,
    pub(super) unresolved: Vec<f64>,
}

impl<'a, M: Model> Tracker<'a, M> {
    pub(super) fn new(
        model: M,
        (range, name): (Admitted, String),
        options: &'a SweepOptions,
        first: Snapshot,
    ) -> Self {
        let n = first.s.len();
        let layout = model.layout();
        let mut t = Tracker {
            model,
            range,
            name,
            options,
            layout,
            idx: (0..n).collect(),
            slope: vec![Complex64::new(0.0, 0.0); n],
            values: Vec::new(),
            on_grid: Vec::new(),
            paths: vec![Vec::new(); n],
            waves: vec![Vec::new(); n],
            refinements: 0,
            vector_solves: 0,
            unresolved: Vec::new(),
            cur: first,
        };
        t.record(true);
        t
    }

    fn record(&mut self, grid: bool) {
        self.values.push(self.cur.value);
        self.on_grid.push(grid);
        for (t, &i) in self.idx.iter().enumerate() {
            self.paths[t].push(self.cur.s[i]);
            if self.options.vectors_everywhere {
                let x = self.cur.x.as_ref().expect("vectors everywhere");
                self.waves[t].push(disc_wave(&self.layout, &x.column(i).into_owned()));
            }
        }
    }

    fn ensure_vectors(&mut self, which: Which, b: &mut Snapshot) -> Result<(), StudyError> {
        let snap = match which {
            Which::Cur => &mut self.cur,
            Which::Next => b,
        };
        if snap.x.is_none() {
            put(&mut self.model, &self.range, snap.value)?;
            snap.x = Some(vectors_for(&self.model, &snap.s)?);
            self.vector_solves += 1;
            self.options.control.tick(1);
        }
        Ok(())
    }

    /// Each track's index in `b` chosen from its predicted value `pred` by eigenvalue
    /// continuity, then eigenvector continuity where that is needed; None where ambiguous.
    fn choices(
        &mut self,
        pred: &[Complex64],
        b: &mut Snapshot,
    ) -> Result<Vec<Option<usize>>, StudyError> {
        let n = self.idx.len();
        // 1. Eigenvalue continuity.
        let mut eig = eigen_choices(pred, &b.s, self.options.eigen_margin);
        unclaim_shared(&mut eig, b.s.len());
        if !self.options.vectors_everywhere && eig.iter().any(|c| c.is_none()) {
            // A flutter pair (mirror roots): its two vectors are conjugates, MAC cannot help.
            pair_convention(&mut eig, pred, &b.s, true);
        }
        let need_mac: Vec<bool> = if self.options.vectors_everywhere {
            vec![true; n]
        } else {
            eig.iter().map(|c| c.is_none()).collect()
        };
        // 2. Eigenvector continuity where needed.
        let mut mac: Vec<Option<usize>> = vec![None; n];
        let mac_done = need_mac.iter().any(|&x| x);
        if mac_done {
            self.ensure_vectors(Which::Cur, b)?;
            self.ensure_vectors(Which::Next, b)?;
            let xa = self.cur.x.as_ref().expect("ensured");
            let xb = b.x.as_ref().expect("ensured");
            for t in (0..n).filter(|&t| need_mac[t]) {
                mac[t] = mac_choice(xa, self.idx[t], xb, self.options.mac_min);
            }
        }
        let mut choice: Vec<Option<usize>> = (0..n)
            .map(|t| match (eig[t], mac[t]) {
                (Some(e), Some(m)) if e != m => None,
                (Some(e), _) => Some(e),
                (None, m) => m,
            })
            .collect();
        unclaim_shared(&mut choice, b.s.len());
        // A pair of tracks meeting at one frequency: the convention decides, no refinement.
        if choice.iter().any(|c| c.is_none()) && mac_done {
            pair_convention(&mut choice, pred, &b.s, false);
        }
        Ok(choice)
    }

    /// Moves the tracks from `cur` to `b`, refining the step when it is ambiguous.
    pub(super) fn step(
        &mut self,
        mut b: Snapshot,
        depth: u32,
        grid: bool,
    ) -> Result<(), StudyError> {
        let h = b.value - self.cur.value;
        let n = self.idx.len();
        if b.s.len() != n {
            return Err(StudyError::Invalid(format!(
                "{} modes at {} = {} but {n} at the first value",
                b.s.len(),
                self.name,
                b.value
            )));
        }
        let pred: Vec<Complex64> = (0..n)
            .map(|t| self.cur.s[self.idx[t]] + self.slope[t] * h)
            .collect();
        let mut choice = self.choices(&pred, &mut b)?;
        let ambiguous = choice.iter().any(|c| c.is_none());
        // 3. Refinement.
        if ambiguous && depth < self.options.max_refine {
            let mid = 0.5 * (self.cur.value + b.value);
            if mid != self.cur.value && mid != b.value {
                let m = solve_point(
                    &mut self.model,
                    &self.range,
                    mid,
                    self.options.vectors_everywhere,
                    &self.options.control,
                )?;
                self.refinements += 1;
                self.step(m, depth + 1, false)?;
                return self.step(b, depth + 1, grid);
            }
        }
        if ambiguous {
            self.unresolved.push(self.cur.value);
            fill_nearest(&mut choice, &pred, &b.s);
        }
        let new_idx: Vec<usize> = choice.into_iter().map(|c| c.expect("filled")).collect();
        for ((slope, &new), &old) in self.slope.iter_mut().zip(&new_idx).zip(&self.idx) {
            *slope = (b.s[new] - self.cur.s[old]) / h;
        }
        self.idx = new_idx;
        self.cur = b;
        self.record(grid);
        Ok(())
    }

    pub(super) fn finish(self) -> Sweep {
        let tracks: Vec<Track> = self
            .paths
            .into_iter()
            .zip(self.waves)
            .map(|(s, waves)| Track {
                s,
                waves,
                samples: Vec::new(),
                crossings: Vec::new(),
                onsets: Vec::new(),
                restabilizations: Vec::new(),
            })
            .collect();
        Sweep {
            coefficient: self.name,
            values: self.values,
            on_grid: self.on_grid,
            tracks,
            coalescences: Vec::new(),
            refinements: self.refinements,
            vector_solves: self.vector_solves,
            unresolved: self.unresolved,
        }
    }
}

#[derive(Clone, Copy)]
pub(super) enum Which {
    Cur,
    Next,
}

/// Per track: the nearest eigenvalue to its prediction when decisive.
pub(super) fn eigen_choices(
    pred: &[Complex64],
    s: &[Complex64],
    margin: f64,
) -> Vec<Option<usize>> {
    pred.iter()
        .map(|p| {
            let (i1, d1, d2) = nearest_two(p, s);
            // Two candidates equal to 1e-12 |s|: either choice gives the same path.
            let degenerate = d2 - d1 <= 1e-12 * p.norm();
            (d1 <= margin * d2 || (degenerate && d1 <= 1e-9 * p.norm())).then_some(i1)
        })
        .collect()
}

/// Relative gap between squared distances beyond which their order is that of the distances
/// themselves (`hypot` and `norm_sqr` round differently, by a few ulp at most).
pub(super) const ORDER_GAP: f64 = 1e-9;

/// The index of the entry of `s` nearest `p` (the first of equals), its distance and the
/// second-nearest distance, as a scan by `(z - p).norm()` gives them. Tracking runs this for
/// every track at every step (`n^2` distances a step, serially), so candidates are ranked by
/// squared distance and only the nearest two get a `hypot`; near ties (and NaN) take the scan.
pub(super) fn nearest_two(p: &Complex64, s: &[Complex64]) -> (usize, f64, f64) {
    let (mut i1, mut i2) = (usize::MAX, usize::MAX);
    let (mut q1, mut q2, mut q3) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut nan = false;
    for (i, z) in s.iter().enumerate() {
        let q = (z - p).norm_sqr();
        nan |= q.is_nan();
        if q < q1 {
            (q3, q2, i2) = (q2, q1, i1);
            (q1, i1) = (q, i);
        } else if q < q2 {
            (q3, q2, i2) = (q2, q, i);
        } else if q < q3 {
            q3 = q;
        }
    }
    let clear = |a: f64, b: f64| b.is_infinite() || b > a * (1.0 + ORDER_GAP);
    if !nan && clear(q1, q2) && clear(q2, q3) {
        let d2 = if i2 == usize::MAX {
            f64::INFINITY
        } else {
            (s[i2] - p).norm()
        };
        let d1 = if i1 == usize::MAX {
            f64::INFINITY
        } else {
            (s[i1] - p).norm()
        };
        return (i1, d1, d2);
    }
    let (mut i1, mut d1, mut d2) = (usize::MAX, f64::INFINITY, f64::INFINITY);
    for (i, z) in s.iter().enumerate() {
        let d = (z - p).norm();
        if d < d1 {
            d2 = d1;
            d1 = d;
            i1 = i;
        } else if d < d2 {
            d2 = d;
        }
    }
    (i1, d1, d2)
}

/// For each of `ours`, a distinct index into `theirs`: exactly [`nearest_assignment`] (greedy
/// by increasing distance), with a fast road for the usual case where every one of `ours` has
/// its own clearly nearest entry (then greedy matching takes exactly those pairs). The full
/// assignment sorts all `n^2` pairs, which costs about as much as the eigenvalue solve of a
/// 66-dof brake: this runs after every event trial and vector solve.
pub(super) fn assign(ours: &[Complex64], theirs: &[Complex64]) -> Vec<usize> {
    let mut out = Vec::with_capacity(ours.len());
    let mut taken = vec![false; theirs.len()];
    for a in ours {
        let (mut j1, mut q1, mut q2) = (usize::MAX, f64::INFINITY, f64::INFINITY);
        let mut nan = false;
        for (j, b) in theirs.iter().enumerate() {
            let q = (a - b).norm_sqr();
            nan |= q.is_nan();
            if q < q1 {
                (q2, q1, j1) = (q1, q, j);
            } else if q < q2 {
                q2 = q;
            }
        }
        let clear = q1.is_finite() && (q2.is_infinite() || q2 > q1 * (1.0 + ORDER_GAP));
        if nan || !clear || taken[j1] {
            return nearest_assignment(ours, theirs);
        }
        taken[j1] = true;
        out.push(j1);
    }
    out
}

/// Right vectors of `model` for the eigenvalues `s`, in the order of `s` (unit columns): what
/// `modes::aligned_vectors` gives, matched by [`assign`].
pub(super) fn vectors_for<M: Model>(
    model: &M,
    s: &[Complex64],
) -> Result<DMatrix<Complex64>, StudyError> {
    let sol = solve_model(model, Want::RIGHT)?;
    Ok(aligned(&sol.s, sol.right, s, model.ndof()))
}

/// The columns of `right` (eigenvectors of the eigenvalues `all`, `n` rows) for the
/// eigenvalues `s`.
pub(super) fn aligned(
    all: &[Complex64],
    right: Option<DMatrix<Complex64>>,
    s: &[Complex64],
    n: usize,
) -> DMatrix<Complex64> {
    let right = right.unwrap_or_else(|| DMatrix::zeros(n, 0));
    let order = assign(s, all);
    let mut out = DMatrix::zeros(right.nrows(), s.len());
    for (i, &j) in order.iter().enumerate() {
        if j < right.ncols() {
            out.set_column(i, &right.column(j));
        }
    }
    out
}

/// The best MAC partner in `xb` of column `j` of `xa`, when decisive.
pub(super) fn mac_choice(
    xa: &DMatrix<Complex64>,
    j: usize,
    xb: &DMatrix<Complex64>,
    mac_min: f64,
) -> Option<usize> {
    let a = xa.column(j);
    let na = a.norm_squared();
    let (mut i1, mut m1, mut m2) = (usize::MAX, -1.0f64, -1.0f64);
    for i in 0..xb.ncols() {
        let b = xb.column(i);
        let m = a.dotc(&b).norm_sqr() / (na * b.norm_squared());
        if m > m1 {
            m2 = m1;
            m1 = m;
            i1 = i;
        } else if m > m2 {
            m2 = m;
        }
    }
    (m1 >= mac_min && m2 <= 0.5 * m1).then_some(i1)
}

/// Marks tracks that claim one eigenvalue together as undecided.
pub(super) fn unclaim_shared(choice: &mut [Option<usize>], len: usize) {
    let mut claims = vec![0u32; len];
    for c in choice.iter().flatten() {
        claims[*c] += 1;
    }
    for c in choice.iter_mut() {
        if matches!(c, Some(i) if claims[*i] > 1) {
            *c = None;
        }
    }
}

/// Whether `a` and `b` are a flutter pair: `b` the mirror `-sigma + i omega` of `a`.
pub(super) fn mirror_pair(a: Complex64, b: Complex64) -> bool {
    let tol = 1e-6 * a.norm();
    (a.im - b.im).abs() <= tol && (a.re + b.re).abs() <= tol && a.re.abs() > tol
}

/// Settles undecided tracks that come in pairs meeting at one frequency (an exceptional
/// point, where identity is a convention): when the undecided tracks and the free
/// eigenvalues pair up, each pair of tracks takes an isolated pair of eigenvalues, the lower
/// track number the growing root of a flutter pair or else the lower frequency. With
/// `mirror_only`, only flutter pairs count. Leaves `choice` untouched unless all pair up.
pub(super) fn pair_convention(
    choice: &mut [Option<usize>],
    pred: &[Complex64],
    s: &[Complex64],
    mirror_only: bool,
) {
    let mut tentative = choice.to_vec();
    fill_nearest(&mut tentative, pred, s);
    let open: Vec<usize> = (0..choice.len()).filter(|&t| choice[t].is_none()).collect();
    if open.len() % 2 == 1 {
        return;
    }
    let mut settled = choice.to_vec();
    let mut done = vec![false; choice.len()];
    for &t in &open {
        if done[t] {
            continue;
        }
        let i = tentative[t].expect("filled");
        // Partner: the open track whose eigenvalue is nearest `s[i]`.
        let Some(&u) = open
            .iter()
            .filter(|&&u| u != t && !done[u])
            .min_by(|&&u, &&v| {
                let du = (s[tentative[u].expect("filled")] - s[i]).norm();
                let dv = (s[tentative[v].expect("filled")] - s[i]).norm();
                du.total_cmp(&dv)
            })
        else {
            return;
        };
        let j = tentative[u].expect("filled");
        let gap = (s[i] - s[j]).norm();
        let others = s
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != i && k != j)
            .map(|(_, z)| (z - s[i]).norm().min((z - s[j]).norm()))
            .fold(f64::INFINITY, f64::min);
        let mirror = mirror_pair(s[i], s[j]);
        if (mirror_only && !mirror) || gap >= 0.5 * others {
            return;
        }
        let (lo, hi) = if t < u { (t, u) } else { (u, t) };
        let first = if mirror {
            s[i].re >= s[j].re
        } else {
            by_freq(s[i], s[j])
        };
        let (a, b) = if first { (i, j) } else { (j, i) };
        settled[lo] = Some(a);
        settled[hi] = Some(b);
        done[t] = true;
        done[u] = true;
    }
    choice.copy_from_slice(&settled);
}

pub(super) fn by_freq(a: Complex64, b: Complex64) -> bool {
    by_frequency(&a, &b) != std::cmp::Ordering::Greater
}

/// Gives every undecided track the nearest free eigenvalue, closest pairs first.
pub(super) fn fill_nearest(choice: &mut [Option<usize>], pred: &[Complex64], s: &[Complex64]) {
    let mut taken = vec![false; s.len()];
    for c in choice.iter().flatten() {
        taken[*c] = true;
    }
    let open: Vec<usize> = (0..choice.len()).filter(|&t| choice[t].is_none()).collect();
    let free: Vec<usize> = (0..s.len()).filter(|&i| !taken[i]).collect();
    let ours: Vec<Complex64> = open.iter().map(|&t| pred[t]).collect();
    let theirs: Vec<Complex64> = free.iter().map(|&i| s[i]).collect();
    let order = nearest_assignment(&ours, &theirs);
    for (k, &t) in open.iter().enumerate() {
        choice[t] = Some(free[order[k]]);
    }
}
