//! The `trackvib` command line (reference in docs/usage.md). A thin layer: parse, call the library,
//! print CSV. Errors go to stderr with exit code 2 and name the offending flag or parameter.
//! clap parses the flags (a well-kept parser instead of a hand-written one).

use crate::error::Error;
use crate::grid;
use crate::params::Params;
use crate::request::api;
use crate::request::specs;
use clap::{ArgAction, Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use std::io::{Read, Write};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "trackvib",
    version,
    about = "Vertical vibration of railway track (Timoshenko rail on periodic discrete supports)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
struct ModelArgs {
    /// Parameter preset: mazilu2010 (the paper, default), softpad (Fig. 3.2: kr = 140 MN/m) or classic
    #[arg(long)]
    preset: Option<String>,
    /// Model JSON (as exported by the web page); applied on top of --preset
    #[arg(long, value_name = "FILE.json")]
    model: Option<String>,
    /// Override one parameter, NAME=VALUE in SI units (repeatable, applied in order)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
}

// Parsed once per run: the interaction's many options make its variant large, which costs
// nothing here.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
enum Command {
    /// Driving-point receptance H(x, x, f) as CSV: f_hz, then re and im per position (m/N)
    Receptance(ReceptanceArgs),
    /// Moving-load receptance H_V(x, f) as CSV (same columns as receptance), load at speed V
    Moving(MovingArgs),
    /// Loading-point displacement w(Vt, t) as CSV t_s,x_m,w_m for P(t) = cos(2π F t) N from rest
    History(HistoryArgs),
    /// Time-domain Green's functions for a unit impulse at --source: CSV t_s, rail w at --at, and
    /// the support dofs x, z, alpha, u, v of the sleeper that starts --at's bay
    Green(GreenArgs),
    /// The Green's matrix of the track (paper §2) as CSV: one row per receiver position of one
    /// bay, x_m then g(x, x − V t, t) in m/(N s) at t = 0, dt, … (dt in the header)
    Matrix(MatrixArgs),
    /// The support alone as CSV: dynamic stiffness K_ww (N/m) and K_tt (N m/rad), then the
    /// sleeper/ballast dofs x, z, alpha, u, v per unit rail displacement w (re, im); with
    /// --source, the rail w and those dofs at the sleeper x = 0 per unit force on the track
    Support(SupportArgs),
    /// Print the parameter table as CSV (name, paper symbol, value, SI unit, the unit the page
    /// shows with SI = shown × 10^power, group, allowed range, description)
    Params(ParamsArgs),
    /// The sleeper at x = 0 while a load P(t) = P0 + cos(2π F t) moves from X0 at V, as CSV:
    /// t, load position, rail w there, the support dofs, pad and subgrade force (m, rad, N)
    SupportHistory(SupportHistoryArgs),
    /// A wheel rolling at V over the track (wheel–rail interaction on the Green's matrix,
    /// Hertz contact, from static equilibrium) as CSV: t, position, contact force, wheel and
    /// rail displacement, roughness (--output spectrum|harmonics for the spectra or the
    /// sleeper-passing components); a summary goes to stderr
    Interaction(InteractionArgs),
    /// Parameter sweep as CSV (one row per value and frequency): the receptance H(x, x, f) as
    /// PARAM runs over FROM:TO in N steps (--log: log spacing), on all cores
    Sweep(SweepArgs),
    /// The paper's model beside simpler ones (Euler–Bernoulli rail, continuous support, vertical
    /// pad, Zhai's and Nielsen's subgrades) as CSV: H(x, x, f) per model
    Models(ModelsArgs),
    /// Fit model parameters to a measured receptance / mobility / accelerance (least squares
    /// on the log magnitude, bounded); prints name,start,fitted,rel_std_error,sensitivity_db
    Fit(FitArgs),
    /// Dispersion diagram as CSV: Floquet propagation constants per bay of the two
    /// right-going waves (attenuation α in Np, phase β in rad, decay in dB/m)
    Dispersion(DispersionArgs),
    /// Track decay rate per one-third-octave band as CSV: EN 15461 from the transfer
    /// receptances (mid-span excitation) and from the least attenuated Floquet wave, dB/m
    Decay(DecayArgs),
    /// Print the model as JSON (the format --model reads)
    Model(ModelCmdArgs),
}

/// The options of `trackvib receptance`.
#[derive(Args)]
struct ReceptanceArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Frequency grid FMIN:FMAX:DF in Hz (FMAX included)
    #[arg(long, value_name = "FMIN:FMAX:DF")]
    freqs: String,
    /// Positions in m from a sleeper (0 = above a sleeper, d/2 = mid-span); wrapped into the bay
    #[arg(long, value_name = "X1,X2,...", allow_hyphen_values = true)]
    at: String,
    /// periodic (exact infinite track, default) or finite (N bays, free rail ends)
    #[arg(long, default_value = "periodic")]
    method: String,
    /// Number of bays for --method finite
    #[arg(long)]
    bays: Option<usize>,
    /// Source position in m: print the transfer receptance H(x, source) at each --at x
    #[arg(long, value_name = "XI", allow_hyphen_values = true)]
    source: Option<f64>,
    /// A support with its own parameters, SLEEPER:NAME=VALUE,NAME*FACTOR,… (sleeper n sits
    /// at x = n·d; e.g. 0:kb*0.01 hanging sleeper, 0:kr*0.2 soft pad; repeatable); positions
    /// are then along the track, not wrapped
    #[arg(long = "defect", value_name = "SPEC", allow_hyphen_values = true)]
    defect: Vec<String>,
}

