//! The variable table: every FMU variable once, with its value reference,
//! causality, type, unit, description and what it is bound to in the model.
//! `modelDescription.xml`, the FMU's dispatch and its documentation are all
//! generated from [`variables`].

use std::sync::OnceLock;

use railvehicle::{BodyMotion, Outputs, Param, Range, Wheel};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    /// A continuous state or its derivative (Model Exchange).
    Local,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
}

impl Type {
    pub fn as_str(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
        }
    }
}

/// A body whose motion is an output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    Wheelset(usize),
    Carbody,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionQuantity {
    Y,
    Yaw,
    Vy,
    YawRate,
    Ay,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelQuantity {
    CreepX,
    CreepY,
    CreepSpin,
    Fx,
    Fy,
    Tgamma,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

/// An end of the carbody (`x = ±carbodyHalfLength`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    Front,
    Rear,
}

/// A quantity of [`Outputs`], or the running RMS (which needs the run's history).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputQuantity {
    Motion(Body, MotionQuantity),
    Wheel(usize, Side, WheelQuantity),
    SuspensionForce(usize),
    SuspensionMoment(usize),
    MeanTgamma,
    CarbodyAyRms,
    /// Lateral suspension deflection `δ_i` of wheelset `i`.
    SuspensionDeflection(usize),
    SuspensionDeflectionRate(usize),
    /// Lateral displacement (`false`) or velocity (`true`) of a carbody end.
    CarbodyEnd(End, bool),
}

impl OutputQuantity {
    /// The value in `o`; `None` for the running RMS, which the simulator holds.
    pub fn eval(self, o: &Outputs) -> Option<f64> {
        let motion = |b: Body| -> &BodyMotion {
            match b {
                Body::Wheelset(i) => &o.wheelsets[i].motion,
                Body::Carbody => &o.carbody,
            }
        };
        Some(match self {
            OutputQuantity::Motion(b, q) => {
                let m = motion(b);
                match q {
                    MotionQuantity::Y => m.y,
                    MotionQuantity::Yaw => m.yaw,
                    MotionQuantity::Vy => m.vy,
                    MotionQuantity::YawRate => m.yaw_rate,
                    MotionQuantity::Ay => m.ay,
                }
            }
            OutputQuantity::Wheel(i, side, q) => {
                let w: &Wheel = match side {
                    Side::Left => &o.wheelsets[i].left,
                    Side::Right => &o.wheelsets[i].right,
                };
                match q {
                    WheelQuantity::CreepX => w.creep_x,
                    WheelQuantity::CreepY => w.creep_y,
                    WheelQuantity::CreepSpin => w.creep_spin,
                    WheelQuantity::Fx => w.fx,
                    WheelQuantity::Fy => w.fy,
                    WheelQuantity::Tgamma => w.tgamma,
                }
            }
            OutputQuantity::SuspensionForce(i) => o.wheelsets[i].suspension_force,
            OutputQuantity::SuspensionMoment(i) => o.wheelsets[i].suspension_moment,
            OutputQuantity::MeanTgamma => o.tgamma,
            OutputQuantity::CarbodyAyRms => return None,
            OutputQuantity::SuspensionDeflection(i) => o.wheelsets[i].deflection,
            OutputQuantity::SuspensionDeflectionRate(i) => o.wheelsets[i].deflection_rate,
            OutputQuantity::CarbodyEnd(end, velocity) => {
                let point = match end {
                    End::Front => &o.carbody_front,
                    End::Rear => &o.carbody_rear,
                };
                if velocity {
                    point.vy
                } else {
                    point.y
                }
            }
        })
    }
}

/// Parameters the FMU computes from the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Calculated {
    F11,
    F22,
    F23,
    Epsilon,
    Td,
    MaxRealEigenvalue,
    CriticalSpeed,
}

