//! Design families (docs/model.md, "Design studies"): a base geometry and
//! named scalar parameters, each moving one or more scalars of it.
//!
//! One naming scheme covers every scalar; `i` is 1 … 4, the axis `x`, `y`
//! or `z` (base frame for `B`, upper-plate frame for `b`):
//!
//! - `B<i>.<axis>`, `b<i>.<axis>`: a base or platform point;
//! - `l<i>.stroke.min`, `l<i>.stroke.max`, `l<i>.max_rate`: an actuator;
//! - `l5.anchor.<axis>`, `l5.stroke.min`, `l5.stroke.max`, `l5.max_rate`:
//!   the fifth actuator (geometries with an l5);
//! - linked: `E.<axis>`, the shared base joint of l1 and l4; `B23.<axis>`,
//!   `b14.<axis>`, `b23.<axis>`, `l14.<…>`, `l23.<…>`: a pair mirrored in
//!   the x–z plane (the first of the pair takes the value, the second the
//!   same value, negated for `y`).
//!
//! With an l5, B1 and B4 are the joint E at mid-stroke, `A + l5_mid·u`:
//! `B1.*` and `B4.*` are refused, `E.<axis>` moves the guide (the anchor A)
//! so that E at mid-stroke is the value, and after `l5.anchor.*` or
//! `l5.stroke.*` B1 and B4 follow the joint. The guide's direction is not
//! a parameter (a unit vector is not a free scalar).

use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
use crate::core::oscillator::geometry::{Geometry, ACTUATORS, L5};

/// What a batch does with a design that is not a valid geometry (or
/// cannot be evaluated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OnInvalid {
    /// Raise the first one's error.
    #[default]
    Raise,
    /// NaN reductions and `valid = false` (what an optimiser wants).
    Nan,
}

impl Choice for OnInvalid {
    const ARGUMENT: &'static str = "invalid";
    const CHOICES: &'static [(&'static str, Self)] =
        &[("raise", OnInvalid::Raise), ("nan", OnInvalid::Nan)];
}

/// A scalar of a geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Base(usize, usize),
    Platform(usize, usize),
    StrokeMin(usize),
    StrokeMax(usize),
    Rate(usize),
    /// E at mid-stroke, of a geometry with an l5 (moves the anchor).
    Joint(usize),
    Anchor(usize),
    L5Min,
    L5Max,
    L5Rate,
}

impl Slot {
    /// Slots that cannot both be set: the same scalar, or the joint and the
    /// anchor along one axis.
    fn clashes(self, other: Slot) -> bool {
        match (self, other) {
            (Slot::Joint(a), Slot::Anchor(b)) | (Slot::Anchor(a), Slot::Joint(b)) => a == b,
            _ => self == other,
        }
    }
}

/// One named parameter: the scalars it sets, each to `sign × value`.
#[derive(Debug, Clone, PartialEq)]
struct Param {
    name: String,
    moves: Vec<(Slot, f64)>,
}

/// A base geometry and named parameters (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Family {
    base: Geometry,
    params: Vec<Param>,
}

const AXES: [&str; 3] = ["x", "y", "z"];
const PAIRS: [(&str, [usize; 2]); 2] = [("14", [0, 3]), ("23", [1, 2])];

/// How the names are formed, for error messages.
pub const SCHEME: &str = "B<i>.<x|y|z>, b<i>.<x|y|z>, l<i>.stroke.min, l<i>.stroke.max, \
    l<i>.max_rate (i = 1..4), E.<x|y|z> (the shared base joint of l1 and l4), the mirrored \
    pairs B23.<x|y|z>, b14.<x|y|z>, b23.<x|y|z>, l14.<stroke.min|stroke.max|max_rate>, \
    l23.<...>, and with an l5 l5.anchor.<x|y|z>, l5.stroke.min, l5.stroke.max, l5.max_rate";

fn bad(name: &str, why: impl std::fmt::Display) -> Error {
    Error::Invalid {
        argument: "params",
        message: format!("'{name}': {why}"),
    }
}

fn axis_of(s: &str) -> Option<usize> {
    AXES.iter().position(|a| *a == s)
}