/// The options of `trackvib moving`.
#[derive(Args)]
struct MovingArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Load speed V in m/s (0 gives the stationary receptance)
    #[arg(long, value_name = "V")]
    speed: f64,
    /// Frequency grid FMIN:FMAX:DF in Hz (FMAX included)
    #[arg(long, value_name = "FMIN:FMAX:DF")]
    freqs: String,
    /// Positions of the load in m from a sleeper (0 = above a sleeper, d/2 = mid-span)
    #[arg(long, value_name = "X1,X2,...", allow_hyphen_values = true)]
    at: String,
}

/// The options of `trackvib history`.
#[derive(Args)]
struct HistoryArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Load speed V in m/s
    #[arg(long, value_name = "V")]
    speed: f64,
    /// Force frequency F in Hz
    #[arg(long, value_name = "F")]
    freq: f64,
    /// Duration T in s
    #[arg(long, value_name = "T")]
    duration: f64,
    /// Start position of the load in m from a sleeper
    #[arg(
        long,
        value_name = "X",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    x0: f64,
    /// Largest time step in s (the step used divides the bay crossing time d/V)
    #[arg(long, value_name = "DT")]
    dt: Option<f64>,
    /// Constant force added to the harmonic one, N (P = P0 + cos(2π F t))
    #[arg(
        long = "static",
        value_name = "P0",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    static_force: f64,
}

/// The options of `trackvib green`.
#[derive(Args)]
struct GreenArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Receiver position in m
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    at: f64,
    /// Impulse position in m
    #[arg(long, value_name = "XI", allow_hyphen_values = true)]
    source: f64,
    /// Duration in s
    #[arg(long, value_name = "T")]
    duration: f64,
    /// Frequency band to resolve in Hz
    #[arg(long, value_name = "F", default_value_t = 2000.0)]
    band: f64,
}

/// The options of `trackvib matrix`.
#[derive(Args)]
struct MatrixArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Load speed V in m/s (> 0)
    #[arg(long, value_name = "V")]
    speed: f64,
    /// Start position of the load in m from a sleeper
    #[arg(
        long,
        value_name = "X",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    x0: f64,
    /// Longest lag in s
    #[arg(long, value_name = "T")]
    duration: f64,
    /// Frequency band to resolve in Hz
    #[arg(long, value_name = "F", default_value_t = 2000.0)]
    band: f64,
}

/// The options of `trackvib support`.
#[derive(Args)]
struct SupportArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Frequency grid FMIN:FMAX:DF in Hz (FMAX included)
    #[arg(long, value_name = "FMIN:FMAX:DF")]
    freqs: String,
    /// Position of a unit vertical force on the rail, m (0 = above the sleeper)
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    source: Option<f64>,
}

