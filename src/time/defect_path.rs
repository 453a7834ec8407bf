//! The defects' part of the rail displacement under moving contacts, in the time domain:
//! the per-line Woodbury correction of [`crate::track::defects`] along the contacts' path as sliding
//! sums on top of the periodic Green's matrix (the wheel–rail interaction uses it). Several
//! contacts on one path (a train's wheels, each a whole number of steps behind the first)
//! share the sums: the correction ΔH = Φ(x) M Φ(ξ)ᵀ separates receiver from source, so every
//! wheel's force enters one sum per line and every wheel reads it at its own place.

use crate::error::Error;
use crate::params::Params;
use crate::track::defects::{bilinear, check, Defect, DefectFrequency};
use crate::track::periodic::Frequency;
use num_complex::Complex64 as C64;

/// M y for the column-major-by-rows layout of [`bilinear`]: (M y)_r = Σ_c m[r n + c] y_c.
fn mat_vec(m: &[C64], y: &[C64], out: &mut [C64]) {
    for (o, row) in out.iter_mut().zip(m.chunks_exact(y.len())) {
        *o = row.iter().zip(y).map(|(a, b)| a * b).sum();
    }
}

/// Σ x_r y_r (no conjugate).
fn dot(x: &[C64], y: &[C64]) -> C64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// Most stored complex numbers of a moving contact's defect tables (memory bound, 16 B each).
const MAX_TABLE: usize = 20_000_000;

/// One spectral line of the defect correction along a moving contact's path.
struct PathLine {
    om: f64,
    /// Window weight w_k and w_k (½dt − Σ_j c_j e^{iΩ t_j} dt) for the instantaneous part.
    weight: f64,
    inst: C64,
    /// M, column-major.
    m: Vec<C64>,
    /// First rows of the right/left-decaying solutions at the kernel's local positions.
    row_r: Vec<[C64; 2]>,
    row_l: Vec<[C64; 2]>,
    /// Per defect and bay b of the path (from `bay_min`): R_R^{b−b_a} a_R or R_L^{-(b_a−b)} a_L.
    amp: Vec<Vec<[C64; 4]>>,
    /// Σ_{j=n−L}^{n−1} Φ(x_j)ᵀ e^{−iΩ t_j} F_j dt.
    sum: Vec<C64>,
    /// e^{−iΩ dt}, and e^{−iΩ t_j} at j = n (entering) and j = n − L (leaving).
    rot: C64,
    ph_new: C64,
    ph_old: C64,
}

/// Where a moving contact's path runs, for its defect tables: the defects and their support
/// parameters, the kernel's local positions, the bays visited and the time partition.
struct PathGeometry<'a> {
    defects: &'a [Defect],
    supports: Vec<Params>,
    locals: &'a [f64],
    defect_bays: Vec<i64>,
    bay_min: i64,
    nbays: usize,
    dt: f64,
    lags: usize,
}