/// What a variable stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binding {
    Parameter(Param),
    /// The FMU's own switch: rear inputs from `track1.*` delayed by `Td`.
    DelayRearInputs,
    /// Index into the model's input vector `Inputs::to_vector`
    /// (`[yt1, κ1, θ1, yt2, κ2, θ2]`, then the ports).
    Input(usize),
    Calculated(Calculated),
    Output(OutputQuantity),
    /// Slot `k` of the full state vector (`railvehicle::continuous::SLOTS`).
    State(usize),
    /// The time derivative of slot `k`.
    Derivative(usize),
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub ty: Type,
    /// SI unit, `"1"` for dimensionless, `""` for none (Integer and Boolean variables).
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: String,
    /// Start value of parameters and inputs (`None`: calculated).
    pub start: Option<f64>,
    pub binding: Binding,
}

impl Variable {
    /// `fixed` for parameters and calculated parameters, `continuous` for signals.
    pub fn variability(&self) -> &'static str {
        match self.causality {
            Causality::Parameter | Causality::CalculatedParameter => "fixed",
            Causality::Input | Causality::Output | Causality::Local => "continuous",
        }
    }

    /// The range a parameter allows, for messages and documentation.
    pub fn range(&self) -> Option<Range> {
        match self.binding {
            Binding::Parameter(p) => Some(p.info().range),
            _ => None,
        }
    }
}

/// The variable table, in value-reference order (value reference = index).
/// Built once per process; code that must give its memory back (the FMU,
/// which a host may unload) builds its own with [`build_table`].
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build_table)
}

/// Looks a variable up by value reference.
pub fn by_value_reference(vr: u32) -> Option<&'static Variable> {
    variables().get(vr as usize)
}

/// Looks a variable up by name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

struct Builder(Vec<Variable>);

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn push(&mut self, name: String, causality: Causality, ty: Type, unit: &'static str, description: String, start: Option<f64>, binding: Binding) {
        let value_reference = self.0.len() as u32;
        let display_unit = (binding == Binding::Parameter(Param::V)).then_some("km/h");
        self.0.push(Variable { name, value_reference, causality, ty, unit, display_unit, description, start, binding });
    }

    fn output(&mut self, name: String, unit: &'static str, description: String, q: OutputQuantity) {
        self.push(name, Causality::Output, Type::Real, unit, description, None, Binding::Output(q));
    }

    fn parameter(&mut self, p: Param) {
        let info = p.info();
        let ty = if matches!(info.range, Range::Integer(..)) { Type::Integer } else { Type::Real };
        self.push(info.name.to_owned(), Causality::Parameter, ty, info.unit, info.description.to_owned(), Some(railvehicle::finite_encoding(info.default)), Binding::Parameter(p));
    }
}

