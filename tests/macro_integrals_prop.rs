//! The closed-form integrator the macro calls at compile time
//! (`model_core::__private::integrals::exact::integrate_product` on `Basis::terms`) against high-order
//! Gauss-Legendre quadrature of the pointwise functions (`Basis::eval`), on random basis pairs,
//! random derivative orders and intervals, pads and discs up to 60 functions.

use model_core::__private::basis::{Basis, CyclicBasis, FreeFreeBasis};
use model_core::__private::integrals::exact::integrate_product;
use model_core::__private::integrals::gauss::{order_for, GaussRule};
use proptest::prelude::*;

/// A random disc or pad with one of its functions.
#[derive(Clone, Debug)]
struct Pick {
    basis: Basis,
    j: usize,
}

fn disc() -> impl Strategy<Value = Pick> {
    (0.5f64..2.0, 1usize..=30)
        .prop_flat_map(|(length, pairs)| (Just(length), Just(2 * pairs), 0..2 * pairs))
        .prop_map(|(length, n, j)| Pick {
            basis: Basis::Cyclic(CyclicBasis { length, n }),
            j,
        })
}

fn pad() -> impl Strategy<Value = Pick> {
    (0.05f64..0.4, -0.2f64..0.2, 2usize..=60)
        .prop_flat_map(|(l, c, n)| (Just(l), Just(c), Just(n), 0..n))
        .prop_map(|(l, c, n, j)| Pick {
            basis: Basis::FreeFree(FreeFreeBasis::new(l, c, n)),
            j,
        })
}

/// The interval a Galerkin term of this pair integrates over: the pad's span when a pad is
/// involved (its functions live there), otherwise the whole disc or a random part of it.
fn interval(a: &Pick, b: &Pick, lo: f64, hi: f64) -> (f64, f64) {
    let span = |p: &Pick| match &p.basis {
        Basis::FreeFree(f) => Some((f.centre - f.length / 2.0, f.centre + f.length / 2.0)),
        _ => None,
    };
    if let Some(s) = span(a).or_else(|| span(b)) {
        return s;
    }
    let Basis::Cyclic(d) = &a.basis else {
        unreachable!()
    };
    let (x0, x1) = (lo.min(hi), lo.max(hi));
    if x1 - x0 < 0.05 {
        (-d.length / 2.0, d.length / 2.0)
    } else {
        (x0 * d.length / 2.0, x1 * d.length / 2.0)
    }
}

fn rate(b: &Basis) -> f64 {
    (0..b.len()).map(|j| b.wavenumber(j)).fold(0.0, f64::max)
}

/// `(integral, ||f|| ||g||)` by Gauss-Legendre with twice the order the runtime road uses.
fn quadrature(f: &Pick, df: u32, g: &Pick, dg: u32, a: f64, b: f64) -> (f64, f64) {
    let n = 2 * order_for(rate(&f.basis) + rate(&g.basis), 0.5 * (b - a)) + 40;
    let (x, w) = GaussRule::new(n).on(a, b);
    let (mut fg, mut ff, mut gg) = (0.0, 0.0, 0.0);
    for (x, w) in x.iter().zip(&w) {
        let u = f.basis.eval(f.j, df, *x);
        let v = g.basis.eval(g.j, dg, *x);
        fg += w * u * v;
        ff += w * u * u;
        gg += w * v * v;
    }
    (fg, (ff * gg).sqrt())
}

fn pair() -> impl Strategy<Value = (Pick, Pick)> {
    prop_oneof![
        (disc(), disc()).prop_map(|(a, b)| {
            // Same disc: Galerkin pairs share one basis.
            let Basis::Cyclic(d) = &a.basis else {
                unreachable!()
            };
            let n = d.n;
            let j = b.j % n;
            (
                a.clone(),
                Pick {
                    basis: a.basis.clone(),
                    j,
                },
            )
        }),
        (pad(), 0usize..60).prop_map(|(a, k)| {
            let n = a.basis.len();
            (
                a.clone(),
                Pick {
                    basis: a.basis.clone(),
                    j: k % n,
                },
            )
        }),
        (pad(), disc()),
        (disc(), pad()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn exact_matches_quadrature(
        (f, g) in pair(),
        df in 0u32..=3,
        dg in 0u32..=3,
        lo in -1.0f64..1.0,
        hi in -1.0f64..1.0,
    ) {
        let (a, b) = interval(&f, &g, lo, hi);
        let tf = f.basis.terms(f.j, df);
        let tg = g.basis.terms(g.j, dg);
        let exact = integrate_product(&tf, &tg, a, b);
        let (quad, scale) = quadrature(&f, df, &g, dg, a, b);
        let err = (exact - quad).abs();
        prop_assert!(
            err <= 1e-10 * scale + 1e-300,
            "exact {exact:e} vs quadrature {quad:e} (error {:e} of ||f|| ||g|| = {scale:e}) on [{a}, {b}]",
            err / scale
        );
    }
}

/// The largest cases on purpose: 60-function pads and discs, highest functions, all
/// derivative orders the Galerkin terms use.
#[test]
fn sixty_functions_at_the_top_of_the_basis() {
    let pads = [0.05, 0.25, 0.4].map(|l| Basis::FreeFree(FreeFreeBasis::new(l, 0.01, 60)));
    let disc = Basis::Cyclic(CyclicBasis {
        length: 1.301,
        n: 60,
    });
    for p in &pads {
        let Basis::FreeFree(fp) = p else {
            unreachable!()
        };
        let (a, b) = (fp.centre - fp.length / 2.0, fp.centre + fp.length / 2.0);
        for (f, g) in [(p, p), (p, &disc), (&disc, p)] {
            for (i, j) in [(59, 59), (58, 59), (59, 2), (0, 58), (57, 1)] {
                for (df, dg) in [(0, 0), (0, 1), (1, 0), (2, 2)] {
                    let pf = Pick {
                        basis: f.clone(),
                        j: i,
                    };
                    let pg = Pick {
                        basis: g.clone(),
                        j,
                    };
                    let exact = integrate_product(&f.terms(i, df), &g.terms(j, dg), a, b);
                    let (quad, scale) = quadrature(&pf, df, &pg, dg, a, b);
                    assert!(
                        (exact - quad).abs() <= 1e-10 * scale,
                        "l = {}, ({i}, {j}), d = ({df}, {dg}): {exact:e} vs {quad:e}",
                        fp.length
                    );
                }
            }
        }
    }
}