impl PathLine {
    /// Line `om` (window weight `weight`) of the defect correction along the path.
    fn new(q: &Frequency, om: f64, weight: f64, g: &PathGeometry) -> Result<Self, Error> {
        let (locals, n_local, dt, lags) = (g.locals, g.locals.len(), g.dt, g.lags);
        let (defect_bays, bay_min, nbays) = (&g.defect_bays, g.bay_min, g.nbays);
        let kernel_sum = |om: f64| crate::time::samples::trapezoid_phasor_sum(om, dt, lags as f64);
        let with = DefectFrequency::new(q, g.defects, &g.supports)?;
        let ts = q.rail.transfer(if n_local > 1 {
            locals[1] - locals[0]
        } else {
            0.0
        });
        let mut tr = q.rail.transfer_row(locals[0]);
        let (mut row_r, mut row_l) = (Vec::with_capacity(n_local), Vec::with_capacity(n_local));
        for s in 0..n_local {
            if s > 0 {
                tr = crate::track::rail::row_times(tr, &ts);
            }
            row_r.push(q.right_row(tr));
            row_l.push(q.left_row(tr));
        }
        let amp = with
            .sources
            .iter()
            .zip(defect_bays)
            .map(|(src, &ba)| {
                (0..nbays)
                    .map(|i| {
                        let b = bay_min + i as i64;
                        let m = if b >= ba {
                            crate::track::periodic::mat_pow(q.right_step(), (b - ba) as u64)
                                * src.a_r
                        } else {
                            crate::track::periodic::mat_pow(q.left_step(), (ba - b) as u64)
                                * src.a_l
                        };
                        [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]
                    })
                    .collect()
            })
            .collect();
        Ok(PathLine {
            om,
            weight,
            inst: weight * (0.5 * dt - kernel_sum(om)),
            m: with.m.as_slice().to_vec(),
            row_r,
            row_l,
            amp,
            sum: vec![C64::new(0.0, 0.0); 2 * g.defects.len()],
            rot: C64::from_polar(1.0, -om * dt),
            ph_new: C64::new(1.0, 0.0),
            ph_old: C64::from_polar(1.0, om * lags as f64 * dt),
        })
    }
}

/// The defects' part of the rail displacement under moving contacts: with the correction
/// ΔH = Φ(x) M Φ(ξ)ᵀ per line, Σ_b Σ_j Δg(x_{a,n}, x_{b,j}, t_n − t_j) F_{b,j} dt over the
/// kernel's memory is Re Σ_k w_k e^{iΩ_k t_n} Φ_k(x_{a,n}) M_k S_k(n) with S_k a sliding sum
/// over the last `lags` steps of every wheel b (the total force F = P before t = 0: the
/// steady state of the moving static loads); the lag-0 term carries the same static
/// correction as the periodic kernel.
pub(crate) struct DefectPath {
    lines: Vec<PathLine>,
    /// ΔH(x, x, 0) line (exact static correction), weight unused.
    zero: PathLine,
    defect_bays: Vec<i64>,
    bay0: i64,
    bay_min: i64,
    first: usize,
    n_local: usize,
    lags: usize,
    dt: f64,
    moving: bool,
    /// Steps each contact is behind the first (`[0]` for a lone wheel).
    behind: Vec<usize>,
    /// Φ(x) of every line and contact at the step last predicted (line-major, then contact):
    /// the same rows enter the sums when that step's forces are pushed.
    entering: Vec<C64>,
    entering_step: Option<usize>,
}

/// What [`DefectPath::predict`] gives at a step: per contact a, the displacement from the
/// forces already known, and a's instantaneous compliance (to its own force of this step).
pub(crate) struct Prediction {
    pub known: Vec<f64>,
    pub inst: Vec<f64>,
}

