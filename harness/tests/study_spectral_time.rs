//! The spectral J5 (`railsim::study::SpectralJ5`) against a time-domain run
//! of the model on a record synthesised from the same spectrum.
//!
//! The stand-in record is periodic (one line per `1/L`, each with its bin's
//! exact power), so after one period from rest the response is periodic and
//! its mean square over the next period is exactly the sum over the lines of
//! `a_j²/2 |H(j2πV f_j)|²` times the factor of the record's linear
//! interpolation, `sinc⁴(π f_j Δx)`: no statistical scatter. The continuous
//! spectral J5 differs from that sum only by the line discretisation and the
//! interpolation factor.

use std::f64::consts::PI;

use railsim::reproduce::gap::GapBreakdown;
use railsim::study::SpectralJ5;
use railsim::track::{Plan, StandIn};
use railvehicle::spectral::FrequencyResponse;
use railvehicle::{Inputs, Parameters, Simulator, Track, Vehicle};

#[test]
fn time_domain_run_on_a_synthesised_record_has_the_spectral_j5() {
    let stand_in = StandIn::named("track110").unwrap();
    let plan = Plan::new(&stand_in.spectrum, &stand_in.synthesis).unwrap();
    let record = plan.evaluate();
    let p = Parameters::default();
    let v = p.speed();
    let vehicle = Vehicle::new(&p);
    let lwx2 = 2.0 * p.get(railvehicle::Param::Lwx);

    // Two steps per record interval, so that each step lies on one linear
    // segment of the record (front and rear: 2 l_wx is 36 intervals) and FOH is exact.
    let h = plan.spacing / v / 2.0;
    let period_steps = 2 * (plan.points - 1);
    let mut sim = Simulator::from_vehicle(vehicle.clone());
    let track = |t: f64| {
        let x = v * t;
        let u = |y: f64| Track { y, curvature: 0.0, cant: 0.0 };
        Inputs { track: [u(record.lateral_at_wrapped(x)), u(record.lateral_at_wrapped(x - lwx2))], ..Default::default() }
    };
    let mut settled = 0.0;
    for k in 0..2 * period_steps {
        if k == period_steps {
            settled = sim.state().ay_squared_integral;
        }
        let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
        let (u0, u1) = (track(t0).as_array(), track(t1).as_array());
        let slope = Inputs::from_array(std::array::from_fn(|i| (u1[i] - u0[i]) / h));
        sim.step(h, &Inputs::from_array(u0), Some(&slope)).unwrap();
    }
    let time_domain = ((sim.state().ay_squared_integral - settled) / (period_steps as f64 * h)).sqrt();

    let response = FrequencyResponse::carbody_acceleration(&vehicle).unwrap();
    let sinc = |x: f64| if x == 0.0 { 1.0 } else { x.sin() / x };
    let line_sum: f64 = plan
        .lines
        .iter()
        .map(|l| {
            0.5 * l.amplitude.powi(2)
                * response.gain_squared(v * l.frequency)
                * sinc(PI * l.frequency * plan.spacing).powi(4)
        })
        .sum::<f64>()
        .sqrt();
    let spectral = SpectralJ5::new(stand_in.spectrum).j5(&p).unwrap();
    println!("track110, default vehicle: time domain {time_domain:.6}, line sum {line_sum:.6}, spectral {spectral:.6}");
    assert!((time_domain / line_sum - 1.0).abs() < 1e-6, "time domain {time_domain} vs line sum {line_sum}");
    assert!((spectral / time_domain - 1.0).abs() < 5e-3, "spectral {spectral} vs time domain {time_domain}");

    // The report's breakdown of the gap (issue 13: about −0.19 % from the
    // interpolation, −0.09 % from the start from rest) against this run:
    // its steady value is the settled period's, its start from rest the first period's.
    let first_period = (settled / (period_steps as f64 * h)).sqrt();
    let g = GapBreakdown::measure(stand_in, &p, None).unwrap();
    println!("{:?}", g.steps());
    assert!((g.interpolated / time_domain - 1.0).abs() < 1e-6, "{g:?} vs settled {time_domain}");
    assert!((g.from_rest / first_period - 1.0).abs() < 1e-12, "{g:?} vs first period {first_period}");
    assert_eq!(g.spectral, spectral);
    let steps = g.steps();
    let pct = |i: usize| steps[i].1;
    assert!(pct(1) < -0.15 && pct(1) > -0.23, "interpolation {steps:?}");
    assert!(pct(2) < -0.04 && pct(2) > -0.14, "start from rest {steps:?}");
    assert!(pct(0).abs() < 0.05, "line discretisation {steps:?}");
}

/// Not an independent check of the model against the paper: the stand-ins'
/// levels were fitted so that the default vehicle has the paper's J5 (0.13
/// and 0.11 m/s²). What this checks is that the fit still holds, i.e. that
/// neither the stand-in spectra nor the model's spectral J5 has drifted
/// since the levels were fitted (a changed model would need refitted levels).
#[test]
fn stand_in_levels_give_the_paper_default_j5() {
    for name in ["track110", "track160"] {
        let s = StandIn::named(name).unwrap();
        let j5 = SpectralJ5::new(s.spectrum).j5(&Parameters::default()).unwrap();
        assert!((j5 / s.paper_j5 - 1.0).abs() < 5e-3, "{name}: {j5} vs {}", s.paper_j5);
    }
}