/// The options of `trackvib params`.
#[derive(Args)]
struct ParamsArgs {
    #[command(flatten)]
    model: ModelArgs,
}

/// The options of `trackvib support-history`.
#[derive(Args)]
struct SupportHistoryArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Load speed V in m/s
    #[arg(long, value_name = "V")]
    speed: f64,
    /// Force frequency F in Hz
    #[arg(long, value_name = "F")]
    freq: f64,
    /// Duration T in s
    #[arg(long, value_name = "T")]
    duration: f64,
    /// Start position of the load in m (negative: before the sleeper)
    #[arg(long, value_name = "X", default_value_t = -3.0, allow_hyphen_values = true)]
    x0: f64,
    /// Constant force added to the harmonic one, N
    #[arg(
        long = "static",
        value_name = "P0",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    static_force: f64,
}

/// The options of `trackvib interaction`.
#[derive(Args)]
struct InteractionArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Wheel speed V in m/s (0: standing wheel)
    #[arg(long, value_name = "V")]
    speed: f64,
    /// Rolling time T in s
    #[arg(long, value_name = "T")]
    duration: f64,
    /// Start position in m from a sleeper
    #[arg(
        long,
        value_name = "X",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    x0: f64,
    /// Frequency band resolved in Hz (at least 500)
    #[arg(long, value_name = "F", default_value_t = 2000.0)]
    band: f64,
    /// Memory of the track's Green's function in s (lags kept in the convolution)
    #[arg(long, value_name = "S", default_value_t = crate::wheel_rail::interaction::DEFAULT_MEMORY)]
    memory: f64,
    /// Start of the analysis window (extremes, spectra, harmonics) in s [default: 0.1]
    #[arg(long, value_name = "S")]
    settle: Option<f64>,
    /// Unsprung mass per wheel in kg
    #[arg(long, value_name = "KG", default_value_t = 600.0)]
    wheel_mass: f64,
    /// Static wheel load P in N
    #[arg(long, value_name = "N", default_value_t = 98_100.0)]
    load: f64,
    /// Hertz contact constant C_H in N/m^1.5 (F = C_H δ^1.5)
    #[arg(long, value_name = "C", default_value_t = 1.0236e11)]
    hertz: f64,
    /// Wheel mode at the contact point F:MASS:ZETA (Hz, kg, damping ratio; repeatable)
    #[arg(long = "wheel-mode", value_name = "F:MASS:ZETA")]
    wheel_mode: Vec<String>,
    /// Rail roughness: smooth, harmonic:WAVELENGTH:AMPLITUDE[:PHASE] (m, m, rad),
    /// fra:CLASS[:SEED] (FRA class 1-6 random profile), samples (x m, r m rows of
    /// --roughness-file) or bands[:SEED] (third-octave wavelength m, level dB re 1 µm rows
    /// of --roughness-file)
    #[arg(long, value_name = "SPEC", default_value = "smooth")]
    roughness: String,
    /// CSV file for --roughness samples or bands
    #[arg(long, value_name = "FILE.csv")]
    roughness_file: Option<String>,
    /// What to write: history, spectrum, harmonics, peaks (P1 and P2 of every wheel at every
    /// impact) or sleeper (what the sleeper nearest the first impact passes on while the
    /// wheels go by) (checked before the run)
    #[arg(long, value_name = "WHAT", default_value = "history",
          value_parser = ["history", "spectrum", "harmonics", "peaks", "sleeper"])]
    output: String,
    /// A support with its own parameters, SLEEPER:NAME=VALUE,NAME*FACTOR,… (sleeper n at
    /// n·d; e.g. 5:kb*0.01 hanging sleeper; repeatable)
    #[arg(long = "defect", value_name = "SPEC", allow_hyphen_values = true)]
    defect: Vec<String>,
    /// Further wheels on the same rail, m behind the first, comma-separated (a train's axle
    /// spacing: 2.5,17.5,20 is a four-axle coach's one rail); the same wheel and roughness,
    /// coupled through the track; the CSV gets force_N_2, wheel_m_2, … per wheel
    #[arg(long, value_name = "A1,A2,...", allow_hyphen_values = true)]
    axles: Option<String>,
    /// An impact (repeatable; m and rad): flat:LENGTH[:new|worn[:FIRST[:WHEEL]]],
    /// joint:AT:ANGLE[:ANGLE_OUT[:LENGTH]], step:AT:HEIGHT, gap:AT:LENGTH,
    /// weld:AT:LENGTH:HEIGHT (rail positions from the sleeper the run starts next to)
    #[arg(long = "impact", value_name = "SPEC", allow_hyphen_values = true)]
    impact: Vec<String>,
    /// Wheel rolling radius, m (the geometry of flats, steps and gaps)
    #[arg(long = "wheel-radius", value_name = "M", default_value_t = 0.46)]
    wheel_radius: f64,
    /// A vehicle above the wheels: coach (a passenger coach) or powercar (a high-speed
    /// train's power car, 19.5 t per axle), four axles each; sets the wheels' positions,
    /// unsprung mass and load; --vehicle-file for your own
    #[arg(long, value_name = "PRESET")]
    vehicle: Option<String>,
    /// A vehicle's JSON (the fields of the coach preset, see docs/usage.md)
    #[arg(long = "vehicle-file", value_name = "FILE.json")]
    vehicle_file: Option<String>,
    /// Cars of the vehicle, one after another (coupled if coupler_k or coupler_c > 0)
    #[arg(long, value_name = "N")]
    cars: Option<usize>,
    /// Changes to the vehicle preset: NAME=VALUE or NAME*FACTOR, comma-separated, SI (e.g.
    /// coupler_k=2e6,coupler_c=2e4,c2*2; the names in docs/usage.md)
    #[arg(long = "vehicle-set", value_name = "SPEC")]
    vehicle_set: Option<String>,
}

