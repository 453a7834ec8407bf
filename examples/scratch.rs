use trackvib::{moving, Params};
fn main() {
    let p = Params::default();
    let freqs: Vec<f64> = (1..=1600).map(f64::from).collect();
    for _ in 0..3 {
        moving::moving_receptance(&p, 80.0, &freqs, &[0.3, 0.0]).unwrap();
    }
}
