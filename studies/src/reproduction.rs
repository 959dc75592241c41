//! The reproduction study: the paper's Tables 1 and 2 with the reference runner, for
//! both couplings, and the measurements that explain every gap, as the Markdown of
//! `docs/reproduction.md` ([`report`]). `cargo run --release -p studies --bin reproduce`
//! writes it; a test keeps the committed file current.

use crate::paper::{self, Case, H, Method, Outcome, Published};
use crane::control::{
    ForceSource, Law, Lei, LeiParams, LeiReading, Measurement, TdeSmc, TdeSmcParams, Wu, WuParams,
    WuReading,
};
use crane::metrics::Metrics;
use crane::plant::{CraneParams, State};
use crane::runner::Coupling;
use crane::trajectory::{Trajectory, TrajectoryParams};
use std::fmt::Write;

/// Gap rule of the issue: 10 % of the paper's value (t_s, E_ss; M_p with a floor of
/// 0.1 percentage points, since 10 % of 0 is 0), 0.3° for angles (`metric`: `"t_s"`,
/// `"M_p"`, `"θ_max"`, `"E_ss"`).
pub fn is_gap(metric: &str, ours: f64, paper: f64) -> bool {
    let tolerance = match metric {
        "θ_max" => 0.3,
        "M_p" => (0.1 * paper.abs()).max(0.1),
        _ => 0.1 * paper.abs(),
    };
    (ours - paper).abs() > tolerance
}

fn run(case: Case, method: Method, coupling: Coupling) -> Outcome {
    paper::simulate(case, method, coupling).unwrap_or_else(|f| {
        panic!(
            "{} {}: {} at t = {} s",
            case.name(),
            method.name(),
            f.error,
            f.t
        )
    })
}

fn run_law(case: Case, law: Law) -> Option<Outcome> {
    paper::simulate_with(case, law, Coupling::GaussSeidel).ok()
}

fn ts(t: Option<f64>) -> String {
    t.map_or("N/A".into(), |t| format!("{t:.2}"))
}

/// Where the explanation of a gap in `method`'s `metric` stands.
fn note(method: Method, metric: &str) -> &'static str {
    match (method, metric) {
        (Method::Wu, _) => "E",
        (Method::Lei, _) => "F",
        (_, "M_p") => "C",
        (_, "E_ss") => "D",
        (Method::ProposedPrinted, _) => "A",
        (Method::ProposedReproduced, _) => "B",
    }
}

/// One table row: ours next to the paper's, gaps flagged with their explanation.
fn row(out: &mut String, case: Case, method: Method, m: &Metrics, p: &Published, extra: &str) {
    let cell = |ours: Option<f64>, paper: Option<f64>, metric: &str, digits: usize| {
        let ours_s = ours.map_or("N/A".into(), |v| format!("{v:.digits$}"));
        let paper_s = paper.map_or("–".into(), |v| format!("{v:.digits$}"));
        let flag = match (ours, paper) {
            (Some(o), Some(p)) if is_gap(metric, o, p) => {
                format!(" [{}]", note(method, metric))
            }
            _ => String::new(),
        };
        format!("{ours_s}{flag} | {paper_s}")
    };
    let t_s_paper = match (case, p.settling_time) {
        (Case::Disturbed, None) => None,
        (_, t) => t,
    };
    let t_s = match (m.settling_time, t_s_paper, case) {
        (None, None, Case::Disturbed) => "N/A | N/A".into(),
        (ours, paper, _) => cell(ours, paper, "t_s", 2),
    };
    let m_p = cell(Some(m.overshoot), p.overshoot, "M_p", 2);
    let theta = cell(Some(m.theta_max_deg), Some(p.theta_max_deg), "θ_max", 2);
    let e_ss = cell(Some(m.steady_state_error), p.steady_state_error, "E_ss", 3);
    let _ = writeln!(
        out,
        "| {} | {} | {t_s} | {m_p} | {theta} | {e_ss} |{extra}",
        case.name(),
        method.name()
    );
}