/// The actuators named by `l<digits>` / `B<digits>`: one (`1`…`4`) or a pair.
fn actuators(digits: &str) -> Option<(Vec<usize>, bool)> {
    if let Some((_, pair)) = PAIRS.iter().find(|(d, _)| *d == digits) {
        return Some((pair.to_vec(), true));
    }
    match digits.parse::<usize>() {
        Ok(i) if (1..=ACTUATORS).contains(&i) && digits.len() == 1 => Some((vec![i - 1], false)),
        _ => None,
    }
}

fn parse(geo: &Geometry, name: &str) -> Result<Param> {
    let unknown = || bad(name, format!("unknown parameter; expected one of {SCHEME}"));
    let has_l5 = geo.l5().is_some();
    let need_l5 = || bad(name, "the base geometry has no l5");
    let parts: Vec<&str> = name.split('.').collect();
    let moves: Vec<(Slot, f64)> = match parts.as_slice() {
        ["E", a] => {
            let a = axis_of(a).ok_or_else(unknown)?;
            if has_l5 {
                vec![(Slot::Joint(a), 1.0)]
            } else {
                vec![(Slot::Base(0, a), 1.0), (Slot::Base(3, a), 1.0)]
            }
        }
        ["l5", "anchor", a] => {
            let a = axis_of(a).ok_or_else(unknown)?;
            if !has_l5 {
                return Err(need_l5());
            }
            vec![(Slot::Anchor(a), 1.0)]
        }
        ["l5", "stroke", "min"] | ["l5", "stroke", "max"] | ["l5", "max_rate"] => {
            if !has_l5 {
                return Err(need_l5());
            }
            let slot = match parts[1..] {
                ["stroke", "min"] => Slot::L5Min,
                ["stroke", "max"] => Slot::L5Max,
                _ => Slot::L5Rate,
            };
            vec![(slot, 1.0)]
        }
        [point, a] if point.starts_with(['B', 'b']) => {
            let a = axis_of(a).ok_or_else(unknown)?;
            let (ids, pair) = actuators(&point[1..]).ok_or_else(unknown)?;
            let base = point.starts_with('B');
            if base && pair && ids == [0, 3] {
                return Err(bad(
                    name,
                    "l1 and l4 share the base joint E; vary E.<x|y|z>",
                ));
            }
            if base && has_l5 && ids.iter().any(|i| [0, 3].contains(i)) {
                return Err(bad(
                    name,
                    "with an l5 the base points of l1 and l4 are the joint E at mid-stroke; \
                     vary E.<x|y|z> or l5.anchor.<x|y|z>",
                ));
            }
            ids.iter()
                .enumerate()
                .map(|(k, &i)| {
                    let sign = if pair && k == 1 && a == 1 { -1.0 } else { 1.0 };
                    let slot = if base {
                        Slot::Base(i, a)
                    } else {
                        Slot::Platform(i, a)
                    };
                    (slot, sign)
                })
                .collect()
        }
        [act, rest @ ..] if act.starts_with('l') => {
            let (ids, _) = actuators(&act[1..]).ok_or_else(unknown)?;
            let slot: fn(usize) -> Slot = match rest {
                ["stroke", "min"] => Slot::StrokeMin,
                ["stroke", "max"] => Slot::StrokeMax,
                ["max_rate"] => Slot::Rate,
                _ => return Err(unknown()),
            };
            ids.iter().map(|&i| (slot(i), 1.0)).collect()
        }
        _ => return Err(unknown()),
    };
    Ok(Param {
        name: name.to_string(),
        moves,
    })
}

impl Family {
    /// A family of `base` with the parameters `names` (module docs); the
    /// error names the first bad or clashing parameter.
    pub fn new<S: AsRef<str>>(base: Geometry, names: &[S]) -> Result<Self> {
        let mut params: Vec<Param> = Vec::with_capacity(names.len());
        for name in names {
            let p = parse(&base, name.as_ref())?;
            for q in &params {
                let clash = p
                    .moves
                    .iter()
                    .any(|(s, _)| q.moves.iter().any(|(t, _)| s.clashes(*t)));
                if clash {
                    return Err(bad(
                        &p.name,
                        format!("sets a scalar that '{}' sets too", q.name),
                    ));
                }
            }
            params.push(p);
        }
        Ok(Self { base, params })
    }

