//! The events of a tracked sweep: found on the grid, then refined and given their waves in one
//! parallel batch with the wave samples of every track.

use super::refinement::*;
use super::tracking::*;
use super::*;

/// Onsets, restabilizations and coalescences between consecutive values of the tracked paths.
pub(super) fn raw_events(len: usize, tracks: &[Track]) -> Vec<RawEvent> {
    let mut out = Vec::new();
    let n = tracks.len();
    for k in 0..len.saturating_sub(1) {
        for u in 0..n {
            let (a, b) = (tracks[u].s[k], tracks[u].s[k + 1]);
            let (ua, ub) = (is_unstable(a), is_unstable(b));
            if ua == ub {
                continue;
            }
            // The partner: the mirror image -sigma + i omega of the unstable end.
            let (at, s_u) = if ub { (k + 1, b) } else { (k, a) };
            let mirror = Complex64::new(-s_u.re, s_u.im);
            let partner = (0..n).filter(|&p| p != u).min_by(|&p, &q| {
                (tracks[p].s[at] - mirror)
                    .norm()
                    .total_cmp(&(tracks[q].s[at] - mirror).norm())
            });
            let partner = partner.filter(|&p| {
                (tracks[p].s[at] - mirror).norm() <= 1e-6 * s_u.norm()
                    && !is_unstable(tracks[p].s[k])
                    && !is_unstable(tracks[p].s[k + 1])
            });
            out.push(RawEvent {
                track: u,
                step: k,
                onset: ub,
                partner,
            });
        }
    }
    out
}

/// Work done after tracking, in one parallel batch: refining an event, or the waves of the
/// tracks that report one at a value (the value's index and those tracks).
pub(super) enum Job {
    Event(RawEvent),
    Waves(usize, Vec<usize>),
}

/// What a [`Job`] gives.
pub(super) enum Done {
    Event(Box<Refined>),
    Waves(Vec<Option<DiscWave>>),
}

/// Per track, the value indices whose wave it reports: the first and last value, and the
/// growth peak of a track that turns unstable.
fn wanted_samples(sweep: &Sweep) -> Vec<Vec<usize>> {
    let last = sweep.values.len() - 1;
    sweep
        .tracks
        .iter()
        .map(|t| {
            let mut w = vec![0, last];
            if t.s.iter().any(|&s| is_unstable(s)) {
                w.push(t.peak());
            }
            w.sort_unstable();
            w.dedup();
            w
        })
        .collect()
}

/// The jobs of the batch: every event, and (without vectors everywhere) the waves wanted at
/// each value; with vectors everywhere the samples are filled from the waves already known.
fn plan_jobs(sweep: &mut Sweep, wanted: &[Vec<usize>], options: &SweepOptions) -> Vec<Job> {
    let mut jobs: Vec<Job> = raw_events(sweep.values.len(), &sweep.tracks)
        .into_iter()
        .map(Job::Event)
        .collect();
    if options.vectors_everywhere {
        for (t, idx) in sweep.tracks.iter_mut().zip(wanted) {
            t.samples = idx
                .iter()
                .map(|&index| WaveSample {
                    index,
                    wave: t.waves[index],
                })
                .collect();
        }
    } else {
        // Per value index: the tracks that need a wave there.
        let mut points: Vec<(usize, Vec<usize>)> = Vec::new();
        for (t, idx) in wanted.iter().enumerate() {
            for &i in idx {
                match points.binary_search_by_key(&i, |p| p.0) {
                    Ok(k) => points[k].1.push(t),
                    Err(k) => points.insert(k, (i, vec![t])),
                }
            }
        }
        jobs.extend(points.into_iter().map(|(i, ts)| Job::Waves(i, ts)));
    }
    jobs
}

/// Runs one job on the model `m`.
fn run_job<M: Model>(
    m: &mut M,
    range: &Admitted,
    shared: &Sweep,
    layout: &Layout,
    job: &Job,
    options: &SweepOptions,
) -> Result<Done, StudyError> {
    match job {
        Job::Event(ev) => Ok(Done::Event(Box::new(refine(
            m, range, shared, ev, options,
        )?))),
        Job::Waves(i, ts) => {
            options.control.check()?;
            put(m, range, shared.values[*i])?;
            let s: Vec<Complex64> = ts.iter().map(|&t| shared.tracks[t].s[*i]).collect();
            let x = vectors_for(m, &s)?;
            options.control.tick(1);
            Ok(Done::Waves(
                (0..ts.len())
                    .map(|c| disc_wave(layout, &x.column(c).into_owned()))
                    .collect(),
            ))
        }
    }
}

/// Puts the jobs' results into `sweep`: crossings on their tracks, wave samples, and the
/// coalescences in order of value.
fn apply_done(sweep: &mut Sweep, jobs: &[Job], done: Vec<Done>) {
    let mut coalescences = Vec::new();
    for (job, result) in jobs.iter().zip(done) {
        match (job, result) {
            (Job::Event(ev), Done::Event(r)) => {
                let track = &mut sweep.tracks[ev.track];
                match r.crossing.kind {
                    CrossingKind::Onset => track.onsets.push(r.crossing.value),
                    CrossingKind::Restabilization => track.restabilizations.push(r.crossing.value),
                }
                track.crossings.push(r.crossing);
                coalescences.extend(r.coalescence);
            }
            (Job::Waves(i, ts), Done::Waves(ws)) => {
                for (&t, wave) in ts.iter().zip(ws) {
                    sweep.tracks[t].samples.push(WaveSample { index: *i, wave });
                }
            }
            _ => unreachable!("each job gives its own kind of result"),
        }
    }
    coalescences.sort_by(|a, b| a.value.total_cmp(&b.value).then(a.tracks.cmp(&b.tracks)));
    sweep.coalescences = coalescences;
}

/// Refines every event of `sweep` and fills [`Track::samples`] (the wave at the first and last
/// value of every track and at the growth peak of every track that turns unstable); returns
/// the number of vector solves.
pub(super) fn events_and_waves<M: Model + Clone>(
    model: &M,
    range: &Admitted,
    sweep: &mut Sweep,
    options: &SweepOptions,
) -> Result<usize, StudyError> {
    let wanted = wanted_samples(sweep);
    let jobs = plan_jobs(sweep, &wanted, options);
    let layout = model.layout();
    let shared: &Sweep = sweep;
    let run = |m: &mut M, job: &Job| run_job(m, range, shared, &layout, job, options);
    let done: Vec<Done> = if options.parallel {
        par_each(model, jobs.len(), |m, k| run(m, &jobs[k]))?
    } else {
        let mut m = model.clone();
        jobs.iter()
            .map(|job| run(&mut m, job))
            .collect::<Result<_, _>>()?
    };
    apply_done(sweep, &jobs, done);
    // One vector solve a job: at each refined event and at each value reporting waves.
    Ok(jobs.len())
}
