use super::*;

#[test]
fn vary_parses_each_distribution_and_truncation() {
    let s = parse_vary("mu=uniform(0.1,0.5)").unwrap();
    assert_eq!(s.distribution, Distribution::Uniform { lo: 0.1, hi: 0.5 });
    let s = parse_vary("k_l = normal(1.215e10, 1e9)[1e10,1.4e10]").unwrap();
    assert_eq!(s.coefficient, "k_l");
    assert_eq!(s.truncate, Some([1e10, 1.4e10]));
    assert!(parse_vary("t=triangular(1,2,4)").is_ok());
    assert!(parse_vary("t=lognormal(1,0.1)").is_ok());
}

#[test]
fn vary_errors_name_the_number() {
    let e = parse_vary("mu=normal(0.3,-1)").unwrap_err();
    assert!(e.message.contains("sd = -1"), "{e}");
    let e = parse_vary("mu=uniform(0.5,0.1)").unwrap_err();
    assert!(e.message.contains("lo = 0.5"), "{e}");
    let e = parse_vary("mu=gamma(1,2)").unwrap_err();
    assert!(e.message.contains("gamma"), "{e}");
    let e = parse_vary("mu=normal(0.3,0.1)[0.5,0.2]").unwrap_err();
    assert!(e.message.contains("truncation lo = 0.5"), "{e}");
    let e = parse_vary("mu=normal(0,1)[50,60]").unwrap_err();
    assert!(e.message.contains("keeps"), "{e}");
    assert!(parse_vary("mu=uniform(0.1,nan)").is_err());
    assert!(parse_vary("mu").is_err());
}

#[test]
fn inverse_cdf_and_cdf_agree_inside_the_truncation() {
    let s = parse_vary("x=normal(1,2)[0,3]").unwrap();
    let d = Sampler::new(&s).unwrap();
    for u in [0.01, 0.3, 0.5, 0.9, 0.999] {
        let x = d.at(u);
        assert!((0.0..=3.0).contains(&x));
        assert!((d.unit(x) - u).abs() < 1e-9, "{u} {x}");
    }
}
