//! The cars' states and their exact steps for contact forces linear over a step (the
//! module's integration).

use super::Vehicle;
use nalgebra::{DMatrix, DVector};

/// The cars' states and exact steps: one group per car, or one for the whole train when the
/// cars are coupled (every group has the same matrices).
pub(crate) struct VehicleState {
    phi: DMatrix<f64>,
    g0: DMatrix<f64>,
    g1: DMatrix<f64>,
    /// Wheels per group (4 per car).
    wheels: usize,
    /// Per group: 20 states per car (10 displacements, 10 velocities).
    x: Vec<DVector<f64>>,
    /// Per group: its wheels' force deviations at the last step.
    f: Vec<Vec<f64>>,
}

impl VehicleState {
    /// At rest in static equilibrium but for the wheelsets moving at `v0[a]` m/s.
    pub(crate) fn new(vehicle: &Vehicle, dt: f64, v0: &[f64]) -> Self {
        let cars = if vehicle.coupled() { vehicle.cars } else { 1 };
        let groups = vehicle.cars / cars;
        let (m, c, k) = vehicle.train_matrices(cars);
        let (n, nw) = (10 * cars, 4 * cars);
        let wheelset = |w: usize| 10 * (w / 4) + 6 + w % 4;
        let minv = m
            .clone()
            .try_inverse()
            .unwrap_or_else(|| DMatrix::zeros(n, n));
        // ẋ = A x + B u, u̇ = s, ṡ = 0 (u: the wheels' force deviations pushing the wheelsets
        // up, linear over the step with slope s): one autonomous linear system.
        let na = 2 * n + 2 * nw;
        let mut a = DMatrix::zeros(na, na);
        a.view_mut((0, n), (n, n))
            .copy_from(&DMatrix::identity(n, n));
        a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * &k));
        a.view_mut((n, n), (n, n)).copy_from(&(-&minv * &c));
        for w in 0..nw {
            for i in 0..n {
                a[(n + i, 2 * n + w)] = -minv[(i, wheelset(w))];
            }
            a[(2 * n + w, 2 * n + nw + w)] = 1.0;
        }
        // One RK4 substep of h on a linear system: R = I + hA + (hA)²/2 + (hA)³/6 + (hA)⁴/24.
        let sub = 50u32;
        let ha = a * (dt / sub as f64);
        let eye = DMatrix::<f64>::identity(na, na);
        let r = &eye + &ha * (&eye + &ha * (&eye + &ha * (&eye + &ha * 0.25) * (1.0 / 3.0)) * 0.5);
        // R⁵⁰ by repeated squaring.
        let (mut full, mut base, mut e) = (eye, r, sub);
        while e > 0 {
            if e & 1 == 1 {
                full = &full * &base;
            }
            base = &base * &base;
            e >>= 1;
        }
        let phi = full.view((0, 0), (2 * n, 2 * n)).into_owned();
        // Γ₀: the force 1 − τ/dt (u = 1, s = −1/dt); Γ₁: τ/dt (u = 0, s = 1/dt).
        let (mut g0, mut g1) = (DMatrix::zeros(2 * n, nw), DMatrix::zeros(2 * n, nw));
        for w in 0..nw {
            let (u, slope) = (full.column(2 * n + w), full.column(2 * n + nw + w));
            for i in 0..2 * n {
                g0[(i, w)] = u[i] - slope[i] / dt;
                g1[(i, w)] = slope[i] / dt;
            }
        }
        // The suspended bodies at rest: on a periodic track their steady motion is tiny (the
        // suspensions filter the sleeper passing), so a start moving with the wheels would
        // only set them swinging at their own slow modes.
        let x = (0..groups)
            .map(|g| {
                let mut s = DVector::zeros(2 * n);
                for w in 0..nw {
                    s[n + wheelset(w)] = v0.get(nw * g + w).copied().unwrap_or(0.0);
                }
                s
            })
            .collect();
        VehicleState {
            phi,
            g0,
            g1,
            wheels: nw,
            x,
            f: vec![vec![0.0; nw]; groups],
        }
    }

    /// Wheels that move together (a car's four, or every wheel of coupled cars).
    pub(crate) fn group_size(&self) -> usize {
        self.wheels
    }

    fn row(&self, a: usize) -> usize {
        let w = a % self.wheels;
        10 * (w / 4) + 6 + w % 4
    }

    /// Wheel a's displacement at the next step as its known part and the compliances to its
    /// group's force deviations: z_a = z*_a − Σ_b c_ab f_b (c_ab = 0 across groups).
    pub(crate) fn predict(&self, a: usize) -> (f64, Vec<f64>) {
        let (g, row) = (a / self.wheels, self.row(a));
        let x = &self.x[g];
        let mut z = 0.0;
        for j in 0..x.len() {
            z += self.phi[(row, j)] * x[j];
        }
        for (b, fb) in self.f[g].iter().enumerate() {
            z += self.g0[(row, b)] * fb;
        }
        let c = (0..self.wheels).map(|b| -self.g1[(row, b)]).collect();
        (z, c)
    }

    /// Advances every group with the new force deviations (one per wheel, in order).
    pub(crate) fn advance(&mut self, f: &[f64]) {
        let nw = self.wheels;
        for (g, x) in self.x.iter_mut().enumerate() {
            let fg = &f[nw * g..nw * (g + 1)];
            let mut next = &self.phi * &*x;
            for (w, (old, new)) in self.f[g].iter().zip(fg).enumerate() {
                next += self.g0.column(w) * *old + self.g1.column(w) * *new;
            }
            *x = next;
            self.f[g].copy_from_slice(fg);
        }
    }

    /// Wheel a's displacement, m.
    pub(crate) fn displacement(&self, a: usize) -> f64 {
        self.x[a / self.wheels][self.row(a)]
    }

    /// Car `car`'s body bounce and pitch, then each bogie's (m, rad; the first 6 dofs of
    /// its 10).
    pub(crate) fn body(&self, car: usize) -> [f64; 6] {
        let per = self.wheels / 4;
        let (x, o) = (&self.x[car / per], 10 * (car % per));
        std::array::from_fn(|i| x[o + i])
    }
}
