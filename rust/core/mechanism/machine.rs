//! A machine as a value: its kind (which task), legs and guides, validated
//! once, and the one place where a kind becomes compile-time sizes: the
//! [`Visit`] pattern hands a monomorphised kernel its [`Frame`] and task.
//!
//! A fourth machine is a task file in `tasks/` and one arm in
//! [`Machine::visit`] (and its names in [`Kind`]).

use super::frame::Frame;
use super::model::{check_guides, check_leg, unit, Guide, Leg};
use super::place::Task;
use super::tasks::casing_line::{self, CasingLine, LineModel};
use super::tasks::rps3::{self, Rps3};
use super::tasks::six_axis::{self, SixAxis};
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};

/// The kinds of machine, by their TOML names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    /// A Stewart–Gough 6-UPS hexapod: six legs, the six-axis task.
    Stewart,
    /// A 3-RPS: three legs on base revolute joints, task `(z, roll, pitch)`.
    Rps3,
    /// The casing oscillator: four legs, the casing-line task.
    CasingOscillator,
}

impl Choice for Kind {
    const ARGUMENT: &'static str = "kind";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("stewart", Kind::Stewart),
        ("rps3", Kind::Rps3),
        ("casing-oscillator", Kind::CasingOscillator),
    ];
}

impl Kind {
    /// The number of legs (= task coordinates).
    pub const fn legs(self) -> usize {
        match self {
            Kind::Stewart => 6,
            Kind::Rps3 => 3,
            Kind::CasingOscillator => 4,
        }
    }

    /// Which task coordinates are angles (whose sines and cosines a grid
    /// computes once per axis value).
    pub fn angles(self) -> &'static [bool] {
        match self {
            Kind::Stewart => &<SixAxis as Task<6>>::ANGLES,
            Kind::Rps3 => &<Rps3 as Task<3>>::ANGLES,
            Kind::CasingOscillator => &<CasingLine as Task<4>>::ANGLES,
        }
    }

    /// The task coordinates' names.
    pub const fn names(self) -> &'static [&'static str] {
        match self {
            Kind::Stewart => &six_axis::NAMES,
            Kind::Rps3 => &rps3::NAMES,
            Kind::CasingOscillator => &casing_line::NAMES,
        }
    }

    /// Their units.
    pub const fn units(self) -> &'static [&'static str] {
        match self {
            Kind::Stewart => &six_axis::UNITS,
            Kind::Rps3 => &rps3::UNITS,
            Kind::CasingOscillator => &casing_line::UNITS,
        }
    }
}

/// Which actuators are the inputs `C` of the measures and `J_v`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Inputs {
    /// The legs; guides held at their positions (`C = N`).
    #[default]
    Legs,
    /// The legs, then the guide's rate (`C = N + 1`; one guide).
    WithGuides,
}

impl Choice for Inputs {
    const ARGUMENT: &'static str = "inputs";
    const CHOICES: &'static [(&'static str, Self)] =
        &[("legs", Inputs::Legs), ("with-guides", Inputs::WithGuides)];
}

/// A validated machine.
#[derive(Debug, Clone, PartialEq)]
pub struct Machine {
    kind: Kind,
    legs: Vec<Leg>,
    guides: Vec<Guide>,
    /// The 3-RPS's revolute axes (unit), one per leg; empty otherwise.
    axes: Vec<[f64; 3]>,
}

/// A monomorphised computation over a machine: `visit` is called with the
/// machine's frame and task at compile-time sizes.
pub trait Visit {
    /// What it returns.
    type Output;
    /// Runs with `N` legs, `C` inputs and task `T`.
    fn visit<const N: usize, const C: usize, T: Task<N>>(
        self,
        frame: &Frame<N>,
        task: &T,
    ) -> Result<Self::Output>;
}