/// The options of `trackvib sweep`.
#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The parameter to vary (a name of `trackvib params`)
    #[arg(long, value_name = "NAME")]
    param: String,
    /// Range FROM:TO in SI units
    #[arg(long, value_name = "FROM:TO")]
    range: String,
    /// Number of values
    #[arg(long, value_name = "N", default_value_t = 50)]
    n: usize,
    /// Log spacing (both ends > 0)
    #[arg(long)]
    log: bool,
    /// Frequency grid FMIN:FMAX:DF in Hz (FMAX included)
    #[arg(long, value_name = "FMIN:FMAX:DF")]
    freqs: String,
    /// Position x in m (0 above a sleeper, d/2 mid-span)
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    at: f64,
}

/// The options of `trackvib models`.
#[derive(Args)]
struct ModelsArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Frequency grid FMIN:FMAX:DF in Hz (FMAX included)
    #[arg(long, value_name = "FMIN:FMAX:DF")]
    freqs: String,
    /// Position x in m
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    at: f64,
    /// Models to compute (default all): paper, euler-bernoulli, continuous, vertical-pad,
    /// zhai, nielsen
    #[arg(long, value_name = "M1,M2,...")]
    models: Option<String>,
}

/// The options of `trackvib fit`.
#[derive(Args)]
struct FitArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// CSV file: f (Hz), magnitude, optionally phase (degrees)
    #[arg(long, value_name = "FILE")]
    data: String,
    /// What the file holds: receptance (m/N), mobility (m/s/N) or accelerance (m/s²/N)
    #[arg(long, value_name = "Q", default_value = "receptance")]
    quantity: String,
    /// Magnitudes in dB re 1 unit
    #[arg(long)]
    db: bool,
    /// Measuring position x, m (0 above a sleeper, d/2 mid-span)
    #[arg(long, value_name = "X", allow_hyphen_values = true)]
    at: f64,
    /// Parameters to fit with bounds: NAME:LO:HI,... (SI)
    #[arg(long = "fit", value_name = "NAME:LO:HI,...")]
    free: String,
}

/// The options of `trackvib dispersion`.
#[derive(Args)]
struct DispersionArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Frequency grid FMIN:FMAX:DF in Hz (FMAX included)
    #[arg(long, value_name = "FMIN:FMAX:DF")]
    freqs: String,
}