    /// Every parameter name the base geometry accepts, singles then linked.
    pub fn names(base: &Geometry) -> Vec<String> {
        let mut out = Vec::new();
        for (letter, skip) in [("B", base.l5().is_some()), ("b", false)] {
            for i in 1..=ACTUATORS {
                if !(skip && (i == 1 || i == 4)) {
                    out.extend(AXES.iter().map(|a| format!("{letter}{i}.{a}")));
                }
            }
        }
        let actuator = ["stroke.min", "stroke.max", "max_rate"];
        for i in 1..=ACTUATORS {
            out.extend(actuator.iter().map(|f| format!("l{i}.{f}")));
        }
        if base.l5().is_some() {
            out.extend(AXES.iter().map(|a| format!("l5.anchor.{a}")));
            out.extend(actuator.iter().map(|f| format!("l5.{f}")));
        }
        out.extend(AXES.iter().map(|a| format!("E.{a}")));
        for point in ["B23", "b14", "b23"] {
            out.extend(AXES.iter().map(|a| format!("{point}.{a}")));
        }
        for pair in ["l14", "l23"] {
            out.extend(actuator.iter().map(|f| format!("{pair}.{f}")));
        }
        out
    }

    /// The base geometry.
    pub fn base(&self) -> &Geometry {
        &self.base
    }