fn tables(out: &mut String) -> Vec<(Case, Method, Outcome)> {
    let mut gs_runs = Vec::new();
    for coupling in Coupling::ALL {
        let jacobi = coupling == Coupling::Jacobi;
        let _ = writeln!(out, "\n## {} coupling\n", coupling.name());
        if jacobi {
            let _ = writeln!(
                out,
                "The last column is the largest `|x_Jacobi − x_GS|` over the 20 s.\n"
            );
        }
        let _ = write!(
            out,
            "| case | method | t_s ours (s) | paper | M_p ours (%) | paper | θ_max ours (°) | paper | E_ss ours (m) | paper |"
        );
        let _ = writeln!(out, "{}", if jacobi { " max Δx vs GS (m) |" } else { "" });
        let _ = writeln!(
            out,
            "|---|---|---|---|---|---|---|---|---|---|{}",
            if jacobi { "---|" } else { "" }
        );
        for case in Case::ALL {
            for method in Method::ALL {
                let o = run(case, method, coupling);
                let extra = if jacobi {
                    let gs = &find(&gs_runs, case, method).trace;
                    let dx = o
                        .trace
                        .plant
                        .iter()
                        .zip(&gs.plant)
                        .fold(0.0_f64, |d, (a, b)| d.max((a.state.x - b.state.x).abs()));
                    format!(" {dx:.1e} |")
                } else {
                    String::new()
                };
                row(
                    out,
                    case,
                    method,
                    &o.metrics,
                    &method.published(case),
                    &extra,
                );
                if !jacobi {
                    gs_runs.push((case, method, o));
                }
            }
        }
    }
    gs_runs
}

fn find(runs: &[(Case, Method, Outcome)], case: Case, method: Method) -> &Outcome {
    &runs
        .iter()
        .find(|(c, m, _)| *c == case && *m == method)
        .unwrap()
        .2
}

fn peak(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |m, v| m.max(v.abs()))
}

/// Largest cart acceleration averaged over 50 ms [m/s²]: the swing answers to the
/// slow acceleration, not to the sliding mode's switching from one step to the next.
fn peak_cart_acceleration(o: &Outcome) -> f64 {
    let window = (0.05 / H).round() as usize;
    let v: Vec<f64> = o.trace.plant.iter().map(|y| y.state.v).collect();
    peak(
        v.windows(window + 1)
            .map(|w| (w[window] - w[0]) / (window as f64 * H)),
    )
}

/// The paper's TDE-SMC with ϵ = 4 (the reproducing preset), after `edit`.
fn proposed(edit: impl FnOnce(&mut TdeSmcParams)) -> Law {
    let mut params = TdeSmcParams::PAPER;
    params.trajectory.epsilon = TrajectoryParams::EPSILON_REPRODUCED;
    edit(&mut params);
    Law::TdeSmc(TdeSmc::new(params).unwrap())
}

fn explain_printed_epsilon(out: &mut String, runs: &[(Case, Method, Outcome)]) {
    let o = find(runs, Case::Nominal, Method::ProposedPrinted);
    let c0 = o.trace.control[0];
    let f_peak = peak(o.trace.control.iter().map(|c| c.force));
    let a_peak = peak_cart_acceleration(o);
    let _ = writeln!(
        out,
        "\n### A. ϵ = 0.1 as printed: the reference starts {x0:.4} m ahead of the cart\n\n\
         Measured in the nominal case: `x_r(0) = {x0:.4} m`, so `e(0) = {e0:.4} m` and \
         `s(0) = {s0:.2} m/s`; the first force is `F(0) = {f0:.0} N` (peak |F| = {f_peak:.0} N), \
         the cart's peak acceleration (over 50 ms) is {a_peak:.1} m/s² and the payload swings \
         to {th:.2}°. The jump makes the cart settle early ({t_s} s) but with a swing {ratio:.1} \
         times the paper's. \
         No bounded-force crane does this: the paper's figures must come from a trajectory that \
         starts at the cart, which ϵ ≈ 4 does (section G).",
        x0 = c0.x_ref,
        e0 = c0.e,
        s0 = c0.s,
        f0 = c0.force,
        th = o.metrics.theta_max_deg,
        t_s = ts(o.metrics.settling_time),
        ratio = o.metrics.theta_max_deg
            / Method::ProposedPrinted
                .published(Case::Nominal)
                .theta_max_deg,
    );
}