/// The options of `trackvib decay`.
#[derive(Args)]
struct DecayArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Band centres from FMIN to FMAX, Hz
    #[arg(long, value_name = "FMIN:FMAX", default_value = "100:5000")]
    bands: String,
    /// Receiver distances from the excitation in sleeper spans (default: EN 15461's 29)
    #[arg(long, value_name = "S1,S2,...")]
    spans: Option<String>,
    /// Frequencies averaged per band
    #[arg(long, value_name = "N", default_value_t = 10)]
    per_band: usize,
}

/// The options of `trackvib model`.
#[derive(Args)]
struct ModelCmdArgs {
    #[command(flatten)]
    model: ModelArgs,
}

/// P(t) = P0 + cos(2π F t) N, the force of `history` and `support-history`.
fn unit_harmonic(freq: f64, static_force: f64) -> api::Force {
    api::Force::Harmonic {
        freq,
        amplitude: 1.0,
        static_: static_force,
        phase: 0.0,
    }
}

fn defects(specs: &[String]) -> Result<Vec<crate::track::defects::Defect>, Error> {
    specs.iter().map(|s| specs::defect(s)).collect()
}

/// A text file named by `flag`, at most `limit` bytes (a larger one, or a device such as
/// /dev/zero, is refused after reading `limit` + 1 bytes).
fn read_file(path: &str, flag: &str, limit: usize) -> Result<String, Error> {
    let cannot = |e: std::io::Error| Error::input(flag, format!("cannot read '{path}': {e}"));
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(cannot)?
        .take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() > limit {
        return Err(Error::input(
            flag,
            format!("'{path}' is larger than {} MiB", limit >> 20),
        ));
    }
    String::from_utf8(bytes).map_err(|_| Error::input(flag, format!("'{path}' is not UTF-8 text")))
}

fn load_model(args: &ModelArgs) -> Result<Params, Error> {
    let mut p = match &args.preset {
        Some(name) => Params::preset(name)?,
        None => Params::default(),
    };
    if let Some(path) = &args.model {
        let text = read_file(path, "model", api::MAX_MODEL_BYTES)?;
        let mut v: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| Error::input("model", format!("'{path}' is not valid JSON: {e}")))?;
        // A file without its own "preset" builds on --preset.
        if let (Some(obj), Some(name)) = (v.as_object_mut(), &args.preset) {
            obj.entry("preset").or_insert_with(|| name.clone().into());
        }
        p = Params::from_json(&v)?;
    }
    for s in &args.set {
        p.set_str(s)?;
    }
    p.validate()?;
    Ok(p)
}

/// For a time-domain command on a model with loss factors: what their causal form is and how
/// close its receptance is to the hysteretic one, up to `f_hi` Hz.
fn note_loss(p: &Params, f_hi: f64) {
    if let Some(n) = crate::track::loss::time_domain_note(p, f_hi) {
        eprintln!("trackvib: note: {n}");
    }
}

fn run(cli: Cli) -> Result<String, Error> {
    match cli.command {
        Command::Receptance(a) => receptance(a),
        Command::Moving(a) => moving(a),
        Command::History(a) => history(a),
        Command::Green(a) => green(a),
        Command::Matrix(a) => matrix(a),
        Command::Support(a) => support(a),
        Command::Params(a) => params_cmd(a),
        Command::SupportHistory(a) => support_history(a),
        Command::Interaction(a) => interaction(a),
        Command::Sweep(a) => sweep(a),
        Command::Models(a) => models(a),
        Command::Fit(a) => fit(a),
        Command::Dispersion(a) => dispersion(a),
        Command::Decay(a) => decay(a),
        Command::Model(a) => model_cmd(a),
    }
}

/// `trackvib receptance`.
fn receptance(a: ReceptanceArgs) -> Result<String, Error> {
    let ReceptanceArgs {
        model,
        freqs,
        at,
        method: m,
        source,
        bays,
        defect,
    } = a;
    let p = load_model(&model)?;
    let (fmin, fmax, df) = grid::parse_range(&freqs)?;
    let req = api::ReceptanceRequest {
        model: Some(p.to_json()),
        fmin,
        fmax,
        df,
        at: grid::parse_positions(&at, "at")?,
        method: Some(m),
        bays,
        source,
        defects: defects(&defect)?,
    };
    Ok(req.run()?.to_csv())
}

