//! Same input and seed: the same recorded content; another seed: another search.

use super::*;

#[test]
fn same_input_and_seed_give_the_same_content() {
    let dir = TempDir::new("determinism");
    let run = |name: &str, seed: &str| {
        let file = dir.join(name);
        let out = caging(&[
            "plan",
            "cylinder",
            "--solver",
            "ga",
            "--seed",
            seed,
            "--save",
            file.to_str().unwrap(),
        ]);
        assert_eq!(out.code, 0, "{}", out.stderr);
        Recording::read(&file).unwrap().content()
    };
    let (a, b, c) = (run("a.rrd", "11"), run("b.rrd", "11"), run("c.rrd", "12"));
    assert!(a.len() > 100);
    assert_eq!(a.len(), b.len(), "same seed: same number of values");
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((&x.0, &x.1, &x.2), (&y.0, &y.1, &y.2));
        assert!(
            x.3.to_data() == y.3.to_data(),
            "{} {:?} {}: values differ between two runs with the same seed",
            x.0,
            x.1,
            x.2
        );
    }
    let differs = a.len() != c.len()
        || a.iter().zip(&c).any(|(x, y)| {
            (&x.0, &x.1, &x.2) != (&y.0, &y.1, &y.2) || x.3.to_data() != y.3.to_data()
        });
    assert!(
        differs,
        "a different seed must change the recorded search (or the comparison is blind)"
    );
}