fn explain_swing_bound(out: &mut String, runs: &[(Case, Method, Outcome)]) {
    let a_ref = reference_peak_acceleration(TrajectoryParams::PAPER.k_a);
    let _ = writeln!(
        out,
        "\n### B. ϵ = 4: the swing follows the reference's acceleration, `θ_max ≈ atan(max ẍ_r / g)`\n\n\
         A payload on a cart accelerating at `a` hangs back at `atan(a/g)`. The printed \
         `k_a = 0.8 m/s²` makes the smooth reference accelerate at up to {a_ref:.3} m/s² \
         (measured), and the swing lands there:\n\n\
         | case | θ_max ours (°) | atan(max ẍ_r / g) (°) | θ_max paper (°) | acceleration the paper's θ_max implies (m/s²) |\n|---|---|---|---|---|",
    );
    for case in Case::ALL {
        let o = find(runs, case, Method::ProposedReproduced);
        let g = case.plant().params.gravity;
        let paper = Method::ProposedReproduced.published(case).theta_max_deg;
        let _ = writeln!(
            out,
            "| {} | {:.2} | {:.2} | {paper:.2} | {:.3} |",
            case.name(),
            o.metrics.theta_max_deg,
            libm::atan(a_ref / g).to_degrees(),
            g * libm::tan(paper.to_radians()),
        );
    }
    let _ = writeln!(
        out,
        "\nϵ does not move the swing (section G). Lowering `k_a` lowers it, but slows the move; \
         ϵ = 4, nominal crane, Gauss–Seidel (paper: t_s 6.64 s with θ_max 2.74°):\n\n\
         | k_a (m/s²) | max ẍ_r (m/s²) | atan(max ẍ_r / g) (°) | θ_max (°) | t_s (s) |\n|---|---|---|---|---|"
    );
    for k_a in [0.8, 0.6, 0.5, 0.45, 0.4] {
        let m = run_law(Case::Nominal, proposed(|p| p.trajectory.k_a = k_a))
            .unwrap()
            .metrics;
        let a = reference_peak_acceleration(k_a);
        let bound = libm::atan(a / CraneParams::NOMINAL.gravity).to_degrees();
        let _ = writeln!(
            out,
            "| {k_a} | {a:.3} | {bound:.2} | {:.2} | {} |",
            m.theta_max_deg,
            ts(m.settling_time)
        );
    }
    let _ = writeln!(
        out,
        "\nThe swing tracks `atan(max ẍ_r / g)` across the scan, and no `k_a` gives both the \
         paper's settling time and its swing: the published pair is not reachable with the \
         printed trajectory on this crane. The gap is in the paper's figures or parameters; \
         we report the swing the printed gains produce."
    );
}

/// Peak `|ẍ_r|` of the smooth reference (ϵ = 4) with acceleration coefficient `k_a`.
fn reference_peak_acceleration(k_a: f64) -> f64 {
    let tr = Trajectory::new(TrajectoryParams {
        k_a,
        epsilon: TrajectoryParams::EPSILON_REPRODUCED,
        ..TrajectoryParams::PAPER
    })
    .unwrap();
    peak((0..20_000).map(|k| tr.smooth(k as f64 * H).a))
}

fn explain_reference_overshoot(out: &mut String, runs: &[(Case, Method, Outcome)]) {
    let _ = writeln!(
        out,
        "\n### C. The proposed controller's overshoot is the reference's own, from `k_θ ∫θ`\n\n\
         The cart tracks `x_r`, and `x_r` itself passes `P_d` when the anti-sway term \
         `k_θ ∫θ dτ` has not returned to 0 by the end of the move:\n\n\
         | case | method | max x_r − P_d (m) | max x − P_d (m) | M_p ours (%) | M_p paper (%) |\n|---|---|---|---|---|---|"
    );
    for case in [Case::Nominal, Case::LightShort, Case::HeavyLong] {
        for method in [Method::ProposedPrinted, Method::ProposedReproduced] {
            let o = find(runs, case, method);
            let r_max = o
                .trace
                .control
                .iter()
                .fold(f64::NEG_INFINITY, |m, c| m.max(c.x_ref));
            let x_max = o
                .trace
                .plant
                .iter()
                .fold(f64::NEG_INFINITY, |m, y| m.max(y.state.x));
            let _ = writeln!(
                out,
                "| {} | {} | {:.4} | {:.4} | {:.2} | {:.2} |",
                case.name(),
                method.name(),
                r_max - 3.0,
                x_max - 3.0,
                o.metrics.overshoot,
                method.published(case).overshoot.unwrap()
            );
        }
    }
    let _ = writeln!(
        out,
        "\nThe overshoot grows with the swing the move excites (heavy-long swings most), so it \
         shares the cause of section B: the paper's smaller swing would leave a smaller `∫θ` \
         and a smaller overshoot."
    );
}