    /// The parameters' names, in order.
    pub fn param_names(&self) -> Vec<&str> {
        self.params.iter().map(|p| p.name.as_str()).collect()
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// True without parameters (every design is the base).
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// The parameters' values of the base geometry (the first scalar each
    /// sets; E with an l5 is the joint at mid-stroke).
    pub fn base_values(&self) -> Vec<f64> {
        let g = &self.base;
        self.params
            .iter()
            .map(|p| match p.moves[0].0 {
                Slot::Base(i, a) => g.base()[i][a],
                Slot::Platform(i, a) => g.platform()[i][a],
                Slot::StrokeMin(i) => g.stroke()[i][0],
                Slot::StrokeMax(i) => g.stroke()[i][1],
                Slot::Rate(i) => g.max_rate()[i],
                Slot::Joint(a) => g.l5().map_or(f64::NAN, |l| l.joint(l.mid())[a]),
                Slot::Anchor(a) => g.l5().map_or(f64::NAN, |l| l.anchor()[a]),
                Slot::L5Min => g.l5().map_or(f64::NAN, |l| l.stroke()[0]),
                Slot::L5Max => g.l5().map_or(f64::NAN, |l| l.stroke()[1]),
                Slot::L5Rate => g.l5().map_or(f64::NAN, L5::max_rate),
            })
            .collect()
    }

    /// The design with parameter values `values` (one per parameter),
    /// validated as any geometry; the error names the parameters' values.
    pub fn geometry(&self, values: &[f64]) -> Result<Geometry> {
        if values.len() != self.params.len() {
            return Err(Error::Shape {
                argument: "values",
                expected: format!("{} values, one per parameter", self.params.len()),
                got: format!("{} values", values.len()),
            });
        }
        let g = &self.base;
        let mut base = g.base().map(|v| [v.x, v.y, v.z]);
        let mut platform = g.platform().map(|v| [v.x, v.y, v.z]);
        let mut stroke = *g.stroke();
        let mut rate = *g.max_rate();
        let l5 = g.l5().copied();
        let mut anchor = l5.map(|l| [l.anchor().x, l.anchor().y, l.anchor().z]);
        let mut l5_stroke = l5.map(|l| l.stroke());
        let mut l5_rate = l5.map(|l| l.max_rate());
        let mut joint: [Option<f64>; 3] = [None; 3];
        let mut moved_l5 = false;
        for (p, &v) in self.params.iter().zip(values) {
            for &(slot, sign) in &p.moves {
                let x = sign * v;
                match slot {
                    Slot::Base(i, a) => base[i][a] = x,
                    Slot::Platform(i, a) => platform[i][a] = x,
                    Slot::StrokeMin(i) => stroke[i][0] = x,
                    Slot::StrokeMax(i) => stroke[i][1] = x,
                    Slot::Rate(i) => rate[i] = x,
                    Slot::Joint(a) => joint[a] = Some(x),
                    Slot::Anchor(a) => {
                        if let Some(an) = anchor.as_mut() {
                            an[a] = x;
                        }
                    }
                    Slot::L5Min | Slot::L5Max => {
                        if let Some(s) = l5_stroke.as_mut() {
                            s[usize::from(slot == Slot::L5Max)] = x;
                        }
                    }
                    Slot::L5Rate => l5_rate = Some(x),
                }
                moved_l5 |= matches!(
                    slot,
                    Slot::Joint(_) | Slot::Anchor(_) | Slot::L5Min | Slot::L5Max
                );
            }
        }
        let named = |e: Error| {
            let list: Vec<String> = self
                .params
                .iter()
                .zip(values)
                .map(|(p, v)| format!("{}={v}", p.name))
                .collect();
            Error::Invalid {
                argument: "values",
                message: format!(
                    "the design {} is not a valid geometry: {e}",
                    list.join(", ")
                ),
            }
        };
        let (Some(l5), Some(mut a), Some(s), Some(w)) = (l5, anchor, l5_stroke, l5_rate) else {
            return Geometry::new(base, platform, stroke, rate).map_err(named);
        };
        let u = l5.direction();
        let mid = (s[0] + s[1]) / 2.0;
        for (k, e) in joint.iter().enumerate() {
            if let Some(e) = e {
                a[k] = e - mid * u[k];
            }
        }
        let l5 = L5::new(a, [u.x, u.y, u.z], s, w).map_err(named)?;
        if moved_l5 {
            let e = l5.joint(l5.mid());
            base[0] = e;
            base[3] = e;
        }
        Geometry::new(base, platform, stroke, rate)
            .and_then(|g| g.with_l5(l5))
            .map_err(named)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed() -> Geometry {
        let g = Geometry::default_oscillator();
        let v = |b: &[nalgebra::Vector3<f64>; 4]| b.map(|p| [p.x, p.y, p.z]);
        Geometry::new(v(g.base()), v(g.platform()), *g.stroke(), *g.max_rate()).unwrap()
    }

    #[test]
    fn every_name_parses_and_round_trips_its_base_value() {
        for geo in [Geometry::default_oscillator(), fixed()] {
            let names = Family::names(&geo);
            for name in &names {
                let f = Family::new(geo.clone(), &[name]).unwrap();
                let v = f.base_values();
                let g = f.geometry(&v).unwrap();
                assert_eq!(Family::new(g, &[name]).unwrap().base_values(), v, "{name}");
            }
        }
    }

    #[test]
    fn linked_parameters_move_their_scalars() {
        let f = Family::new(fixed(), &["E.x", "b23.y", "l14.stroke.max"]).unwrap();
        let g = f.geometry(&[1.6, 1.2, 1.5]).unwrap();
        assert_eq!((g.base()[0].x, g.base()[3].x), (1.6, 1.6));
        assert_eq!((g.platform()[1].y, g.platform()[2].y), (1.2, -1.2));
        assert_eq!((g.stroke()[0][1], g.stroke()[3][1]), (1.5, 1.5));
        // With an l5, E moves the guide; B1 and B4 follow the joint.
        let f = Family::new(Geometry::default_oscillator(), &["E.x", "l5.stroke.max"]).unwrap();
        let g = f.geometry(&[1.6, 0.55]).unwrap();
        let l5 = g.l5().unwrap();
        assert_eq!(l5.anchor().x, 1.6);
        assert!((l5.mid() - 0.35).abs() < 1e-15);
        assert_eq!(g.base()[0], g.base()[3]);
        assert!((g.base()[0].z - 0.35).abs() < 1e-15);
    }

    #[test]
    fn bad_parameters_are_named() {
        let msg = |geo: Geometry, names: &[&str]| Family::new(geo, names).unwrap_err().to_string();
        assert!(msg(fixed(), &["B5.x"]).starts_with("params: 'B5.x': unknown parameter"));
        assert!(
            msg(fixed(), &["l5.max_rate"]).contains("'l5.max_rate': the base geometry has no l5")
        );
        let d = Geometry::default_oscillator();
        assert!(msg(d.clone(), &["B1.x"]).contains("'B1.x': with an l5"));
        assert!(msg(d, &["l5.anchor.z", "E.z"]).contains("'E.z': sets a scalar that 'l5.anchor.z'"));
        assert!(msg(fixed(), &["B1.x", "E.x"]).contains("'E.x'"));
        assert!(msg(fixed(), &["B14.y"]).contains("'B14.y': l1 and l4 share the base joint E"));
        let f = Family::new(fixed(), &["l2.stroke.min"]).unwrap();
        let e = f.geometry(&[2.0]).unwrap_err().to_string();
        assert!(
            e.contains("l2.stroke.min=2") && e.contains("stroke[1]"),
            "{e}"
        );
        assert!(f.geometry(&[]).is_err());
    }
}
