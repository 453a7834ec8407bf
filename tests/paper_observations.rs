//! The paper's §3 observations for its own track (docs/model.md, docs/validation.md), found in the exact
//! receptance of the default model and printed next to the paper's numbers. These are sanity
//! checks, not tuning targets: the paper truncates its track at 50 bays and reads its numbers
//! off plots, so a few hertz of difference are expected (see the table in docs/validation.md).

use trackvib::receptance::{table, Method};
use trackvib::Params;

struct Curve {
    f: Vec<f64>,
    mid: Vec<f64>,
    sleeper: Vec<f64>,
}

fn curve(p: &Params) -> Curve {
    let f: Vec<f64> = (1..=6400).map(|i| f64::from(i) * 0.25).collect();
    let t = table(p, &f, &[p.d / 2.0, 0.0], Method::Periodic, None, &[]).unwrap();
    Curve {
        mid: t.iter().map(|r| r[0].norm()).collect(),
        sleeper: t.iter().map(|r| r[1].norm()).collect(),
        f,
    }
}

/// Local extremum of `a` within [lo, hi] Hz (largest peak or deepest trough).
fn extremum(c: &Curve, a: &[f64], lo: f64, hi: f64, peak: bool) -> f64 {
    let mut best: Option<(f64, f64)> = None;
    for i in 1..a.len() - 1 {
        let is = if peak {
            a[i] > a[i - 1] && a[i] > a[i + 1]
        } else {
            a[i] < a[i - 1] && a[i] < a[i + 1]
        };
        if is && c.f[i] >= lo && c.f[i] <= hi {
            let better = match best {
                None => true,
                Some((_, v)) => (peak && a[i] > v) || (!peak && a[i] < v),
            };
            if better {
                best = Some((c.f[i], a[i]));
            }
        }
    }
    best.unwrap_or_else(|| {
        panic!(
            "no {} in {lo}..{hi} Hz",
            if peak { "peak" } else { "trough" }
        )
    })
    .0
}

fn at(c: &Curve, a: &[f64], f: f64) -> f64 {
    let i = c.f.iter().position(|x| (x - f).abs() < 1e-9).unwrap();
    a[i]
}

#[test]
fn stationary_receptance_features() {
    let p = Params::default();
    let c = curve(&p);
    let rows = [
        (
            "mid-span: resonance",
            120.0,
            extremum(&c, &c.mid, 80.0, 180.0, true),
        ),
        (
            "above sleeper: resonance",
            120.0,
            extremum(&c, &c.sleeper, 80.0, 180.0, true),
        ),
        (
            "mid-span: anti-resonance",
            240.0,
            extremum(&c, &c.mid, 180.0, 350.0, false),
        ),
        (
            "above sleeper: anti-resonance",
            240.0,
            extremum(&c, &c.sleeper, 180.0, 350.0, false),
        ),
        (
            "mid-span: resonance",
            480.0,
            extremum(&c, &c.mid, 380.0, 600.0, true),
        ),
        (
            "above sleeper: resonance",
            480.0,
            extremum(&c, &c.sleeper, 380.0, 600.0, true),
        ),
        (
            "mid-span: pinned-pinned peak",
            1074.0,
            extremum(&c, &c.mid, 950.0, 1200.0, true),
        ),
        (
            "above sleeper: anti-resonance",
            1120.0,
            extremum(&c, &c.sleeper, 1000.0, 1250.0, false),
        ),
    ];
    println!("{:<34} {:>8} {:>10}", "feature", "paper Hz", "trackvib Hz");
    for (name, paper, ours) in rows {
        println!("{name:<34} {paper:>8} {ours:>10}");
    }
    // Tolerances: ±10 % of the paper's value for resonances and pinned-pinned, ±20 % for the
    // broad mid-frequency anti-resonance (the paper says "circa 240 Hz").
    for (name, paper, ours) in rows {
        let tol = if paper == 240.0 { 0.2 } else { 0.1 };
        assert!(
            (ours - paper).abs() <= tol * paper,
            "{name}: {ours} Hz vs paper {paper} Hz"
        );
    }
    // Rise below 50 Hz (ballast and subgrade): the receptance grows as f → 0.
    for (name, a) in [("mid-span", &c.mid), ("above sleeper", &c.sleeper)] {
        let trough = extremum(&c, a, 20.0, 100.0, false);
        println!(
            "{name}: low-frequency trough at {trough} Hz, |H(1 Hz)|/|H(trough)| = {:.3}",
            at(&c, a, 1.0) / at(&c, a, trough)
        );
        assert!(
            trough > 30.0 && trough < 80.0,
            "{name}: trough at {trough} Hz"
        );
        assert!(at(&c, a, 1.0) > 1.05 * at(&c, a, trough));
    }
    // Mid-span moves more than above the sleeper above the anti-resonance, most at pinned-pinned.
    let pp = extremum(&c, &c.mid, 950.0, 1200.0, true);
    let ratio = |f: f64| at(&c, &c.mid, f) / at(&c, &c.sleeper, f);
    let (fmax, _) =
        c.f.iter()
            .filter(|&&f| f > 300.0)
            .map(|&f| (f, ratio(f)))
            .fold((0.0, 0.0), |acc, x| if x.1 > acc.1 { x } else { acc });
    println!("mid-span/above-sleeper ratio is largest at {fmax} Hz ({:.1}), pinned-pinned peak at {pp} Hz", ratio(fmax));
    assert!((fmax - pp).abs() < 25.0);
}

