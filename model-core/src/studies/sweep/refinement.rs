//! Refinement of one event inside its step: bracketed root finding on a level function of the
//! tracked mode(s), by inverse interpolation or bisection (module docs of the sweep, *Events*).

use super::tracking::*;
use super::*;

/// An event found on the grid, before refinement.
#[derive(Clone, Copy, Debug)]
pub(super) struct RawEvent {
    pub(super) track: usize,
    pub(super) step: usize,
    pub(super) onset: bool,
    pub(super) partner: Option<usize>,
}

/// The function whose sign change marks an event (module docs, *Events*).
#[derive(Clone, Copy, Debug)]
pub(super) enum Level {
    /// `Re (s_u - s_p)^2` of a coalescing pair.
    Pair(usize, usize),
    /// `Re s_u` of a mode damped on its stable side.
    Growth(usize),
    /// `+1` where [`is_unstable`] holds for `s_u`, else `-1` (bisection only).
    Threshold(usize),
}

impl Level {
    fn eval(self, s: &[Complex64]) -> f64 {
        match self {
            Level::Pair(u, p) => (s[u] - s[p]).powu(2).re,
            Level::Growth(u) => s[u].re,
            Level::Threshold(u) => {
                if is_unstable(s[u]) {
                    1.0
                } else {
                    -1.0
                }
            }
        }
    }
}

/// One end of an event's bracket: a value and every track's `s` there.
#[derive(Clone)]
pub(super) struct End {
    pub(super) v: f64,
    pub(super) s: Vec<Complex64>,
    pub(super) f: f64,
}

/// The tracks' `s` at `v` predicted by linear interpolation between `lo` and `hi`.
pub(super) fn interpolated(v: f64, lo: &End, hi: &End) -> Vec<Complex64> {
    let r = (v - lo.v) / (hi.v - lo.v);
    lo.s.iter()
        .zip(&hi.s)
        .map(|(&a, &b)| a + (b - a) * r)
        .collect()
}

/// Checks that a trial value has as many modes as the sweep.
pub(super) fn same_count(found: usize, lo: &End, name: &str, v: f64) -> Result<(), StudyError> {
    if found != lo.s.len() {
        return Err(StudyError::Invalid(format!(
            "{found} modes at {name} = {v} but {} along the sweep",
            lo.s.len()
        )));
    }
    Ok(())
}

/// Every track's `s` at `v`: the eigenvalues there, assigned to the tracks by nearest
/// distance to their linear interpolation between `lo` and `hi`.
pub(super) fn identify<M: Model>(
    model: &mut M,
    (range, name): (&Admitted, &str),
    v: f64,
    lo: &End,
    hi: &End,
    control: &Control,
) -> Result<Vec<Complex64>, StudyError> {
    control.check()?;
    put(model, range, v)?;
    let s = point_values(model)?;
    control.tick(1);
    same_count(s.len(), lo, name, v)?;
    let order = assign(&interpolated(v, lo, hi), &s);
    Ok(order.into_iter().map(|j| s[j]).collect())
}

/// For an event of a track with path `s` in step `k`: the step `i` (`s[i]..s[i + 1]`) where
/// `Re s` changes sign (from `< 0` to `>= 0` on the way from the stable side), when the mode is
/// clearly damped (`Re s < -DAMPED_RELATIVE |s|`, beyond round-off) at some value on the stable side before
/// any other unstable value; None for a neutral (undamped) mode.
pub(super) fn growth_crossing(s: &[Complex64], k: usize, onset: bool) -> Option<usize> {
    let damped = |z: Complex64| z.re < -DAMPED_RELATIVE * z.norm();
    // The values on the stable side, nearest the event first.
    let side: Vec<usize> = if onset {
        (0..=k).rev().collect()
    } else {
        (k + 1..s.len()).collect()
    };
    let mut last_non_negative = if onset { k + 1 } else { k };
    for &j in &side {
        if is_unstable(s[j]) {
            return None;
        }
        if s[j].re < 0.0 {
            // `j` is the first negative value from the event: is the mode damped here or
            // further out before it turns unstable again?
            let mut beyond = side.iter().skip_while(|&&i| i != j);
            let clearly = beyond
                .by_ref()
                .take_while(|&&i| !is_unstable(s[i]))
                .any(|&i| damped(s[i]));
            return clearly.then_some(if onset { j } else { last_non_negative });
        }
        last_non_negative = j;
    }
    None
}