impl DefectPath {
    /// For the path of a kernel (`locals` from the sleeper of x0's bay `bay0`, step n at local
    /// index (first + n) mod N), `steps` steps, `weights` per line of `spectrum`, contacts
    /// `behind` steps behind the first.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        p: &Params,
        defects: &[Defect],
        spectrum: &crate::time::plan::Spectrum,
        weights: &[f64],
        locals: &[f64],
        first: usize,
        bay0: i64,
        dt: f64,
        lags: usize,
        steps: usize,
        load: f64,
        moving: bool,
        behind: &[usize],
    ) -> Result<Self, Error> {
        let supports = check(p, defects)?;
        let n_local = locals.len();
        let bay_of = |n: i64| {
            if moving {
                bay0 + (first as i64 + n).div_euclid(n_local as i64)
            } else {
                bay0
            }
        };
        let last = behind.iter().copied().max().unwrap_or(0) as i64;
        let bay_min = bay_of(-(lags as i64) - last);
        let bay_max = bay_of(steps as i64);
        let nbays = (bay_max - bay_min + 1) as usize;
        let cells = (spectrum.lines.len() + 1) * defects.len() * nbays * 4;
        if cells > MAX_TABLE {
            return Err(Error::input(
                "defect",
                format!("{} defects over {nbays} bays need {cells} table entries (at most {MAX_TABLE}); shorten the run or use fewer defects", defects.len()),
            ));
        }
        let g = PathGeometry {
            defects,
            supports,
            locals,
            defect_bays: defects.iter().map(|d| d.sleeper).collect(),
            bay_min,
            nbays,
            dt,
            lags,
        };
        // Lines outside this window's band carry nothing.
        let lines = spectrum
            .lines
            .iter()
            .zip(weights)
            .filter(|(_, &w)| w != 0.0)
            .map(|(l, &w)| PathLine::new(&l.q, l.om, w, &g))
            .collect::<Result<Vec<_>, _>>()?;
        let zero = PathLine::new(&Frequency::new(p, 0.0)?, 0.0, 0.0, &g)?;
        let mut path = DefectPath {
            lines,
            zero,
            defect_bays: g.defect_bays,
            bay0,
            bay_min,
            first,
            n_local,
            lags,
            dt,
            moving,
            behind: behind.to_vec(),
            entering: Vec::new(),
            entering_step: None,
        };
        for j in -(lags as i64)..0 {
            for b in 0..behind.len() {
                path.add(j, b, load, 1.0, None);
            }
        }
        Ok(path)
    }

    /// Φ(x_n) of one line (rail w at the path's step n per unit force/moment at each defect).
    fn phi(&self, line: &PathLine, (idx, b): (usize, i64), out: &mut [C64]) {
        for (a, &ba) in self.defect_bays.iter().enumerate() {
            let row = if b >= ba {
                line.row_r[idx]
            } else {
                line.row_l[idx]
            };
            let m = &line.amp[a][(b - self.bay_min) as usize];
            out[2 * a] = row[0] * m[0] + row[1] * m[2];
            out[2 * a + 1] = row[0] * m[1] + row[1] * m[3];
        }
    }

    /// Local position index and bay of the path's step n.
    fn at(&self, n: i64) -> (usize, i64) {
        let k = self.first as i64 + n;
        let idx = k.rem_euclid(self.n_local as i64) as usize;
        if self.moving {
            (idx, self.bay0 + k.div_euclid(self.n_local as i64))
        } else {
            (idx, self.bay0)
        }
    }

    /// Adds sign·Φ(x_{b,j})ᵀ e^{−iΩ t_j} F_j dt of contact b to every line's sliding sum;
    /// e^{−iΩ t_j} from the running phasors of [`DefectPath::push`] (`cached`: at the entering
    /// or the leaving step) or computed.
    fn add(&mut self, j: i64, b: usize, force: f64, sign: f64, cached: Option<bool>) {
        let mut ph = vec![C64::new(0.0, 0.0); 2 * self.defect_bays.len()];
        let t = j as f64 * self.dt;
        let at = self.at(j - self.behind[b] as i64);
        for k in 0..self.lines.len() {
            self.phi(&self.lines[k], at, &mut ph);
            let line = &mut self.lines[k];
            let e = match cached {
                Some(true) => line.ph_new,
                Some(false) => line.ph_old,
                None => C64::from_polar(1.0, -line.om * t),
            };
            let c = e * (sign * force * self.dt);
            for (s, v) in line.sum.iter_mut().zip(&ph) {
                *s += v * c;
            }
        }
    }

    /// At step n before the forces are known: the defects' displacement under each contact
    /// from the past forces, and its instantaneous compliance ([`Prediction`]). The other
    /// contacts' forces of this step act through the lag-0 terms with their previous ones,
    /// `prev` (as the pair kernels' lag 0: a wave needs longer than a step between wheels);
    /// that part is in `known`. Per line, M Φ(x_a) once per contact: sᵀ M Φ_a, Φ_aᵀ M Φ_a and
    /// (Σ_{b≠a} F_b Φ_b)ᵀ M Φ_a are then dot products, so the work grows with the contacts.
    pub(crate) fn predict(&mut self, n: usize, prev: &[f64]) -> Prediction {
        let (nd, w) = (2 * self.defect_bays.len(), self.behind.len());
        let mut known = vec![0.0; w];
        let mut inst = vec![0.0; w];
        let at: Vec<(usize, i64)> = self
            .behind
            .iter()
            .map(|&b| self.at(n as i64 - b as i64))
            .collect();
        let mut ph = std::mem::take(&mut self.entering);
        ph.clear();
        ph.resize(self.lines.len() * w * nd, C64::new(0.0, 0.0));
        let (mut mph, mut all) = (vec![C64::new(0.0, 0.0); nd], vec![C64::new(0.0, 0.0); nd]);
        for (line, block) in self.lines.iter().zip(ph.chunks_exact_mut(w * nd)) {
            for (a, out) in block.chunks_exact_mut(nd).enumerate() {
                self.phi(line, at[a], out);
            }
            // Σ_b F_b Φ_b: each contact's cross part is this less its own.
            if w > 1 {
                all.iter_mut().for_each(|x| *x = C64::new(0.0, 0.0));
                for (b, row) in block.chunks_exact(nd).enumerate() {
                    for (s, v) in all.iter_mut().zip(row) {
                        *s += v * prev[b];
                    }
                }
            }
            for a in 0..w {
                mat_vec(&line.m, &block[a * nd..(a + 1) * nd], &mut mph);
                let v = dot(&line.sum, &mph);
                known[a] += line.weight * (line.ph_new.conj() * v).re;
                inst[a] += (dot(&block[a * nd..(a + 1) * nd], &mph) * line.inst).re;
                if w > 1 {
                    let c = dot(&all, &mph) - dot(&block[a * nd..(a + 1) * nd], &mph) * prev[a];
                    known[a] += (c * line.inst).re;
                }
            }
        }
        self.entering = ph;
        self.entering_step = Some(n);
        let mut zero = vec![vec![C64::new(0.0, 0.0); nd]; w];
        for a in 0..w {
            self.phi(&self.zero, at[a], &mut zero[a]);
        }
        for a in 0..w {
            for b in 0..w {
                let v = bilinear(&self.zero.m, &zero[b], &zero[a]).re;
                if a == b {
                    inst[a] += v;
                } else {
                    known[a] += v * prev[b];
                }
            }
        }
        Prediction { known, inst }
    }

    /// Records the contacts' forces at step n: they enter the sums, the ones `lags` steps
    /// back (`old`) leave.
    pub(crate) fn push(&mut self, n: usize, force: &[f64], old: &[f64]) {
        let (nd, w) = (2 * self.defect_bays.len(), self.behind.len());
        for b in 0..w {
            if self.entering_step == Some(n) {
                // The rows of this step, from the prediction.
                for (line, block) in self
                    .lines
                    .iter_mut()
                    .zip(self.entering.chunks_exact(w * nd))
                {
                    let c = line.ph_new * (force[b] * self.dt);
                    for (s, v) in line.sum.iter_mut().zip(&block[b * nd..(b + 1) * nd]) {
                        *s += v * c;
                    }
                }
            } else {
                self.add(n as i64, b, force[b], 1.0, Some(true));
            }
            self.add(n as i64 - self.lags as i64, b, old[b], -1.0, Some(false));
        }
        // Advance the phasors to step n + 1 (exact every 256 steps, else by rotation).
        let (next, back) = (
            (n + 1) as f64 * self.dt,
            (n + 1) as f64 * self.dt - self.lags as f64 * self.dt,
        );
        for line in &mut self.lines {
            if (n + 1).is_multiple_of(256) {
                line.ph_new = C64::from_polar(1.0, -line.om * next);
                line.ph_old = C64::from_polar(1.0, -line.om * back);
            } else {
                line.ph_new *= line.rot;
                line.ph_old *= line.rot;
            }
        }
    }
}