fn explain_disturbed_offset(out: &mut String, runs: &[(Case, Method, Outcome)]) {
    let _ = writeln!(
        out,
        "\n### D. The proposed controller's steady-state error under disturbance is the \
         anti-sway term's offset\n\n\
         Under payload drag the rope trails during the move, so `∫θ` does not return to 0 and \
         `x_r` ends at `P_d + k_θ ∫θ`. TDE cancels the friction: the cart sits on its \
         reference. Measured at 20 s (paper: `E_ss` = 0.09 m, the same mechanism with its \
         different swing history):\n\n\
         | method | x_r − P_d (m) | x − x_r (m) | ẋ (m/s) | E_ss ours (m) |\n|---|---|---|---|---|"
    );
    for method in [Method::ProposedPrinted, Method::ProposedReproduced] {
        let o = find(runs, Case::Disturbed, method);
        let last = o.trace.control.last().unwrap();
        let end = o.trace.plant.last().unwrap().state;
        let _ = writeln!(
            out,
            "| {} | {:.4} | {:.1e} | {:.1e} | {:.4} |",
            method.name(),
            last.x_ref - 3.0,
            last.e,
            end.v,
            o.metrics.steady_state_error
        );
    }
}

/// A baseline variant: a label and the controller it gives on a case.
type Variant = (&'static str, fn(Case) -> Law);

/// Wu's law in `reading`, with the nominal model or the true one of `case`.
fn wu_law(reading: WuReading, true_model: bool, case: Case) -> Law {
    let model = if true_model {
        case.plant().params
    } else {
        WuParams::PAPER.model
    };
    Law::Wu(
        Wu::new(WuParams {
            reading,
            model,
            ..WuParams::PAPER
        })
        .unwrap(),
    )
}

fn variants_table(out: &mut String, variants: &[Variant], method: Method) {
    let _ = writeln!(
        out,
        "| variant | nominal t_s / M_p / θ_max | light-short | heavy-long | disturbed t_s / E_ss / θ_max |\n|---|---|---|---|---|"
    );
    let paper_cell = |case: Case| {
        let p = method.published(case);
        match case {
            Case::Disturbed => format!(
                "{} / {:.2} / {:.2}",
                ts(p.settling_time),
                p.steady_state_error.unwrap(),
                p.theta_max_deg
            ),
            _ => format!(
                "{} / {:.2} / {:.2}",
                ts(p.settling_time),
                p.overshoot.unwrap(),
                p.theta_max_deg
            ),
        }
    };
    let cells: Vec<String> = Case::ALL.iter().map(|&c| paper_cell(c)).collect();
    let _ = writeln!(out, "| **paper** | {} |", cells.join(" | "));
    for (label, make) in variants {
        let cells: Vec<String> = Case::ALL
            .iter()
            .map(|&case| match run_law(case, make(case)) {
                None => "diverges".into(),
                Some(o) if o.metrics.theta_max_deg > 90.0 => "unstable (θ passes 90°)".into(),
                Some(o) => {
                    let m = o.metrics;
                    let middle = if case == Case::Disturbed {
                        format!("{:.3}", m.steady_state_error)
                    } else {
                        format!("{:.2}", m.overshoot)
                    };
                    format!(
                        "{} / {middle} / {:.2}",
                        ts(m.settling_time),
                        m.theta_max_deg
                    )
                }
            })
            .collect();
        let _ = writeln!(out, "| {label} | {} |", cells.join(" | "));
    }
}

fn explain_wu(out: &mut String, runs: &[(Case, Method, Outcome)]) {
    let o = find(runs, Case::Disturbed, Method::Wu);
    let end = o.trace.plant.last().unwrap().state;
    let nominal = find(runs, Case::Nominal, Method::Wu);
    let paper_nominal = Method::Wu.published(Case::Nominal);
    let _ = writeln!(
        out,
        "\n### E. Wu et al.: the reconstruction, measured reading by reading\n\n\
         The printed law lost its signs and brackets (`docs/baselines.md`). Every reading, \
         Gauss–Seidel, with the controller's nominal model unless it says otherwise:\n"
    );
    let variants: [Variant; 5] = [
        ("L: literal (default)", |c| {
            wu_law(WuReading::Literal, false, c)
        }),
        ("R: −k_d k_p ξ̇ − k_p ξ", |c| {
            wu_law(WuReading::Product, false, c)
        }),
        (
            "B: −k_d [k_p(ẋ − λ sinθ) − k_E θ̇ cosθ] − k_p ξ",
            |c| wu_law(WuReading::Split, false, c),
        ),
        ("L with the true m, L", |c| {
            wu_law(WuReading::Literal, true, c)
        }),
        ("R with the true m, L", |c| {
            wu_law(WuReading::Product, true, c)
        }),
    ];
    variants_table(out, &variants, Method::Wu);
    let _ = writeln!(
        out,
        "\nReading L, the printed text with every lost sign read as a minus, is within \
         {dt:.2} s on `t_s` and {dth:.2}° on `θ_max` of the paper in the nominal case, and as \
         close in the others. It reproduces the signature result too: under friction the cart \
         is at {x:.3} m after 20 s (paper: about 2.4 m, `E_ss` 0.58 m), creeping at \
         {v:.4} m/s — `5 tanh(50 ẋ)` has no true stiction, and the law's force at 20 s, \
         {f:.2} N, is below the 5 N Coulomb level. Given the *true* `m, L` the law settles in \
         nearly the same time in every case, so the paper's degradation off-nominal comes from \
         the nominal model, as SPEC §4 says.",
        x = end.x,
        v = end.v,
        f = o.trace.control.last().unwrap().force,
        dt = (nominal.metrics.settling_time.unwrap() - paper_nominal.settling_time.unwrap()).abs(),
        dth = (nominal.metrics.theta_max_deg - paper_nominal.theta_max_deg).abs(),
    );
    poles_table(
        out,
        &[
            ("L", |c| wu_law(WuReading::Literal, false, c)),
            ("R", |c| wu_law(WuReading::Product, false, c)),
        ],
        Method::Wu,
    );
}

/// The slowest non-zero pole of the closed loop linearised about the target
/// (`x = P_d`, at rest), with `F` from `law`'s memoryless part and the law's integral
/// as a fifth state; by central differences and nalgebra's eigenvalues.
fn slowest_pole(case: Case, law: &Law) -> nalgebra::Complex<f64> {
    let params = case.plant().params;
    let f = |z: &[f64; 5]| -> [f64; 5] {
        let y = Measurement {
            x: z[0],
            v: z[1],
            theta: z[2],
            omega: z[3],
            f_applied: 0.0,
        };
        let (force, integrand) = match law {
            Law::Wu(wu) => (wu.law(&y, z[4]).0, libm::sin(z[2])),
            Law::Lei(lei) => {
                let (u, _) = lei.outer(&y);
                (
                    lei.params().model.feedback_linearising_force(z[2], z[3], u),
                    0.0,
                )
            }
            Law::TdeSmc(_) => unreachable!("the TDE-SMC has no model to linearise"),
        };
        let state = State {
            x: z[0],
            v: z[1],
            theta: z[2],
            omega: z[3],
        };
        let (x_dd, theta_dd) = params.accelerations(&state, force, 0.0, 0.0);
        [z[1], x_dd, z[3], theta_dd, integrand]
    };
    let eq = [3.0, 0.0, 0.0, 0.0, 0.0];
    let delta = 1e-6;
    let a = nalgebra::SMatrix::<f64, 5, 5>::from_fn(|i, j| {
        let (mut hi, mut lo) = (eq, eq);
        hi[j] += delta;
        lo[j] -= delta;
        (f(&hi)[i] - f(&lo)[i]) / (2.0 * delta)
    });
    a.complex_eigenvalues()
        .iter()
        .copied()
        .filter(|p| p.norm() > 1e-6)
        .max_by(|p, q| p.re.total_cmp(&q.re))
        .unwrap()
}

fn poles_table(out: &mut String, readings: &[Variant], method: Method) {
    let _ = writeln!(
        out,
        "\nWhy the times are what they are: the slowest pole `σ` of each reading's closed loop, \
         linearised about the target (nominal model in the law, true plant; super-twisting \
         left out), predicts the settling time of a unit mode, `ln(50)/|Re σ|`; the paper's \
         `t_s` implies `|Re σ| ≈ ln(50)/t_s`:\n\n\
         | reading | case | slowest pole σ (1/s) | ln(50)/\\|Re σ\\| (s) | t_s ours (s) | t_s paper (s) | \\|Re σ\\| the paper implies (1/s) |\n|---|---|---|---|---|---|---|"
    );
    for (label, make) in readings {
        for case in [Case::Nominal, Case::LightShort, Case::HeavyLong] {
            let law = make(case);
            let pole = slowest_pole(case, &law);
            let t_s = run_law(case, law).map_or("diverges".into(), |o| ts(o.metrics.settling_time));
            let paper = method.published(case).settling_time.unwrap();
            let _ = writeln!(
                out,
                "| {label} | {} | {} | {} | {} | {paper:.2} | {:.3} |",
                case.name(),
                if pole.im.abs() > 1e-9 {
                    format!("{:.3} ± {:.3}i", pole.re, pole.im.abs())
                } else {
                    format!("{:.3}", pole.re)
                },
                if pole.re < 0.0 {
                    format!("{:.2}", libm::log(50.0) / -pole.re)
                } else {
                    "unstable".into()
                },
                t_s,
                libm::log(50.0) / paper,
            );
        }
    }
}

fn lei_law(params: LeiParams) -> Law {
    Law::Lei(Lei::new(params).unwrap())
}

fn explain_lei(out: &mut String, runs: &[(Case, Method, Outcome)]) {
    let lei = find(runs, Case::Disturbed, Method::Lei);
    let _ = writeln!(
        out,
        "\n### F. Lei et al.: no reading found reproduces the paper\n\n\
         The paper never defines Lei's `s`, and the printed law lost its signs. The readings \
         measured (Gauss–Seidel, nominal model):\n"
    );
    let variants: [Variant; 5] = [
        ("G: gains on the cart terms (default)", |_| {
            lei_law(LeiParams::PAPER)
        }),
        ("G with +α2 (α2 = −3.2)", |_| {
            lei_law(LeiParams {
                alpha2: -3.2,
                ..LeiParams::PAPER
            })
        }),
        ("R: gains on χ, χ̇ (SPEC §4)", |_| {
            lei_law(LeiParams {
                reading: LeiReading::GainsOnChi,
                ..LeiParams::PAPER
            })
        }),
        ("G without super-twisting", |_| {
            lei_law(LeiParams {
                k1: 0.0,
                k2: 0.0,
                ..LeiParams::PAPER
            })
        }),
        ("R without super-twisting", |_| {
            lei_law(LeiParams {
                k1: 0.0,
                k2: 0.0,
                reading: LeiReading::GainsOnChi,
                ..LeiParams::PAPER
            })
        }),
    ];
    variants_table(out, &variants, Method::Lei);
    let _ = writeln!(
        out,
        "\nReading G has the paper's character — faster than the proposed controller, with a \
         large swing and some overshoot — but not its numbers; reading R is far slower. The \
         super-twisting term (a few newtons against `M·u`) hardly moves either, and the \
         `+α2` reading is unstable (its slowest pole below has a positive real part). We ship \
         G as the closest and say plainly that Lei et al. is not reproduced.\n\n\
         The paper's disturbed `E_ss = 0.10 m` is out of reach of any stable law with position \
         feedback on this friction model: `5 tanh(50 ẋ)` vanishes at rest, so the cart keeps \
         creeping to the target. Reading G is {e:.4} m from it at 20 s, at {v:.1e} m/s; Wu \
         is still short at 20 s only because its force near the target is below the Coulomb \
         level, so it creeps far more slowly (section E).",
        e = lei.metrics.steady_state_error,
        v = lei.trace.plant.last().unwrap().state.v,
    );
    poles_table(
        out,
        &[
            ("G", |_| lei_law(LeiParams::PAPER)),
            ("G with +α2", |_| {
                lei_law(LeiParams {
                    alpha2: -3.2,
                    ..LeiParams::PAPER
                })
            }),
            ("R", |_| {
                lei_law(LeiParams {
                    reading: LeiReading::GainsOnChi,
                    ..LeiParams::PAPER
                })
            }),
        ],
        Method::Lei,
    );
    let _ = writeln!(
        out,
        "\nThe paper's settling times ask for a slowest pole that slows from nominal to \
         heavy-long; reading R's is several times too slow in every case and reading G's \
         grows faster with the heavier, longer pendulum instead. No sign or bracket reading of \
         the printed gains gives the implied poles in all three cases."
    );
}

fn epsilon_scan(out: &mut String) {
    let _ = writeln!(
        out,
        "\n### G. Which ϵ reproduces the paper: a scan\n\n\
         Proposed controller, Gauss–Seidel; `x_r(0)` from eq. (23). Paper: t_s 6.64 / 6.68 / 6.62 s.\n\n\
         | ϵ | x_r(0) (m) | t_s nominal | t_s light-short | t_s heavy-long | θ_max nominal (°) |\n|---|---|---|---|---|---|"
    );
    for epsilon in [0.1, 1.0, 2.0, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0] {
        let x0 = Trajectory::new(TrajectoryParams {
            epsilon,
            ..TrajectoryParams::PAPER
        })
        .unwrap()
        .smooth(0.0)
        .x;
        let runs: Vec<Metrics> = [Case::Nominal, Case::LightShort, Case::HeavyLong]
            .iter()
            .map(|&c| {
                run_law(c, proposed(|p| p.trajectory.epsilon = epsilon))
                    .unwrap()
                    .metrics
            })
            .collect();
        let _ = writeln!(
            out,
            "| {epsilon} | {x0:.4} | {} | {} | {} | {:.2} |",
            ts(runs[0].settling_time),
            ts(runs[1].settling_time),
            ts(runs[2].settling_time),
            runs[0].theta_max_deg
        );
    }
    let _ = writeln!(
        out,
        "\nFrom ϵ ≈ 4 on the reference starts at the cart (`x_r(0)` < 1 mm) and the settling \
         times match the paper's to 0.02 s; a larger ϵ only delays the move. The swing does not \
         fall with ϵ: it is the acceleration bound of section B."
    );
}

fn lambda_scan(out: &mut String) {
    let _ = writeln!(
        out,
        "\n### H. Lemma 1, measured: the stable range of Λ\n\n\
         The sampled TDE error obeys `ε_(k+1) ≈ (1 − Λ/M_act) ε_k`, stable for \
         `|1 − Λ/M_act| < 1`, i.e. `0 < Λ < 2 M_act` with `M_act ≥ M = 24 kg` (the printed \
         `1 Λ M a c t < 1` reads `|1 − Λ·M_act⁻¹| < 1`; SPEC §2 inverts it to `Λ > M_act/2`, \
         which the scan refutes). Proposed controller, ϵ = 4, nominal crane:\n\n\
         | Λ (kg) | GS t_s (s) | GS peak \\|F\\| (N) | Jacobi t_s (s) | Jacobi peak \\|F\\| (N) |\n|---|---|---|---|---|"
    );
    for lambda in [1.0, 5.0, 12.0, 24.0, 35.0, 44.0, 46.0, 47.0, 48.0, 60.0] {
        let mut cells = Vec::new();
        for coupling in Coupling::ALL {
            match paper::simulate_with(Case::Nominal, proposed(|p| p.lambda = lambda), coupling) {
                Ok(o) => {
                    let runaway = o.trace.control.iter().position(|c| c.force.abs() > 1e4);
                    match runaway {
                        // The size a diverging loop reaches depends on round-off: report when
                        // it passes 10 kN instead.
                        Some(k) => {
                            cells.push("never".into());
                            cells.push(format!("passes 10 kN at {:.3} s", k as f64 * H));
                        }
                        None => {
                            cells.push(ts(o.metrics.settling_time));
                            cells.push(format!(
                                "{:.0}",
                                peak(o.trace.control.iter().map(|c| c.force))
                            ));
                        }
                    }
                }
                Err(f) => {
                    cells.push("never".into());
                    cells.push(format!("diverged at {:.3} s", f.t));
                }
            }
        }
        let _ = writeln!(out, "| {lambda} | {} |", cells.join(" | "));
    }
    let _ = writeln!(
        out,
        "\nThe boundary sits just below `2M = 48 kg` (the reaching-law gain `k h` shifts it \
         slightly). The paper's Λ = 35 is inside it for every payload, since `M_act ≥ M`."
    );
}

fn force_pairing(out: &mut String) {
    let _ = writeln!(
        out,
        "\n### I. The force paired with the acceleration in the TDE (SPEC §5)\n\n\
         Proposed controller, ϵ = 4, Jacobi coupling (the plant applies each force one step \
         late). *Own output* pairs the measured acceleration with the controller's previous \
         output; *applied* (the default) with the `F_applied` the plant reports:\n\n\
         | case | own output: first \\|F\\| > 10 kN | applied: t_s (s) | applied: peak \\|F\\| (N) |\n|---|---|---|---|"
    );
    for case in [Case::Nominal, Case::LightShort, Case::HeavyLong] {
        let own = {
            let own_output = proposed(|p| p.force_source = ForceSource::OwnOutput);
            let control = match paper::simulate_with(case, own_output, Coupling::Jacobi) {
                Ok(o) => o.trace.control,
                Err(f) => f.trace.control,
            };
            control
                .iter()
                .position(|c| c.force.abs() > 1e4)
                .map_or("never".into(), |k| format!("after {} ms", k))
        };
        let applied = paper::simulate(case, Method::ProposedReproduced, Coupling::Jacobi).unwrap();
        let _ = writeln!(
            out,
            "| {} | {own} | {} | {:.0} |",
            case.name(),
            ts(applied.metrics.settling_time),
            peak(applied.trace.control.iter().map(|c| c.force))
        );
    }
}

fn chattering(out: &mut String) {
    let _ = writeln!(
        out,
        "\n### J. The proposed controller's force alternates from one sample to the next\n\n\
         Not a gap with a published number (the paper shows no force plot we could read), \
         but a property every user of the FMU will see: at rest, `F` flips sign every step \
         (a period-2 cycle at 500 Hz) with zero mean. The switching term `Λ η sgn(s)` \
         feeds the time-delay estimate, which with `Λ > M_act` returns it with the opposite \
         sign (`1 − Λ/M_act < 0`). Measured over 15–20 s, ϵ = 4, Gauss–Seidel:\n\n\
         | case | η | min F (N) | max F (N) | mean F (N) | range of x over 15–20 s (µm) |\n|---|---|---|---|---|---|"
    );
    for case in [Case::Nominal, Case::HeavyLong, Case::Disturbed] {
        for eta in [2.0, 0.0] {
            let o = run_law(case, proposed(|p| p.eta = eta)).unwrap();
            let tail = &o.trace.control[15_000..];
            let forces = tail.iter().map(|c| c.force);
            let (lo, hi) = forces
                .clone()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
                    (a.min(f), b.max(f))
                });
            let mean = forces.sum::<f64>() / tail.len() as f64;
            let xs = o.trace.plant[15_000..].iter().map(|y| y.state.x);
            let (x_lo, x_hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
            let _ = writeln!(
                out,
                "| {} | {eta} | {lo:.1} | {hi:.1} | {mean:.2} | {:.2} |",
                case.name(),
                (x_hi - x_lo) * 1e6
            );
        }
    }
    let _ = writeln!(
        out,
        "\nThe cart's position is the same with and without it (the last column), but an \
         actuator would see a ±140 N square wave. Setting η = 0 removes it here (no switching to amplify) at the price of \
         the robustness margin the paper's Theorem 1 asks of η; `limit_force` bounds it."
    );
}