#[test]
fn softer_pad_changes_the_receptance_as_the_paper_says() {
    let stiff = Params::default();
    let mut soft = Params::default();
    soft.set_str("kr=140e6").unwrap();
    let (a, b) = (curve(&soft), curve(&stiff));
    let r_mid = |f: f64| at(&a, &a.mid, f) / at(&b, &b.mid, f);
    let r_sl = |f: f64| at(&a, &a.sleeper, f) / at(&b, &b.sleeper, f);
    let pp = extremum(&b, &b.mid, 950.0, 1200.0, true);
    let anti = extremum(&b, &b.sleeper, 1000.0, 1250.0, false);
    println!("ratio |H(kr = 140 MN/m)| / |H(kr = 280 MN/m)|:");
    for f in [10.0, 50.0, 100.0, 520.0, 700.0, 900.0, pp, anti] {
        println!(
            "  {f:7} Hz: mid-span {:.3}, above sleeper {:.3}",
            r_mid(f),
            r_sl(f)
        );
    }
    // > 1 at low frequency, especially above the sleeper.
    for f in [1.0, 10.0, 50.0, 100.0] {
        assert!(r_mid(f) > 1.0 && r_sl(f) > 1.0, "{f} Hz");
        assert!(r_sl(f) >= r_mid(f), "{f} Hz: stronger above the sleeper");
    }
    // < 1 above the second resonance (480 Hz), mostly at mid-span.
    for f in (500..=1000).step_by(50).map(f64::from) {
        assert!(r_mid(f) < 1.0, "{f} Hz mid-span {}", r_mid(f));
        assert!(r_mid(f) < r_sl(f), "{f} Hz: stronger at mid-span");
    }
    // Weak at pinned-pinned: the peak does not move and the change is smaller than at 520 Hz.
    let pp_soft = extremum(&a, &a.mid, 950.0, 1200.0, true);
    println!("  pinned-pinned peak: {pp} Hz (280 MN/m), {pp_soft} Hz (140 MN/m)");
    assert!((pp - pp_soft).abs() < 10.0);
    assert!((r_mid(pp) - 1.0).abs() < (r_mid(520.0) - 1.0).abs());
    // > 1 at the above-sleeper anti-resonance.
    assert!(r_sl(anti) > 1.0);
}

/// The open points of docs/model.md (kl = ku, cl = cu, kbeta = cbeta = 0): the vertical receptance
/// hardly depends on them, which users are shown rather than told. Prints the largest change
/// of |H| over 1–1600 Hz (mid-span and above a sleeper) for each alternative.
#[test]
fn open_points_barely_change_the_vertical_receptance() {
    let base = curve(&Params::default());
    println!("largest change of |H| over 1-1600 Hz against the default choice:");
    for (set, limit) in [
        ("kl=0", 0.02),
        ("kl=79.2e6", 0.02),
        ("kbeta=1e6", 0.02),
        ("cbeta=1e3", 0.02),
        ("cl=0", 0.15),
    ] {
        let mut p = Params::default();
        p.set_str(set).unwrap();
        let c = curve(&p);
        let (mut worst, mut at_f) = (0.0f64, 0.0);
        for i in 0..c.f.len() {
            for (a, b) in [(c.mid[i], base.mid[i]), (c.sleeper[i], base.sleeper[i])] {
                if (a / b - 1.0).abs() > worst {
                    worst = (a / b - 1.0).abs();
                    at_f = c.f[i];
                }
            }
        }
        println!("  {set:<10} {:5.2} % (at {at_f} Hz)", worst * 100.0);
        assert!(worst < limit, "{set}: {worst}");
    }
}