/// A fresh copy of the variable table, in value-reference order.
pub fn build_table() -> Vec<Variable> {
    let mut b = Builder(Vec::new());

    for (i, (ws, position)) in [("track1", "wheelset 1 (front)"), ("track2", "wheelset 2 (rear)")].into_iter().enumerate() {
        let rear_note = if i == 1 { "; ignored when delayRearInputs" } else { "" };
        let rows: [(&str, &'static str, &str); 3] = [
            ("y", "m", "Lateral track displacement"),
            ("curvature", "1/m", "Track curvature 1/R, positive with +y to the outside of the curve"),
            ("cant", "rad", "Track cant angle"),
        ];
        for (k, (name, unit, what)) in rows.into_iter().enumerate() {
            b.push(
                format!("{ws}.{name}"),
                Causality::Input,
                Type::Real,
                unit,
                format!("{what} under {position}{rear_note}"),
                Some(0.0),
                Binding::Input(3 * i + k),
            );
        }
    }

    for p in Param::ALL.into_iter().filter(|&p| p != Param::CarbodyHalfLength) {
        b.parameter(p);
    }
    b.push(
        "delayRearInputs".into(),
        Causality::Parameter,
        Type::Boolean,
        "",
        "When true the FMU forms the rear inputs from track1.* delayed by Td = 2 lwx / V and ignores track2.*".into(),
        Some(0.0),
        Binding::DelayRearInputs,
    );

    let calculated: [(&str, &'static str, &str, Calculated); 7] = [
        ("f11", "N", "Longitudinal creep coefficient E C11 ab (times creepFactor)", Calculated::F11),
        ("f22", "N", "Lateral creep coefficient E C22 ab (times creepFactor)", Calculated::F22),
        ("f23", "N.m", "Spin creep coefficient E C23 ab^1.5 (times creepFactor)", Calculated::F23),
        ("epsilon", "1", "Contact angle parameter Ac (lambda - lambda0)", Calculated::Epsilon),
        ("Td", "s", "Front-to-rear transport delay 2 lwx / V", Calculated::Td),
        ("maxRealEigenvalue", "1/s", "Largest real part of the eigenvalues at V (> 0: unstable)", Calculated::MaxRealEigenvalue),
        (
            "criticalSpeed",
            "m/s",
            "Lowest speed in [0.5, 150] m/s at which the vehicle is unstable; 150 if none (stable up to at least 150 m/s); 0.5 if unstable throughout",
            Calculated::CriticalSpeed,
        ),
    ];
    for (name, unit, description, c) in calculated {
        b.push(name.into(), Causality::CalculatedParameter, Type::Real, unit, description.into(), None, Binding::Calculated(c));
    }

    let bodies = [("wheelset1", "wheelset 1 (front)", Body::Wheelset(0)), ("wheelset2", "wheelset 2 (rear)", Body::Wheelset(1)), ("carbody", "carbody", Body::Carbody)];
    for (prefix, what, body) in bodies {
        let rows: [(&str, &'static str, &str, MotionQuantity); 4] = [
            ("y", "m", "Lateral displacement", MotionQuantity::Y),
            ("yaw", "rad", "Yaw angle", MotionQuantity::Yaw),
            ("vy", "m/s", "Lateral velocity", MotionQuantity::Vy),
            ("yawRate", "rad/s", "Yaw rate", MotionQuantity::YawRate),
        ];
        for (name, unit, desc, q) in rows {
            b.output(format!("{prefix}.{name}"), unit, format!("{desc} of the {what}"), OutputQuantity::Motion(body, q));
        }
    }
    b.output("carbody.ay".into(), "m/s2", "Lateral acceleration of the carbody at its centre".into(), OutputQuantity::Motion(Body::Carbody, MotionQuantity::Ay));
    b.output(
        "carbody.ayRms".into(),
        "m/s2",
        "Running RMS of carbody.ay since the start, sqrt(integral of ay^2 dt / t), integrated exactly".into(),
        OutputQuantity::CarbodyAyRms,
    );

    for ws in 0..2 {
        for (side, side_name, side_desc) in [(Side::Left, "left", "left (+y, outer-rail) wheel"), (Side::Right, "right", "right wheel")] {
            let rows: [(&str, &'static str, &str, WheelQuantity); 6] = [
                ("creepX", "1", "Longitudinal creepage", WheelQuantity::CreepX),
                ("creepY", "1", "Lateral creepage", WheelQuantity::CreepY),
                ("creepSpin", "1/m", "Spin creepage", WheelQuantity::CreepSpin),
                ("Fx", "N", "Longitudinal creep force of the rail on the", WheelQuantity::Fx),
                ("Fy", "N", "Lateral creep force of the rail on the", WheelQuantity::Fy),
                ("Tgamma", "N", "Wear number T-gamma of the", WheelQuantity::Tgamma),
            ];
            for (name, unit, desc, q) in rows {
                let of = if desc.ends_with("the") { "" } else { " of the" };
                b.output(
                    format!("wheelset{}.{side_name}.{name}", ws + 1),
                    unit,
                    format!("{desc}{of} {side_desc} of wheelset {}", ws + 1),
                    OutputQuantity::Wheel(ws, side, q),
                );
            }
        }
    }
    b.output("Tgamma".into(), "N", "Mean wear number T-gamma of the four wheels".into(), OutputQuantity::MeanTgamma);
    for ws in 0..2 {
        b.output(
            format!("wheelset{}.suspensionForce", ws + 1),
            "N",
            format!("Total lateral force of the two lateral suspension networks on wheelset {} (+y)", ws + 1),
            OutputQuantity::SuspensionForce(ws),
        );
        b.output(
            format!("wheelset{}.suspensionMoment", ws + 1),
            "N.m",
            format!("Total yaw moment of the two longitudinal suspension networks on wheelset {}, incl. the curving pre-deflection of Kx", ws + 1),
            OutputQuantity::SuspensionMoment(ws),
        );
    }
    ports(&mut b);
    states(&mut b);
    b.0
}

/// Model Exchange's continuous states, each followed by its derivative,
/// after everything else so that the other variables keep their value
/// references: the full state vector of every layout
/// (`railvehicle::continuous::SLOTS`; a slot the layout lacks stays 0).
fn states(b: &mut Builder) {
    for (k, s) in railvehicle::continuous::SLOTS.iter().enumerate() {
        let name = format!("state.{}", s.name);
        b.push(name.clone(), Causality::Local, Type::Real, s.unit, format!("Continuous state (Model Exchange): {}", s.description), None, Binding::State(k));
        b.push(format!("der({name})"), Causality::Local, Type::Real, s.derivative_unit, format!("Time derivative of {name}"), None, Binding::Derivative(k));
    }
}

/// The co-simulation ports (MODEL.md, "Ports for co-simulation"), after the
/// paper's variables so that those keep their value references.
fn ports(b: &mut Builder) {
    let inputs: [(&str, &'static str, String); railvehicle::NP] = [
        ("actuator1.force", "N", actuator_force(1)),
        ("actuator2.force", "N", actuator_force(2)),
        ("actuator1.torque", "N.m", actuator_torque(1)),
        ("actuator2.torque", "N.m", actuator_torque(2)),
        ("carbody.front.force", "N", "Lateral force (+y) on the carbody at its front end, x = +carbodyHalfLength (e.g. a coupler)".into()),
        ("carbody.rear.force", "N", "Lateral force (+y) on the carbody at its rear end, x = -carbodyHalfLength (e.g. a coupler)".into()),
        ("carbody.force", "N", "Lateral force (+y) on the carbody at its centre (e.g. wind)".into()),
        ("carbody.moment", "N.m", "Yaw moment on the carbody, positive turning its nose toward +y (e.g. wind)".into()),
    ];
    for (k, (name, unit, description)) in inputs.into_iter().enumerate() {
        b.push(name.into(), Causality::Input, Type::Real, unit, description, Some(0.0), Binding::Input(railvehicle::NU + k));
    }
    b.parameter(Param::CarbodyHalfLength);
    for ws in 0..2 {
        let n = ws + 1;
        let sign = if ws == 0 { "+" } else { "-" };
        b.output(
            format!("suspension{n}.deflection"),
            "m",
            format!("Lateral suspension deflection at wheelset {n}, carbody relative to wheelset: yv {sign} lwx psiv - y{n}"),
            OutputQuantity::SuspensionDeflection(ws),
        );
        b.output(
            format!("suspension{n}.deflectionRate"),
            "m/s",
            format!("Rate of suspension{n}.deflection"),
            OutputQuantity::SuspensionDeflectionRate(ws),
        );
    }
    for (end, name, sign) in [(End::Front, "front", "+"), (End::Rear, "rear", "-")] {
        b.output(
            format!("carbody.{name}.y"),
            "m",
            format!("Lateral displacement of the carbody's {name} end, yv {sign} carbodyHalfLength psiv"),
            OutputQuantity::CarbodyEnd(end, false),
        );
        b.output(
            format!("carbody.{name}.vy"),
            "m/s",
            format!("Lateral velocity of the carbody's {name} end, d(yv)/dt {sign} carbodyHalfLength d(psiv)/dt"),
            OutputQuantity::CarbodyEnd(end, true),
        );
    }
}

fn actuator_force(n: usize) -> String {
    let at = if n == 1 { "+lwx" } else { "-lwx" };
    format!("Lateral actuator {n}, in parallel with wheelset {n}'s lateral suspension: +force on wheelset {n} (+y), -force on the carbody at x = {at}")
}

fn actuator_torque(n: usize) -> String {
    format!("Yaw actuator {n} between wheelset {n} and the carbody: +torque on wheelset {n} (positive yaw), -torque on the carbody")
}