/// `trackvib moving`.
fn moving(a: MovingArgs) -> Result<String, Error> {
    let MovingArgs {
        model,
        speed,
        freqs,
        at,
    } = a;
    let p = load_model(&model)?;
    note_loss(&p, 2000.0);
    let (fmin, fmax, df) = grid::parse_range(&freqs)?;
    let req = api::MovingRequest {
        model: Some(p.to_json()),
        speed,
        fmin,
        fmax,
        df,
        at: grid::parse_positions(&at, "at")?,
        resolution: Default::default(),
    };
    let r = req.run()?;
    eprintln!(
            "trackvib: note: Green's functions on 0-{:.0} Hz (step {:.3} Hz); estimated error {:.1e} (band), {:.1e} (time window)",
            r.window.f_stop, r.window.df, r.band_error, r.tail
        );
    Ok(r.table.to_csv())
}

/// `trackvib history`.
fn history(a: HistoryArgs) -> Result<String, Error> {
    let HistoryArgs {
        model,
        speed,
        freq,
        duration,
        x0,
        dt,
        static_force,
    } = a;
    let p = load_model(&model)?;
    note_loss(&p, 2000.0);
    let req = api::HistoryRequest {
        model: Some(p.to_json()),
        speed,
        force: unit_harmonic(freq, static_force),
        duration,
        x0,
        dt,
        resolution: Default::default(),
    };
    let h = req.run()?;
    eprintln!(
            "trackvib: note: step {:.4e} s, Green's functions on 0-{:.0} Hz; estimated error {:.1e} of max |w| (band)",
            h.t.get(1).copied().unwrap_or(0.0), h.window.f_stop, h.band_error
        );
    Ok(api::history_csv(&h))
}

/// `trackvib green`.
fn green(a: GreenArgs) -> Result<String, Error> {
    let GreenArgs {
        model,
        at,
        source,
        duration,
        band,
    } = a;
    let p = load_model(&model)?;
    note_loss(&p, band);
    let req = api::GreenRequest {
        model: Some(p.to_json()),
        at,
        source,
        duration,
        band,
    };
    let g = req.run()?;
    eprintln!(
            "trackvib: note: Green's functions on 0-{:.0} Hz; estimated error {:.1e} of max |g_w| (band)",
            g.window.f_stop, g.band_error
        );
    Ok(api::green_csv(&g))
}

/// `trackvib matrix`.
fn matrix(a: MatrixArgs) -> Result<String, Error> {
    let MatrixArgs {
        model,
        speed,
        x0,
        duration,
        band,
    } = a;
    let p = load_model(&model)?;
    note_loss(&p, band);
    let req = api::GreensMatrixRequest {
        model: Some(p.to_json()),
        speed,
        x0,
        duration,
        band,
    };
    let m = req.run()?;
    Ok(api::greens_matrix_csv(&m))
}

/// `trackvib support`.
fn support(a: SupportArgs) -> Result<String, Error> {
    let p = load_model(&a.model)?;
    let (fmin, fmax, df) = grid::parse_range(&a.freqs)?;
    let model = Some(p.to_json());
    Ok(match a.source {
        Some(source) => api::support_receptance_csv(
            &api::SupportReceptanceRequest {
                model,
                fmin,
                fmax,
                df,
                source: Some(source),
            }
            .run()?,
        ),
        None => api::support_csv(
            &api::SupportRequest {
                model,
                fmin,
                fmax,
                df,
            }
            .run()?,
        ),
    })
}

/// `trackvib params`.
fn params_cmd(a: ParamsArgs) -> Result<String, Error> {
    let ParamsArgs { model } = a;
    let p = load_model(&model)?;
    Ok(api::params_csv(&p))
}