/// A refined event: the crossing of its track, and the coalescence when it is one.
pub(super) struct Refined {
    pub(super) crossing: Crossing,
    pub(super) coalescence: Option<Coalescence>,
}

/// Grid values on each side of an event's bracket whose tracks feed its first interpolation.
pub const NEIGHBOURS: usize = 3;

/// Every track's `s` at grid value `i` of the sweep.
fn at(sweep: &Sweep, i: usize) -> Vec<Complex64> {
    sweep.tracks.iter().map(|t| t.s[i]).collect()
}

/// The bracket end at grid value `i` of the sweep, with `level` evaluated there.
fn end(sweep: &Sweep, i: usize, level: Level) -> End {
    let s = at(sweep, i);
    End {
        v: sweep.values[i],
        f: level.eval(&s),
        s,
    }
}

/// An event's starting bracket on the grid: its level, its ends (grid indices `il`, `ih`) and
/// the end where the level is exactly zero, if any.
struct Bracket {
    level: Level,
    lo: End,
    hi: End,
    il: usize,
    ih: usize,
    exact: Option<End>,
}

/// Chooses the level of an event and the grid step that brackets its zero.
fn bracket(sweep: &Sweep, ev: &RawEvent) -> Bracket {
    let len = sweep.values.len();
    let (k, u) = (ev.step, ev.track);
    // A mode damped on its stable side: bracket its own `Re s = 0`, which may lie a few values
    // before the first value classified unstable (growth below the threshold of
    // `is_unstable` in between). Otherwise a merge of neutral modes, or a neutral mode alone.
    let (mut il, mut ih) = (k, k + 1);
    let mut level = match growth_crossing(&sweep.tracks[u].s, k, ev.onset) {
        Some(j) => {
            (il, ih) = (j, j + 1);
            Level::Growth(u)
        }
        None => match ev.partner {
            Some(p) => Level::Pair(u, p),
            None => Level::Threshold(u),
        },
    };
    let (mut lo, mut hi) = (end(sweep, il, level), end(sweep, ih, level));
    // A merge just before the first point classified unstable (its growth still below the
    // threshold of `is_unstable` there): the zero of the pair's level is one step back.
    if matches!(level, Level::Pair(..)) && lo.f * hi.f >= 0.0 {
        if ev.onset && k > 0 {
            let e = end(sweep, k - 1, level);
            if e.f * hi.f < 0.0 {
                (lo, il) = (e, k - 1);
            }
        } else if !ev.onset && k + 2 < len {
            let e = end(sweep, k + 2, level);
            if e.f * lo.f < 0.0 {
                (hi, ih) = (e, k + 2);
            }
        }
    }
    // `Re s = 0` exactly at a value of the sweep: that value is the crossing.
    let exact = match level {
        Level::Growth(_) if lo.f == 0.0 => Some(lo.clone()),
        Level::Growth(_) if hi.f == 0.0 => Some(hi.clone()),
        _ => None,
    };
    // (NaN products count as no sign change.)
    let opposite = lo.f * hi.f < 0.0;
    if exact.is_none() && !opposite {
        level = Level::Threshold(u);
        lo.f = level.eval(&lo.s);
        hi.f = level.eval(&hi.s);
    }
    Bracket {
        level,
        lo,
        hi,
        il,
        ih,
        exact,
    }
}

/// The level at the grid values around the bracket, known without a solve.
fn known_neighbours(sweep: &Sweep, b: &Bracket) -> Vec<(f64, f64)> {
    let len = sweep.values.len();
    let first = b.il.saturating_sub(NEIGHBOURS);
    let last = (b.ih + NEIGHBOURS).min(len - 1);
    (first..=last)
        .filter(|&i| i != b.il && i != b.ih)
        .map(|i| (sweep.values[i], b.level.eval(&at(sweep, i))))
        .collect()
}

/// The trial values of one iteration: around or at the interpolated estimate, else the midpoint.
fn trials(
    use_estimate: bool,
    known: &[(f64, f64)],
    lo: &End,
    hi: &End,
    tolerance: f64,
) -> [Option<f64>; 2] {
    let mid = 0.5 * (lo.v + hi.v);
    match use_estimate {
        true => match estimate(known, lo, hi) {
            // Close the bracket round a good estimate: two solves, a width of 0.8 tolerance.
            Some((x, err)) if err <= 0.2 * tolerance => {
                [Some(x - 0.4 * tolerance), Some(x + 0.4 * tolerance)]
            }
            Some((x, _)) => [Some(x), None],
            None => [Some(mid), None],
        },
        false => [Some(mid), None],
    }
}

