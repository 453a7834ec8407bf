//! The deflection shape of the Shape view (issue 33) against references that share no code
//! with it: the beam-element track of `independent/` along six bays around the load (static,
//! at the pinned-pinned frequency, between), the free span's pinned-pinned frequency, and the
//! support's own response for the sleepers.

mod independent;

use independent as ind;
use num_complex::Complex64 as C;
use trackvib::shape::{shape, Shape};
use trackvib::Params;

/// Elements of the coarsest FE mesh per bay (h = d/48); the finer meshes halve it twice.
const NE: usize = 48;

/// The rail's displacement of the beam-element track (601 bays, free ends) per unit load at
/// `off` coarse elements past a sleeper, at receivers `recv` coarse elements from the load:
/// h = d/48, d/96, d/192, Richardson-extrapolated twice (h², then h⁴), as the cross-check of
/// the transfer receptance does.
fn fe_shape(p: &Params, f: f64, off: usize, recv: &[i64]) -> Vec<C> {
    let k = ind::support_stiffness(p, f);
    let run = |m: usize| {
        let r: Vec<i64> = recv.iter().map(|r| r * m as i64).collect();
        ind::fe_receptances(p, f, NE * m, 300, off * m, &r, &|_| k)
    };
    let (c, fi, ff) = (run(1), run(2), run(4));
    (0..recv.len())
        .map(|i| {
            let r1 = (fi[i] * 4.0 - c[i]) / 3.0;
            let r2 = (ff[i] * 4.0 - fi[i]) / 3.0;
            (r2 * 16.0 - r1) / 15.0
        })
        .collect()
}

/// The shape at the FE's receivers: from 3 bays before the load to 3 after, every 4 coarse
/// elements (d/12 = 5 cm).
fn shape_at_receivers(p: &Params, f: f64, xi: f64) -> (Shape, Vec<i64>) {
    let recv: Vec<i64> = (-36..=36).map(|k| 4 * k).collect();
    let h = p.d / NE as f64;
    let (from, to) = (
        xi + recv[0] as f64 * h,
        xi + recv[recv.len() - 1] as f64 * h,
    );
    (shape(p, f, xi, from, to, recv.len()).unwrap(), recv)
}

/// The rail's displacement along six bays, at rest (f = 0: the static deflection bowl), at the
/// pinned-pinned frequency and at 480 Hz, with the load at mid-span and above a sleeper:
/// within 1e-5 of the largest displacement of the extrapolated beam-element track at every one
/// of the 73 positions.
#[test]
fn the_shape_is_the_beam_element_tracks_along_six_bays() {
    let p = Params::default();
    let pp = ind::span_pinned_pinned_hz(&p);
    let mut worst: f64 = 0.0;
    for f in [0.0, 480.0, pp] {
        for off in [NE / 2, 0] {
            let xi = off as f64 * p.d / NE as f64;
            let (s, recv) = shape_at_receivers(&p, f, xi);
            let fe = fe_shape(&p, f, off, &recv);
            let peak = fe.iter().fold(0.0f64, |m, w| m.max(w.norm()));
            let err = s
                .w_re
                .iter()
                .zip(&s.w_im)
                .zip(&fe)
                .fold(0.0f64, |m, ((re, im), w)| {
                    m.max((C::new(*re, *im) - w).norm())
                });
            println!(
                "shape vs beam FE, f = {f:7.1} Hz, load {xi:.3} m from a sleeper: {:.1e} of the peak {peak:.3e} m/N",
                err / peak
            );
            worst = worst.max(err / peak);
        }
    }
    assert!(worst < 1e-5, "worst {worst:e}");
}

/// The rail above the two sleepers of the loaded bay relative to the load point, the load at
/// mid-span, at f Hz.
fn above_the_sleepers(p: &Params, f: f64) -> f64 {
    let xi = 0.5 * p.d;
    let s = shape(p, f, xi, 0.0, p.d, 21).unwrap();
    let at = |re: f64, im: f64| C::new(re, im).norm();
    let load = at(s.w_re[10], s.w_im[10]);
    let near = (0..2)
        .map(|n| at(s.rail_re[n], s.rail_im[n]))
        .fold(0.0, f64::max);
    near / load
}

/// At the pinned-pinned frequency (of the free span, a textbook formula) with the load at
/// mid-span the rail bends between the sleepers as a standing wave with its nodes near them:
/// the rail above the loaded bay's sleepers moves least there relative to the load point
/// (21 % on the paper's track: its pads let the rail move above the sleeper; 73–96 % at 500,
/// 700 and 1400 Hz), and the stiffer the pads the closer to a node (pads × 10: 5.7 %).
#[test]
fn at_pinned_pinned_the_rail_has_its_nodes_at_the_sleepers() {
    let p = Params::default();
    let pp = ind::span_pinned_pinned_hz(&p);
    let at_pp = above_the_sleepers(&p, pp);
    let off: Vec<f64> = [500.0, 700.0, 1400.0]
        .iter()
        .map(|&f| above_the_sleepers(&p, f))
        .collect();
    let mut stiff = p.clone();
    stiff.set("kr", 10.0 * p.get("kr").unwrap()).unwrap();
    let at_pp_stiff = above_the_sleepers(&stiff, ind::span_pinned_pinned_hz(&stiff));
    println!(
        "rail above the sleepers / load point, load at mid-span: {:.1} % at pinned-pinned ({pp:.0} Hz), {:.0} / {:.0} / {:.0} % at 500 / 700 / 1400 Hz; pads x 10: {:.1} %",
        100.0 * at_pp,
        100.0 * off[0],
        100.0 * off[1],
        100.0 * off[2],
        100.0 * at_pp_stiff
    );
    assert!(at_pp < 0.25, "{at_pp}");
    assert!(off.iter().all(|&r| at_pp < 0.4 * r), "{at_pp} vs {off:?}");
    assert!(at_pp_stiff < 0.5 * at_pp, "{at_pp_stiff} vs {at_pp}");
}

/// Every sleeper block moves as the support's own response says: the sleeper n·d under a load
/// at ξ is the sleeper at 0 under a load at ξ − n·d (the track repeats every bay), which the
/// support receptance computes from a source there, not from the shape's one source.
#[test]
fn each_sleeper_moves_as_the_support_response_says() {
    let p = Params::default();
    let xi = 0.31;
    for f in [0.0, 90.0, 480.0, 1074.0] {
        let s = shape(&p, f, xi, -3.0, 3.6, 50).unwrap();
        let mut worst: f64 = 0.0;
        let mut peak: f64 = 0.0;
        for (n, &xs) in s.sleeper_x.iter().enumerate() {
            let rows = trackvib::support_forces::receptance(&p, &[f], xi - xs).unwrap()[0];
            for (c, re, im) in [
                (0, s.rail_re[n], s.rail_im[n]),
                (2, s.sleeper_re[n], s.sleeper_im[n]),
                (4, s.ballast_re[n], s.ballast_im[n]),
            ] {
                worst = worst.max((rows[c] - C::new(re, im)).norm());
                peak = peak.max(rows[c].norm());
            }
        }
        assert!(s.sleeper_x.len() == 12, "{:?}", s.sleeper_x);
        assert!(worst <= 1e-10 * peak, "f = {f}: {worst:e} of {peak:e}");
    }
}
