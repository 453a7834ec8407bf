use trackvib::{periodic::Frequency, Params};
fn main() {
    for preset in ["mazilu2010", "classic"] {
        let p = Params::preset(preset).unwrap();
        for f in [
            1.0, 100.0, 480.0, 900.0, 1000.0, 1050.0, 1074.0, 1078.0, 1100.0, 1300.0, 1600.0,
        ] {
            let q = Frequency::new(&p, f).unwrap();
            println!(
                "{preset} {f} |lambda| = {:.5} {:.5}",
                q.multipliers[0].norm(),
                q.multipliers[1].norm()
            );
        }
    }
}