/// Narrows the bracket `b` by solves inside it until it is within the event tolerance, its
/// level is exactly zero at a trial, or the solves run out.
fn narrow<M: Model>(
    model: &mut M,
    (range, name): (&Admitted, &str),
    sweep: &Sweep,
    b: &mut Bracket,
    interpolate: bool,
    options: &SweepOptions,
) -> Result<(), StudyError> {
    let len = sweep.values.len();
    // The tracks at the grid values around the bracket are known without a solve.
    let mut known: Vec<(f64, f64)> = if interpolate {
        known_neighbours(sweep, b)
    } else {
        Vec::new()
    };
    let span = (sweep.values[len - 1] - sweep.values[0]).abs();
    let floor = 1e-3 * span;
    let progress = &options.control;
    let mut solves = 0;
    // Bisect when an iteration and the one before it did not halve the bracket together.
    let (mut width_1, mut width_2) = (f64::INFINITY, f64::INFINITY);
    while b.exact.is_none() && solves < MAX_EVENT_ITERATIONS {
        let width = (b.hi.v - b.lo.v).abs();
        let scale = b.lo.v.abs().max(b.hi.v.abs()).max(floor);
        let tolerance = options.event_tolerance * scale;
        if width <= tolerance {
            break;
        }
        let stalled = width > 0.5 * width_2;
        (width_2, width_1) = (width_1, width);
        let trials = trials(interpolate && !stalled, &known, &b.lo, &b.hi, tolerance);
        let mut moved = false;
        for c in trials.into_iter().flatten() {
            // (a trial outside the bracket narrowed by the first one is not needed)
            let inside = (c - b.lo.v) * (c - b.hi.v) < 0.0;
            if !inside || solves >= MAX_EVENT_ITERATIONS {
                continue;
            }
            let s = identify(model, (range, name), c, &b.lo, &b.hi, progress)?;
            solves += 1;
            moved = true;
            let f = b.level.eval(&s);
            known.push((c, f));
            let e = End { v: c, s, f };
            if f == 0.0 {
                b.exact = Some(e);
                break;
            }
            if f.signum() == b.lo.f.signum() {
                b.lo = e;
            } else {
                b.hi = e;
            }
        }
        if !moved {
            // Rounding leaves no value strictly inside: the bracket is as narrow as it gets.
            break;
        }
    }
    Ok(())
}

/// The refined value of a narrowed bracket: its exact zero, else the secant (when
/// interpolating and inside the bracket) or the midpoint.
fn refined_value(b: &Bracket, interpolate: bool) -> f64 {
    let (lo, hi) = (&b.lo, &b.hi);
    match &b.exact {
        Some(e) => e.v,
        None if interpolate => {
            let secant = (lo.v * hi.f - hi.v * lo.f) / (hi.f - lo.f);
            if secant.is_finite() && (secant - lo.v) * (secant - hi.v) <= 0.0 {
                secant
            } else {
                0.5 * (lo.v + hi.v)
            }
        }
        None => 0.5 * (lo.v + hi.v),
    }
}

/// Refines one event inside its step (module docs, *Events*).
pub(super) fn refine<M: Model>(
    model: &mut M,
    range: &Admitted,
    sweep: &Sweep,
    ev: &RawEvent,
    options: &SweepOptions,
) -> Result<Refined, StudyError> {
    let name = sweep.coefficient.as_str();
    let mut b = bracket(sweep, ev);
    let smooth = !matches!(b.level, Level::Threshold(_));
    let interpolate = smooth && options.event_search == EventSearch::Interpolation;
    narrow(model, (range, name), sweep, &mut b, interpolate, options)?;
    let value = refined_value(&b, interpolate);
    at_value(
        model,
        (range, name),
        sweep,
        ev,
        value,
        (&b.lo, &b.hi),
        options,
    )
}

