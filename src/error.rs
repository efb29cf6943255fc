//! The one error type of the crate: bad configuration and planning failures
//! (METHOD.md section 10). Every message names the cause and what to change.

use std::fmt;

/// A parameter a user can set, named as in the FMUs and the command-line tool.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Parameter {
    L,
    Tau,
    Kp,
    Ki,
    K1,
    K2,
    XGoal,
    YGoal,
    ThetaGoal,
    X,
    Y,
    Theta,
    X0,
    Y0,
    Theta0,
    PhiStep,
    Lookahead,
    LengthFactor,
    VMax,
    OmegaMax,
    D1,
    D2,
    D1Amp,
    D1Freq,
    D2Amp,
    D2Freq,
    PushVx,
    PushVy,
    PushStart,
    PushDuration,
    StartTime,
    StepSize,
    Duration,
}

/// The rule a parameter's value must obey.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    Finite,
    Positive,
    NonNegative,
    /// (0, 90 deg]
    PhiStep,
    /// (0, 1)
    OpenUnit,
    AtLeastOne,
    /// A speed limit: positive (the FMUs and the command line write "none" as 0).
    Limit,
}

impl Rule {
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Rule::Finite => true,
                Rule::Positive => value > 0.0,
                Rule::NonNegative => value >= 0.0,
                Rule::PhiStep => value > 0.0 && value <= std::f64::consts::FRAC_PI_2 * (1.0 + 1e-12),
                Rule::OpenUnit => value > 0.0 && value < 1.0,
                Rule::AtLeastOne => value >= 1.0,
                Rule::Limit => value > 0.0,
            }
    }

    fn describe(self) -> &'static str {
        match self {
            Rule::Finite => "a finite number",
            Rule::Positive => "a finite number greater than 0",
            Rule::NonNegative => "a finite number, 0 or more",
            Rule::PhiStep => "an angle in (0, pi/2] rad, i.e. (0, 90 deg]",
            Rule::OpenUnit => "a fraction strictly between 0 and 1",
            Rule::AtLeastOne => "a finite number, 1 or more",
            Rule::Limit => "a finite number greater than 0 (or 0 for no limit in the FMUs and the command line)",
        }
    }
}

impl Parameter {
    /// The name users set it by.
    pub fn name(self) -> &'static str {
        use Parameter::*;
        match self {
            L => "l",
            Tau => "tau",
            Kp => "kp",
            Ki => "ki",
            K1 => "k1",
            K2 => "k2",
            XGoal => "x_goal",
            YGoal => "y_goal",
            ThetaGoal => "theta_goal",
            X => "x",
            Y => "y",
            Theta => "theta",
            X0 => "x0",
            Y0 => "y0",
            Theta0 => "theta0",
            PhiStep => "phi_step",
            Lookahead => "lookahead",
            LengthFactor => "length_factor",
            VMax => "v_max",
            OmegaMax => "omega_max",
            D1 => "d1",
            D2 => "d2",
            D1Amp => "d1_amp",
            D1Freq => "d1_freq",
            D2Amp => "d2_amp",
            D2Freq => "d2_freq",
            PushVx => "push_vx",
            PushVy => "push_vy",
            PushStart => "push start",
            PushDuration => "push duration",
            StartTime => "start_time",
            StepSize => "step_size",
            Duration => "duration",
        }
    }

    pub fn rule(self) -> Rule {
        use Parameter::*;
        match self {
            L | Tau | StepSize | Duration => Rule::Positive,
            Kp | Ki | K1 | K2 | D1Amp | D1Freq | D2Amp | D2Freq | PushDuration => Rule::NonNegative,
            VMax | OmegaMax => Rule::Limit,
            PhiStep => Rule::PhiStep,
            Lookahead => Rule::OpenUnit,
            LengthFactor => Rule::AtLeastOne,
            XGoal | YGoal | ThetaGoal | X | Y | Theta | X0 | Y0 | Theta0 | D1 | D2 | PushVx | PushVy | PushStart
            | StartTime => Rule::Finite,
        }
    }

    /// A limit where 0 means "none" (the FMUs' and the command line's convention).
    pub fn limit(self, value: f64) -> Result<Option<f64>, Error> {
        if value == 0.0 {
            return Ok(None);
        }
        self.check(value).map(Some)
    }

    /// An optional limit: `None`, or a value that obeys the rule.
    pub fn check_limit(self, limit: Option<f64>) -> Result<(), Error> {
        limit.map_or(Ok(()), |value| self.check(value).map(|_| ()))
    }

    /// `Ok(value)` when the value obeys the parameter's rule.
    pub fn check(self, value: f64) -> Result<f64, Error> {
        if self.rule().admits(value) {
            Ok(value)
        } else {
            Err(Error::InvalidParameter { parameter: self, value })
        }
    }
}