/// `trackvib support-history`.
fn support_history(a: SupportHistoryArgs) -> Result<String, Error> {
    let SupportHistoryArgs {
        model,
        speed,
        freq,
        duration,
        x0,
        static_force,
    } = a;
    let p = load_model(&model)?;
    note_loss(&p, 2000.0);
    let h = api::SupportHistoryRequest {
        model: Some(p.to_json()),
        speed,
        force: unit_harmonic(freq, static_force),
        duration,
        x0,
        resolution: Default::default(),
    }
    .run()?;
    eprintln!(
            "trackvib: note: step {:.4e} s, Green's functions on 0-{:.0} Hz; estimated error {:.1e} of each row's peak (band)",
            h.t.get(1).copied().unwrap_or(0.0), h.window.f_stop, h.band_error
        );
    Ok(api::support_history_csv(&h))
}

/// `trackvib interaction`: the options as the page's fields ([`api::InteractionSpecs`], the
/// files read), the model, the run, the output asked.
fn interaction(a: InteractionArgs) -> Result<String, Error> {
    let InteractionArgs {
        model,
        speed,
        duration,
        x0,
        band,
        memory,
        settle,
        wheel_mass,
        load,
        hertz,
        wheel_mode,
        roughness,
        roughness_file,
        output,
        defect,
        axles,
        impact,
        wheel_radius,
        vehicle,
        vehicle_file,
        cars,
        vehicle_set,
    } = a;
    let read = |path: &Option<String>, flag: &str, limit: usize| match path {
        Some(path) => read_file(path, flag, limit).map(Some),
        None => Ok(None),
    };
    let mut specs = api::InteractionSpecs {
        speed,
        duration,
        x0,
        band,
        memory,
        settle,
        wheel_mass,
        load,
        hertz,
        wheel_mode,
        roughness,
        roughness_file: None,
        defect,
        axles,
        impact,
        wheel_radius,
        vehicle,
        vehicle_file: None,
        cars,
        vehicle_set,
    };
    // The vehicle first, then the model, then the roughness file. The vehicle's file is read
    // only where it is the vehicle (given with a preset or its changes it is refused unread).
    if specs.vehicle.is_none() && specs.vehicle_set.is_none() {
        specs.vehicle_file = read(&vehicle_file, "vehicle-file", api::MAX_MODEL_BYTES)?;
    } else if vehicle_file.is_some() {
        specs.vehicle_file = Some(String::new());
    }
    specs.check_vehicle()?;
    let p = load_model(&model)?;
    note_loss(&p, band);
    specs.roughness_file = read(&roughness_file, "roughness-file", api::MAX_DATA_BYTES)?;
    if output == "sleeper" && specs.impact.is_empty() {
        return Err(Error::input(
            "output",
            "`output` sleeper is the sleeper nearest the first impact: give an `impact`",
        ));
    }
    let request = api::InteractionRequest {
        model: Some(p.to_json()),
        setup: specs.setup()?,
        resolution: Default::default(),
        error_run: None,
    };
    let r = request.run()?;
    eprintln!("trackvib: {}", api::interaction_summary(&r));
    Ok(match output.as_str() {
        "history" => api::interaction_csv(&r),
        "spectrum" => api::interaction_spectrum_csv(&r),
        "harmonics" => api::interaction_harmonics_csv(&r),
        "peaks" => api::interaction_peaks_csv(&r),
        "sleeper" => api::sleeper_loads_csv(&request.sleeper_loads(&r)?)?,
        other => {
            return Err(Error::input(
                "output",
                format!("'{other}' is not history, spectrum, harmonics, peaks or sleeper"),
            ))
        }
    })
}

/// `trackvib sweep`.
fn sweep(a: SweepArgs) -> Result<String, Error> {
    let SweepArgs {
        model,
        param,
        range,
        n,
        log,
        freqs,
        at,
    } = a;
    let p = load_model(&model)?;
    let (fmin, fmax, df) = grid::parse_range(&freqs)?;
    let (from, to) = specs::pair(&range, "range", "FROM:TO")?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let r = api::SweepRequest {
        model: Some(p.to_json()),
        param,
        values: None,
        from: Some(from),
        to: Some(to),
        n: Some(n),
        log,
        fmin,
        fmax,
        df,
        x: at,
    }
    .run(threads)?;
    Ok(api::sweep_csv(&r))
}