/// The event's crossing (and coalescence) at its refined `value`: the modes there and their
/// vectors for the wave, from one vector solve.
fn at_value<M: Model>(
    model: &mut M,
    (range, name): (&Admitted, &str),
    sweep: &Sweep,
    ev: &RawEvent,
    value: f64,
    (lo, hi): (&End, &End),
    options: &SweepOptions,
) -> Result<Refined, StudyError> {
    let len = sweep.values.len();
    let (k, u) = (ev.step, ev.track);
    let progress = &options.control;
    // The modes at the refined value and their vectors for the wave, from one vector solve.
    put(model, range, value)?;
    let sol = solve_model(model, Want::RIGHT)?;
    progress.tick(1);
    same_count(sol.s.len(), lo, name, value)?;
    let order = assign(&interpolated(value, lo, hi), &sol.s);
    let (su, sp) = (sol.s[order[u]], ev.partner.map(|p| sol.s[order[p]]));
    let (s_u, column) = match (sp, ev.partner) {
        (Some(z), Some(p)) if z.re > su.re => (z, order[p]),
        _ => (su, order[u]),
    };
    let wave = sol
        .right
        .as_ref()
        .filter(|x| column < x.ncols())
        .and_then(|x| disc_wave(&model.layout(), &x.column(column).into_owned()));
    let crossing = Crossing {
        value,
        kind: if ev.onset {
            CrossingKind::Onset
        } else {
            CrossingKind::Restabilization
        },
        s: s_u,
        frequency_hz: frequency_hz(s_u),
        wave,
        partner: ev.partner,
        step: (0..len - 1)
            .find(|&i| (value - sweep.values[i]) * (value - sweep.values[i + 1]) <= 0.0)
            .unwrap_or(k),
    };
    let coalescence = ev.partner.map(|p| Coalescence {
        value,
        tracks: [u, p],
        frequency_hz: frequency_hz(s_u),
        kind: if ev.onset {
            CoalescenceKind::Merge
        } else {
            CoalescenceKind::Split
        },
        wave,
    });
    Ok(Refined {
        crossing,
        coalescence,
    })
}

/// The zero of the inverse interpolant (`v` as a polynomial in the level `f`) through the
/// bracket's ends and the known points nearest it, with the change from dropping the farthest
/// of those as its error estimate (infinite with the ends alone: the secant). Points that would
/// make `f` non-monotone along `v` are dropped; None when the zero is not inside the bracket.
pub(super) fn estimate(known: &[(f64, f64)], lo: &End, hi: &End) -> Option<(f64, f64)> {
    let (a, b) = (lo.v.min(hi.v), lo.v.max(hi.v));
    let dist = |v: f64| (a - v).max(v - b).max(0.0);
    let mut others: Vec<(f64, f64)> = known
        .iter()
        .copied()
        .filter(|&(v, f)| f.is_finite() && v != lo.v && v != hi.v)
        .collect();
    others.sort_by(|x, y| dist(x.0).total_cmp(&dist(y.0)));
    others.truncate(2 * NEIGHBOURS);
    let rising = (hi.f - lo.f) * (hi.v - lo.v) > 0.0;
    let mut pts = vec![(lo.v, lo.f), (hi.v, hi.f)];
    for p in others {
        pts.push(p);
        let mut sorted = pts.clone();
        sorted.sort_by(|x, y| x.0.total_cmp(&y.0));
        let monotone = sorted
            .windows(2)
            .all(|w| (w[1].1 > w[0].1) == rising && w[1].1 != w[0].1);
        if !monotone {
            pts.pop();
        }
    }
    let x = inverse_zero(&pts);
    if !(x.is_finite() && a < x && x < b) {
        return None;
    }
    let err = if pts.len() > 2 {
        (x - inverse_zero(&pts[..pts.len() - 1])).abs()
    } else {
        f64::INFINITY
    };
    Some((x, err))
}

/// Neville's scheme for the polynomial `v(f)` through `pts` (`(v, f)`, distinct `f`) at `f = 0`.
pub(super) fn inverse_zero(pts: &[(f64, f64)]) -> f64 {
    let mut p: Vec<f64> = pts.iter().map(|q| q.0).collect();
    let n = pts.len();
    for m in 1..n {
        for i in 0..n - m {
            let (yi, yj) = (pts[i].1, pts[i + m].1);
            p[i] = (yi * p[i + 1] - yj * p[i]) / (yi - yj);
        }
    }
    p[0]
}
