//! Loss factors in causal form, and the time-window figure of H_V.

use super::green::{before_the_shear_wave, green_integral, static_beam_transfer};
use super::*;

/// Loss factors (the classic preset: η = 0.02 on the rail, 0.25 on the pad, 1 on the ballast)
/// in the time domain: their causal form gives a causal Green's function — nothing before the
/// shear wave can arrive — whose time integral is the static deflection of the same track with
/// each stiffness k replaced by its causal static value k·φ(0), by the independent static
/// beam elements. (The hysteretic form has no such function: the wheel–rail kernel refused it.)
#[test]
fn loss_factors_in_causal_form_give_a_causal_green_function() {
    let p = Params::preset("classic").unwrap();
    let (x, xi) = (1.5, 0.3);
    // 2 s: below f1 the causal ballast loses its loss, so g decays slower than with the
    // default track's dampers (the integral to 0.6 s is 1.7e-3 short, to 1.2 s 3.9e-4).
    let integral = green_integral(&p, x, xi, 2.0);
    let q = p.for_time_domain();
    let phi0 = |eta: f64| trackvib::loss::factor(&q, eta, C::new(0.0, 0.0), 0.0).re;
    let mut s = p.clone();
    (s.E, s.G, s.kr, s.kb) = (
        p.E * phi0(p.eta_rail),
        p.G * phi0(p.eta_rail),
        p.kr * phi0(p.eta_kr),
        p.kb * phi0(p.eta_kb),
    );
    assert!(p.kx == 0.0 && p.ka == 0.0 && p.ks.is_infinite() && p.kl == 0.0);
    (s.eta_rail, s.eta_kr, s.eta_kb) = (0.0, 0.0, 0.0);
    let stat = static_beam_transfer(&s);
    let rel = (integral - stat).abs() / stat;
    let (early, peak, _) = before_the_shear_wave(&p, xi);
    println!(
        "classic, causal loss (f_eta = {} Hz; static φ: rail {:.3}, pad {:.3}, ballast {:.3}): ∫g = {integral:.6e} m/N vs static beam {stat:.6e} m/N (rel {rel:.1e}); before half the shear wave {:.1e} of the peak; {}",
        q.f_eta,
        phi0(p.eta_rail),
        phi0(p.eta_kr),
        phi0(p.eta_kb),
        early / peak,
        trackvib::loss::time_domain_note(&p, 2000.0).unwrap()
    );
    assert!(rel < 1e-3, "{rel}");
    assert!(early < 1e-2 * peak);
}

/// The time-window figure of H_V says whether the time integral has converged: on the classic
/// track with an undamped rail the waves near pinned-pinned hardly decay, and H_V there
/// changes by more than itself when the window doubles (0.3 → 0.6 s) — the figure must say so
/// (the old one, the size of D's last samples, reported 9e-2). With the classic rail's loss
/// factor (0.02) H_V barely changes, and the figure stays small.
#[test]
fn the_time_window_figure_flags_an_unconverged_moving_receptance() {
    use trackvib::green::Window;
    let freqs: Vec<f64> = (1000..=1150).map(f64::from).collect();
    for (eta_rail, converged) in [(0.0, false), (0.02, true)] {
        let mut p = Params::preset("classic").unwrap();
        p.eta_rail = eta_rail;
        let run = |dur: f64| {
            let w = Window::for_load(1600.0, 80.0, p.d, dur);
            moving::moving_receptance_with(
                &p,
                80.0,
                &freqs,
                &[0.3],
                w,
                dur,
                None,
                Default::default(),
            )
            .unwrap()
        };
        let (a, b) = (run(0.3), run(0.6));
        let change = (0..freqs.len())
            .map(|i| (b.h[0][i] - a.h[0][i]).norm() / b.h[0][i].norm())
            .fold(0.0f64, f64::max);
        println!("classic, eta_rail = {eta_rail}: H_V changes by {change:.2e} from T = 0.3 to 0.6 s; reported time-window figure {:.2e}", a.tail);
        if converged {
            assert!(change < 1e-2 && a.tail < 1e-2, "{change} {}", a.tail);
        } else {
            assert!(change > 1.0 && a.tail > 0.3, "{change} {}", a.tail);
        }
    }
}
