//! The mass, damping and stiffness matrices of a car and of coupled cars (10 dofs per car,
//! the module's conventions).

use super::Vehicle;
use nalgebra::{DMatrix, DVector};

impl Vehicle {
    /// M, C, K of `cars` cars joined by the couplings (10 dofs per car, car by car).
    pub(super) fn train_matrices(&self, cars: usize) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n1 = 10;
        let n = n1 * cars;
        let (mut m, mut c, mut k) = (
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
        );
        let (m1, c1, k1) = self.car_matrices();
        for car in 0..cars {
            let o = n1 * car;
            m.view_mut((o, o), (n1, n1)).copy_from(&m1);
            c.view_mut((o, o), (n1, n1)).copy_from(&c1);
            k.view_mut((o, o), (n1, n1)).copy_from(&k1);
        }
        // A coupling: body `car` at +L/2 from its centre (behind) to body `car + 1` at −L/2.
        let half_l = 0.5 * self.car_length();
        for car in 1..cars {
            let (a, b) = (n1 * (car - 1), n1 * car);
            let mut e = DVector::zeros(n);
            e[a] = 1.0;
            e[a + 1] = half_l;
            e[b] = -1.0;
            e[b + 1] = half_l;
            let ee = &e * e.transpose();
            k += 0.5 * self.coupler_k * &ee;
            c += 0.5 * self.coupler_c * ee;
        }
        (m, c, k)
    }

    /// One car's M, C, K (10 dofs: body z, β; bogie 1 z, β; bogie 2 z, β; wheelsets 1–4).
    pub(super) fn car_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let (lb, lt) = (self.bogie_half, self.axle_half);
        let n = 10;
        let mut m = DMatrix::zeros(n, n);
        for (i, v) in [
            self.body_mass,
            self.body_pitch,
            self.bogie_mass,
            self.bogie_pitch,
            self.bogie_mass,
            self.bogie_pitch,
            self.wheelset_mass,
            self.wheelset_mass,
            self.wheelset_mass,
            self.wheelset_mass,
        ]
        .iter()
        .enumerate()
        {
            m[(i, i)] = 0.5 * v; // one rail: half the car
        }
        let (mut c, mut k) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        // A spring between the point ξ of a lower body and of an upper one: e·q is its
        // compression (lower down minus upper down).
        let mut spring = |lower: &[(usize, f64)], upper: &[(usize, f64)], ks: f64, cs: f64| {
            let mut e = DVector::zeros(n);
            for &(i, w) in lower {
                e[i] += w;
            }
            for &(i, w) in upper {
                e[i] -= w;
            }
            k += ks * &e * e.transpose();
            c += cs * &e * e.transpose();
        };
        let body_c = lb + lt;
        for (b, centre) in [(2usize, lt), (4usize, 2.0 * lb + lt)] {
            // Secondary: bogie centre below the body point above it.
            spring(
                &[(b, 1.0)],
                &[(0, 1.0), (1, centre - body_c)],
                self.k2,
                self.c2,
            );
            for (w, xi) in [(0usize, centre - lt), (1usize, centre + lt)] {
                let wheelset = 6 + (b - 2) + w;
                spring(
                    &[(wheelset, 1.0)],
                    &[(b, 1.0), (b + 1, xi - centre)],
                    self.k1,
                    self.c1,
                );
            }
        }
        (m, c, k)
    }
}