/// `trackvib models`.
fn models(a: ModelsArgs) -> Result<String, Error> {
    let ModelsArgs {
        model,
        freqs,
        at,
        models,
    } = a;
    let p = load_model(&model)?;
    let (fmin, fmax, df) = grid::parse_range(&freqs)?;
    let r = api::ModelsRequest {
        model: Some(p.to_json()),
        fmin,
        fmax,
        df,
        x: at,
        models: models.map(|m| m.split(',').map(|s| s.trim().to_string()).collect()),
    }
    .run()?;
    Ok(api::models_csv(&r))
}

/// `trackvib fit`.
fn fit(a: FitArgs) -> Result<String, Error> {
    let FitArgs {
        model,
        data,
        quantity,
        db,
        at,
        free,
    } = a;
    let p = load_model(&model)?;
    let text = read_file(&data, "data", api::MAX_DATA_BYTES)?;
    let quantity = specs::quantity(&quantity)?;
    let free = specs::fit_ranges(&free)?;
    let (_, r) = api::FitRequest {
        model: Some(p.to_json()),
        data: api::DataSpec::Text { text, quantity, db },
        x: at,
        free,
    }
    .run()?;
    eprintln!(
        "trackvib: note: RMS residual {:.3} dB (start {:.3} dB), {} evaluations, {}",
        r.rms_db, r.rms_start_db, r.evaluations, r.termination
    );
    Ok(api::fit_csv(&r))
}

/// `trackvib dispersion`.
fn dispersion(a: DispersionArgs) -> Result<String, Error> {
    let DispersionArgs { model, freqs } = a;
    let p = load_model(&model)?;
    let (fmin, fmax, df) = grid::parse_range(&freqs)?;
    let (p, waves) = api::DispersionRequest {
        model: Some(p.to_json()),
        fmin,
        fmax,
        df,
    }
    .run()?;
    Ok(api::dispersion_csv(&p, &waves))
}

/// `trackvib decay`.
fn decay(a: DecayArgs) -> Result<String, Error> {
    let DecayArgs {
        model,
        bands,
        spans,
        per_band,
    } = a;
    let p = load_model(&model)?;
    let (lo, hi) = specs::pair(&bands, "bands", "FMIN:FMAX")?;
    let spans = spans
        .map(|s| grid::parse_positions(&s, "spans"))
        .transpose()?;
    let r = api::DecayRequest {
        model: Some(p.to_json()),
        fmin: Some(lo),
        fmax: Some(hi),
        spans,
        per_band: Some(per_band),
    }
    .run()?;
    Ok(api::decay_csv(&r))
}

/// `trackvib model`.
fn model_cmd(a: ModelCmdArgs) -> Result<String, Error> {
    let p = load_model(&a.model)?;
    let mut out = serde_json::to_string_pretty(&p.to_json()).unwrap_or_default();
    out.push('\n');
    Ok(out)
}

/// Runs the CLI with the process arguments.
pub fn main() -> ExitCode {
    // Every value may start with '-' (`--freqs -10:100:1`, `--speed -80`), so that a negative
    // number reaches the range check that names the flag instead of the parser's "unexpected
    // argument".
    let hyphens = |a: clap::Arg| {
        if matches!(a.get_action(), ArgAction::Set | ArgAction::Append) {
            a.allow_hyphen_values(true)
        } else {
            a
        }
    };
    let command = Cli::command().mut_subcommands(|c| c.mut_args(hyphens));
    let cli = Cli::from_arg_matches(&command.get_matches()).unwrap_or_else(|e| e.exit());
    match run(cli) {
        Ok(text) => {
            let mut stdout = std::io::stdout().lock();
            match stdout
                .write_all(text.as_bytes())
                .and_then(|_| stdout.flush())
            {
                Ok(()) => ExitCode::SUCCESS,
                // A reader that stops early (`| head`) is not a failure.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("trackvib: error: cannot write the output: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Err(e) => {
            eprintln!("trackvib: error: {}", crate::request::describe(&e));
            ExitCode::from(2)
        }
    }
}