/// Why configuring or planning failed.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A parameter breaks its rule.
    InvalidParameter { parameter: Parameter, value: f64 },
    /// An integer option outside its range (an enumeration set by number).
    InvalidOption { name: &'static str, value: i64, allowed: &'static str },
    /// The controlled point already sits on its goal: there is no path to plan.
    StartOnGoal { distance: f64 },
    /// The start lies beside the goal, across its heading: every family is singular
    /// or too long (the paper's own limit).
    PureLateralOffset { along: f64, across: f64 },
    /// Candidates exist but none passes Algorithms 1 and 2.
    NoAdmissibleCandidate { singular: usize, wrong_direction: usize, too_long: usize, length_factor: f64 },
    /// With the given limits the robot cannot follow the plan in tau.
    TauTooShort { tau: f64, minimum_tau: f64, v_peak: f64, omega_peak: f64 },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::InvalidParameter { parameter, value } => write!(
                f,
                "invalid parameter {} = {}: it must be {}",
                parameter.name(),
                value,
                parameter.rule().describe()
            ),
            Error::InvalidOption { name, value, allowed } => {
                write!(f, "invalid option {name} = {value}: allowed are {allowed}")
            }
            Error::StartOnGoal { distance } => write!(
                f,
                "the start is already on the goal (the controlled point is {distance:.3e} m from it): \
                 there is no path to plan; move the goal or the start"
            ),
            Error::PureLateralOffset { along, across } => write!(
                f,
                "the start is beside the goal, across its heading ({across:.3} m sideways, {along:.3} m along it): \
                 every path family is singular or too long there (the method's own limit); \
                 start from further behind or ahead of the goal, or plan through an intermediate pose"
            ),
            Error::NoAdmissibleCandidate { singular, wrong_direction, too_long, length_factor } => write!(
                f,
                "no admissible path: of the candidates, {singular} are singular, {wrong_direction} would end \
                 with the wrong heading for their motion direction and {too_long} are longer than \
                 length_factor = {length_factor} times the straight distance; raise length_factor or \
                 allow both directions (direction_mode = 0)"
            ),
            Error::TauTooShort { tau, minimum_tau, v_peak, omega_peak } => write!(
                f,
                "tau = {tau} s is too short for the robot's limits: the planned motion peaks at \
                 {v_peak:.3} m/s and {omega_peak:.3} rad/s; tau >= {minimum_tau:.3} s keeps within v_max and omega_max"
            ),
        }
    }
}

impl std::error::Error for Error {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_parameter_and_its_rule() {
        let e = Parameter::L.check(0.0).unwrap_err();
        assert_eq!(e.to_string(), "invalid parameter l = 0: it must be a finite number greater than 0");
        let e = Parameter::Lookahead.check(1.0).unwrap_err();
        assert!(e.to_string().contains("lookahead = 1"), "{e}");
        assert!(Parameter::Kp.check(f64::NAN).is_err());
        assert!(Parameter::XGoal.check(f64::INFINITY).is_err());
        assert_eq!(Parameter::PhiStep.check(std::f64::consts::FRAC_PI_2), Ok(std::f64::consts::FRAC_PI_2));
        let e = Parameter::VMax.check_limit(Some(0.0)).unwrap_err();
        assert!(e.to_string().contains("v_max = 0: it must be a finite number greater than 0"), "{e}");
        assert_eq!(Parameter::VMax.limit(0.0), Ok(None));
        assert_eq!(Parameter::OmegaMax.limit(2.0), Ok(Some(2.0)));
        assert!(Parameter::OmegaMax.limit(-2.0).is_err());
    }
}