impl Machine {
    /// A machine of `kind`; `axes` (the revolute axes, base frame) only and
    /// always for a 3-RPS. Errors name the field and the (0-based) leg or
    /// guide.
    pub fn new(
        kind: Kind,
        legs: Vec<Leg>,
        mut guides: Vec<Guide>,
        axes: Vec<[f64; 3]>,
    ) -> Result<Self> {
        if legs.len() != kind.legs() {
            return Err(Error::Invalid {
                argument: "legs",
                message: format!(
                    "a {} machine has {} legs, got {}",
                    kind.name(),
                    kind.legs(),
                    legs.len()
                ),
            });
        }
        for (i, leg) in legs.iter().enumerate() {
            check_leg(i, leg)?;
        }
        check_guides(&mut guides, legs.len())?;
        let axes = match (kind, axes.len()) {
            (Kind::Rps3, 3) => axes
                .iter()
                .enumerate()
                .map(|(i, &a)| unit("leg.axis", i, a))
                .collect::<Result<Vec<_>>>()?,
            (Kind::Rps3, n) => {
                return Err(Error::Invalid {
                    argument: "axes",
                    message: format!("a 3-RPS needs 3 revolute axes, got {n}"),
                })
            }
            (_, 0) => axes,
            (_, _) => {
                return Err(Error::Invalid {
                    argument: "axes",
                    message: "only a 3-RPS has revolute axes".into(),
                })
            }
        };
        Ok(Self {
            kind,
            legs,
            guides,
            axes,
        })
    }

    /// The kind.
    pub fn kind(&self) -> Kind {
        self.kind
    }
    /// The legs.
    pub fn legs(&self) -> &[Leg] {
        &self.legs
    }
    /// The guides.
    pub fn guides(&self) -> &[Guide] {
        &self.guides
    }
    /// The revolute axes (3-RPS).
    pub fn axes(&self) -> &[[f64; 3]] {
        &self.axes
    }

    /// Checks that the machine has what `inputs` needs and that the
    /// constraint model applies (only the casing line has a paper model).
    pub fn check_options(&self, inputs: Inputs, model: LineModel) -> Result<()> {
        if inputs == Inputs::WithGuides && self.guides.len() != 1 {
            return Err(Error::Invalid {
                argument: "inputs",
                message: format!(
                    "'with-guides' needs a machine with one guide (this one has {})",
                    self.guides.len()
                ),
            });
        }
        if model == LineModel::Paper && self.kind != Kind::CasingOscillator {
            return Err(Error::Invalid {
                argument: "constraint",
                message: "'paper' is the casing oscillator's model only".into(),
            });
        }
        Ok(())
    }

    /// The number of inputs `C` for `inputs`.
    pub fn inputs(&self, inputs: Inputs) -> usize {
        match inputs {
            Inputs::Legs => self.legs.len(),
            Inputs::WithGuides => self.legs.len() + self.guides.len(),
        }
    }

    /// Runs `v` on this machine's frame and task.
    pub fn visit<V: Visit>(&self, inputs: Inputs, model: LineModel, v: V) -> Result<V::Output> {
        self.check_options(inputs, model)?;
        let guided = usize::from(inputs == Inputs::WithGuides);
        match (self.kind, inputs) {
            (Kind::Stewart, Inputs::Legs) => v.visit::<6, 6, _>(&self.frame(0)?, &SixAxis),
            (Kind::Stewart, Inputs::WithGuides) => {
                v.visit::<6, 7, _>(&self.frame(guided)?, &SixAxis)
            }
            (Kind::Rps3, Inputs::Legs) => v.visit::<3, 3, _>(&self.frame(0)?, &self.rps3()?),
            (Kind::Rps3, Inputs::WithGuides) => {
                v.visit::<3, 4, _>(&self.frame(guided)?, &self.rps3()?)
            }
            (Kind::CasingOscillator, Inputs::Legs) => {
                v.visit::<4, 4, _>(&self.frame(0)?, &CasingLine { model })
            }
            (Kind::CasingOscillator, Inputs::WithGuides) => {
                v.visit::<4, 5, _>(&self.frame(guided)?, &CasingLine { model })
            }
        }
    }

    fn frame<const N: usize>(&self, input_guides: usize) -> Result<Frame<N>> {
        Frame::new(&self.legs, &self.guides, input_guides)
    }

    fn rps3(&self) -> Result<Rps3> {
        let frame = self.frame::<3>(0)?;
        let mut axes = [[0.0; 3]; 3];
        for (a, b) in axes.iter_mut().zip(&self.axes) {
            *a = *b;
        }
        Ok(Rps3::new(frame.base, frame.platform, axes))
    }
}
