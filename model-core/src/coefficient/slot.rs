//! Coefficients resolved once: the typed [`Slot`] of a coefficient, a value its rule admitted
//! ([`Checked`]) and the range a study checked ([`Admitted`]).

use super::{unknown, CoefficientError};

/// The one coefficient lookup of every road: the slot of `name` among `names` (in
/// `Model::coefficients` order), or the unknown-coefficient error with a did-you-mean.
pub fn find_slot<'a, N>(names: N, name: &str) -> Result<Slot, CoefficientError>
where
    N: Iterator<Item = &'a str> + Clone,
{
    match names.clone().position(|n| n == name) {
        Some(i) => Ok(Slot::at(i)),
        None => Err(unknown(name, names)),
    }
}

/// The typed index of a runtime coefficient of a model: its position in
/// `Model::coefficients`, resolved once from a name by `Model::slot`, so that setting it is an
/// index, not a string search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Slot(usize);

impl Slot {
    /// The slot of coefficient `index` of `Model::coefficients`.
    pub fn at(index: usize) -> Slot {
        Slot(index)
    }

    /// Its position in `Model::coefficients`.
    pub fn index(self) -> usize {
        self.0
    }
}

/// A value that the rule of its slot's coefficient admits: made only by `Model::check` (or by a
/// study, inside the range it checked), so `Model::apply` need not check it again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checked {
    slot: Slot,
    value: f64,
}

#[cfg_attr(not(feature = "linalg"), allow(dead_code))]
impl Checked {
    /// Only model-core vouches for a value (after its rule held).
    pub(crate) fn new(slot: Slot, value: f64) -> Checked {
        // `-0.0` is zero: adding `+0.0` drops its sign, so no output echoes `-0`.
        Checked {
            slot,
            value: value + 0.0,
        }
    }

    /// The coefficient it is for.
    pub fn slot(self) -> Slot {
        self.slot
    }

    /// The value.
    pub fn value(self) -> f64 {
        self.value
    }
}

/// The closed range `lo..=hi` of one coefficient whose ends its rule admits. Every rule is an
/// interval (finite, `>= 0`, `> 0`), so every value between the ends is admitted too: a study
/// checks its grid once and then sets refinement and event points inside it without checking
/// again.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(not(feature = "linalg"), allow(dead_code))]
pub(crate) struct Admitted {
    slot: Slot,
    lo: f64,
    hi: f64,
}

#[cfg_attr(not(feature = "linalg"), allow(dead_code))]
impl Admitted {
    /// The range holding just `c`.
    pub(crate) fn of(c: Checked) -> Admitted {
        Admitted {
            slot: c.slot,
            lo: c.value,
            hi: c.value,
        }
    }

    /// The range widened to hold `c` too (`c` of another slot leaves it as it is).
    pub(crate) fn with(self, c: Checked) -> Admitted {
        if c.slot != self.slot {
            return self;
        }
        Admitted {
            slot: self.slot,
            lo: self.lo.min(c.value),
            hi: self.hi.max(c.value),
        }
    }

    /// The slot of the range.
    pub(crate) fn slot(&self) -> Slot {
        self.slot
    }

    /// `value` as a checked value when it lies in the range (`None` outside it or for NaN).
    pub(crate) fn at(&self, value: f64) -> Option<Checked> {
        (self.lo <= value && value <= self.hi).then_some(Checked::new(self.slot, value))
    }
}

#[cfg(test)]
thread_local! {
    /// Rule checks run on this thread (the counting tests read it; not compiled otherwise).
    static VALIDATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Counts one rule check on this thread.
#[cfg(test)]
pub(crate) fn count_validation() {
    VALIDATIONS.with(|c| c.set(c.get() + 1));
}

/// How many rule checks ([`super::Rule::violation`]) this thread has run.
#[cfg(test)]
pub(crate) fn validations() -> usize {
    VALIDATIONS.with(|c| c.get())
}
