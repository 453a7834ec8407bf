//! The paper's observations: the Doppler split of the pinned-pinned peak (Fig. 3.3) and the
//! loading point's modulation (Fig. 3.4).

use super::*;

fn peaks(f: &[f64], a: &[f64], lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (1..a.len() - 1)
        .filter(|&i| a[i] > a[i - 1] && a[i] > a[i + 1] && f[i] >= lo && f[i] <= hi)
        .map(|i| (f[i], a[i]))
        .collect()
}

/// The paper's Fig. 3.3: at 80 m/s the mid-span pinned-pinned peak is replaced by two peaks
/// spaced V/2d from it (paper: 1007 and 1141 Hz); their level falls as the speed rises; the
/// receptance above the sleeper is practically unchanged.
#[test]
fn doppler_splitting_of_the_pinned_pinned_peak() {
    let p = Params::default();
    let f: Vec<f64> = (3600..=4800).map(|i| f64::from(i) * 0.25).collect();
    let stat = trackvib::receptance::table(
        &p,
        &f,
        &[0.3, 0.0],
        trackvib::receptance::Method::Periodic,
        None,
        &[],
    )
    .unwrap();
    let mid0: Vec<f64> = stat.iter().map(|r| r[0].norm()).collect();
    let pp = peaks(&f, &mid0, 1000.0, 1150.0)
        .iter()
        .cloned()
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    println!(
        "stationary pinned-pinned peak: {} Hz, {:.3e} m/N",
        pp.0, pp.1
    );
    let mut last_level = pp.1;
    for v in [40.0, 80.0] {
        let r = moving::moving_receptance(&p, v, &f, &[0.3, 0.0]).unwrap();
        let mid: Vec<f64> = r.h[0].iter().map(|h| h.norm()).collect();
        let split = v / (2.0 * p.d);
        let lower = peaks(&f, &mid, pp.0 - split - 20.0, pp.0 - split + 20.0);
        let upper = peaks(&f, &mid, pp.0 + split - 20.0, pp.0 + split + 20.0);
        assert!(
            lower.len() == 1 && upper.len() == 1,
            "V={v}: {lower:?} {upper:?}"
        );
        let (l, u) = (lower[0], upper[0]);
        println!(
            "V = {v} m/s: peaks {} Hz and {} Hz (expected pp -/+ V/2d = {:.1} / {:.1} Hz; paper at 80 m/s: 1007 / 1141 Hz), levels {:.3e} / {:.3e} m/N",
            l.0, u.0, pp.0 - split, pp.0 + split, l.1, u.1
        );
        // Within 1 Hz (four steps of the 0.25 Hz grid: the two damped peaks' flanks overlap
        // and move each maximum by a fraction of a hertz; measured 0.4 Hz at most).
        assert!((l.0 - (pp.0 - split)).abs() < 1.0 && (u.0 - (pp.0 + split)).abs() < 1.0);
        assert!(l.1.max(u.1) < last_level, "levels fall as the speed rises");
        last_level = l.1.max(u.1);
        // "Practically unchanged" above the sleeper, next to the mid-span change: compare the
        // typical (median) change of |H| over 900–1200 Hz; the largest one sits in the
        // above-sleeper anti-resonance, which the moving load partly fills.
        let changes = |j: usize| {
            let mut c: Vec<f64> = r.h[j]
                .iter()
                .zip(&stat)
                .map(|(a, s)| (a.norm() / s[j].norm() - 1.0).abs())
                .collect();
            c.sort_by(|a, b| a.total_cmp(b));
            (c[c.len() / 2], c[c.len() - 1])
        };
        let (sl, mid) = (changes(1), changes(0));
        println!(
            "  change of |H| over 900-1200 Hz: above the sleeper median {:.1} % (largest {:.1} %), mid-span median {:.1} % (largest {:.1} %)",
            sl.0 * 100.0, sl.1 * 100.0, mid.0 * 100.0, mid.1 * 100.0
        );
        assert!(sl.0 < 0.1 && sl.0 < mid.0);
    }
}

/// The paper's Fig. 3.4: the loading-point displacement is modulated with the sleeper-passing
/// period; at 480 Hz its envelope does not depend on the speed (20 vs 80 m/s), at 1074 Hz it
/// does (lower at 80 m/s).
#[test]
fn speed_matters_at_pinned_pinned_not_at_480_hz() {
    let p = Params::default();
    let env = |v: f64, f: f64| -> (f64, f64) {
        let xs: Vec<f64> = (0..12).map(|i| f64::from(i) * p.d / 12.0).collect();
        let r = moving::moving_receptance(&p, v, &[f], &xs).unwrap();
        let m: Vec<f64> = r.h.iter().map(|h| h[0].norm()).collect();
        (
            m.iter().cloned().fold(f64::MAX, f64::min),
            m.iter().cloned().fold(0.0, f64::max),
        )
    };
    let mut ratios = vec![];
    for f in [480.0, 1074.0] {
        let (a, b) = (env(20.0, f), env(80.0, f));
        println!("f = {f} Hz: envelope |H_V| over a bay, 20 m/s: {:.3e}..{:.3e}; 80 m/s: {:.3e}..{:.3e} m/N", a.0, a.1, b.0, b.1);
        ratios.push(b.1 / a.1);
    }
    println!(
        "ratio of the envelope maxima 80/20 m/s: 480 Hz {:.3}, 1074 Hz {:.3}",
        ratios[0], ratios[1]
    );
    assert!((ratios[0] - 1.0).abs() < 0.05);
    assert!(ratios[1] < 0.8);
}