/// The whole report, every number measured now.
pub fn report() -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Reproduction of Lin & Wu (2026), Tables 1 and 2\n\n\
         Generated by `cargo run --release -p studies --bin reproduce`; every number below is \
         measured by that command (`-- --check` verifies this file is current, and \
         `cargo test` runs that check). Setup as in the paper §6: exact nonlinear crane, \
         `M = 24 kg`, 20 s, controller sampled every `h = 1 ms`, plant RK4 with 10 sub-steps \
         per step, the same gains in every case; the baselines use the nominal model \
         `m = 8 kg, L = 1.2 m`. Settling on a 2 % band (5 % in the disturbed case).\n\n\
         Methods: *proposed (eps=0.1)* is the TDE-SMC with ϵ as printed; *proposed (eps=4)* \
         the ϵ that reproduces the paper's settling times (section G); both compare with the \
         paper's one *proposed* row. Gaps over 10 % of the paper's value (M_p: also over 0.1 \
         percentage points; angles: over 0.3°) are marked `[X]`, with X the section below that \
         explains them by a measurement. Table 2 publishes no M_p and Table 1 no E_ss (–)."
    );
    let runs = tables(&mut out);
    let _ = writeln!(out, "\n## What explains the gaps");
    explain_printed_epsilon(&mut out, &runs);
    explain_swing_bound(&mut out, &runs);
    explain_reference_overshoot(&mut out, &runs);
    explain_disturbed_offset(&mut out, &runs);
    explain_wu(&mut out, &runs);
    explain_lei(&mut out, &runs);
    epsilon_scan(&mut out);
    lambda_scan(&mut out);
    force_pairing(&mut out);
    chattering(&mut out);
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn committed_reproduction_is_current() {
        let committed = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../docs/reproduction.md"
        ))
        .unwrap();
        assert!(
            committed == super::report(),
            "docs/reproduction.md is stale: run `cargo run --release -p studies --bin reproduce`"
        );
    }

    #[test]
    fn gap_rule() {
        use super::is_gap;
        assert!(!is_gap("t_s", 6.7, 6.64));
        assert!(is_gap("t_s", 8.08, 7.23));
        assert!(!is_gap("M_p", 0.08, 0.0));
        assert!(is_gap("M_p", 0.18, 0.0));
        assert!(!is_gap("θ_max", 2.9, 2.74));
        assert!(is_gap("θ_max", 3.1, 2.74));
    }
}
