use trackvib::{moving, Params};
fn main() {
    let p = Params::default();
    let freqs = [10.0, 100.0, 480.0, 1011.0, 1145.0, 1074.0, 1600.0];
    for v in [20.0, 80.0] {
        let base = moving::Window::for_load(1600.0, v, p.d, 0.5);
        let a =
            moving::moving_receptance_with(&p, v, &freqs, &[0.3, 0.0], base, 0.5, None).unwrap();
        for dur in [0.2, 0.3] {
            let w = moving::Window {
                df: 1.0 / (dur + 0.5),
                ..base
            };
            let b =
                moving::moving_receptance_with(&p, v, &freqs, &[0.3, 0.0], w, dur, None).unwrap();
            let diffs: Vec<String> = (0..freqs.len())
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|(i, j)| format!("{:.1e}", (a.h[j][i] - b.h[j][i]).norm() / a.h[j][i].norm()))
                .collect();
            println!(
                "V={v} dur {dur}: tail {:.1e}; vs 0.5 s: {}",
                b.tail,
                diffs.join(" ")
            );
        }
    }
}
