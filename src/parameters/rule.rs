//! The interval a Real parameter's value must lie in, and how bounds are written.

/// The interval a Real parameter's value must lie in. Every rule is bounded, so that no
/// admitted value can make the planner, the trackers or the plant overflow (the limits
/// are far beyond any robot's); the bounds are the model description's min and max, and
/// an open bound, which min/max cannot say, is stated in the description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rule {
    pub min: f64,
    pub max: f64,
    pub min_open: bool,
    pub max_open: bool,
    /// 0 is admitted too, below the interval (a value that means "choose for me"); the
    /// model description's min is then 0.
    pub or_zero: bool,
}

pub const DEG: f64 = std::f64::consts::PI / 180.0;

impl Rule {
    const fn closed(min: f64, max: f64) -> Rule {
        Rule { min, max, min_open: false, max_open: false, or_zero: false }
    }
    /// Positions and goals (m): 1000 km either way.
    pub const POSITION: Rule = Rule::closed(-1e6, 1e6);
    /// Headings (rad): a million degrees either way.
    pub const ANGLE: Rule = Rule::closed(-1e6 * DEG, 1e6 * DEG);
    pub const GAIN: Rule = Rule::closed(0.0, 1e4);
    /// l (m).
    pub const OFFSET: Rule = Rule::closed(1e-4, 1e2);
    /// tau (s); 0: as early as the limits allow (`check`: the shaped time law only).
    pub const ARRIVAL: Rule = Rule { or_zero: true, ..Rule::closed(1e-3, 1e7) };
    /// The cubics' start-angle step: at most 2 + 2 x 92 candidates a frame and pass.
    pub const PHI_STEP: Rule = Rule::closed(2.0 * DEG, 90.0 * DEG);
    pub const FRACTION: Rule = Rule { min: 0.0, max: 1.0, min_open: true, max_open: true, or_zero: false };
    pub const LENGTH_FACTOR: Rule = Rule::closed(1.0, 1e3);
    /// A speed limit; 0 means none.
    pub const LIMIT: Rule = Rule::closed(0.0, 1e6);
    /// An actuator's time constant (s); 0 means none.
    pub const TIME_CONSTANT: Rule = Rule::closed(0.0, 1e3);
    /// A wheel's radius or the track (m): from 1 mm, so that wheel speeds stay finite.
    pub const DIMENSION: Rule = Rule::closed(1e-3, 1e2);
    /// A disturbance offset (m/s or rad/s).
    pub const DISTURBANCE: Rule = Rule::closed(-1e3, 1e3);
    pub const AMPLITUDE: Rule = Rule::closed(0.0, 1e3);
    /// A disturbance frequency (Hz): the plant's substeps resolve up to 100 Hz.
    pub const FREQUENCY: Rule = Rule::closed(0.0, 100.0);
    /// A push velocity (m/s).
    pub const PUSH: Rule = Rule::closed(-1e3, 1e3);
    /// A sensor's position noise (m).
    pub const NOISE: Rule = Rule::closed(0.0, 1e3);
    /// A sensor's sample period (s); 0 means every communication point.
    pub const PERIOD: Rule = Rule::closed(0.0, 1e4);
    /// A sensor's latency (s): its history keeps at most about 2 x 1000 poses and is exact
    /// for steps of at least latency / 1000, so 1 ms at the longest (`robot::sensor::SLOTS`).
    pub const LATENCY: Rule = Rule::closed(0.0, 1.0);
    /// A sensor's position bias (m).
    pub const BIAS: Rule = Rule::closed(-1e3, 1e3);
    /// A sensor's heading noise (rad).
    pub const ANGLE_NOISE: Rule = Rule::closed(0.0, 180.0 * DEG);
    /// A sensor's heading bias (rad).
    pub const ANGLE_BIAS: Rule = Rule::closed(-180.0 * DEG, 180.0 * DEG);
    /// A probability of missing a sample: 1 would never deliver one.
    pub const PROBABILITY: Rule = Rule { min: 0.0, max: 1.0, min_open: false, max_open: true, or_zero: false };
    /// The time between replans (s); 0 means never.
    pub const REPLAN_PERIOD: Rule = Rule::closed(0.0, 1e7);
    /// A tracking error that triggers a replan (m); 0 means never.
    pub const TRACKING_ERROR: Rule = Rule::closed(0.0, 1e3);
    /// A time of the run (s).
    pub const TIME: Rule = Rule::closed(-1e9, 1e9);
    pub const DURATION: Rule = Rule::closed(0.0, 1e9);
    pub const STEP: Rule = Rule { min: 0.0, max: 1e6, min_open: true, max_open: false, or_zero: false };
    /// The radius of the robot's circle (m); 0 is a point.
    pub const ROBOT_RADIUS: Rule = Rule::closed(0.0, 1e3);
    /// An obstacle's radius (m).
    pub const OBSTACLE_RADIUS: Rule = Rule { min: 0.0, max: 1e6, min_open: true, max_open: false, or_zero: false };

    /// Short-circuit: a value strictly inside costs two comparisons (pose inputs are
    /// checked at every step).
    pub fn admits(self, value: f64) -> bool {
        let above = value > self.min || (!self.min_open && value == self.min);
        let below = value < self.max || (!self.max_open && value == self.max);
        (above && below) || (self.or_zero && value == 0.0) // false for NaN
    }

    /// The closed interval the model description advertises (min, max).
    pub fn bounds(self) -> (Option<f64>, Option<f64>) {
        (Some(if self.or_zero { 0.0 } else { self.min }), Some(self.max))
    }

    /// Whether the rule says more than the model description's min and max can.
    pub fn has_open_bound(self) -> bool {
        self.min_open || self.max_open || self.or_zero
    }

    /// "a number in [0.0001, 100] m" (or "0 or a number in ..."): what the rule admits.
    pub fn admitted(self, unit: &str, display_unit: Option<&str>) -> String {
        let zero = if self.or_zero { "0 or " } else { "" };
        format!("{zero}a number in {}", self.interval(unit, display_unit))
    }

    /// "[0.0001, 100] m", in the display unit where there is one.
    pub fn interval(self, unit: &str, display_unit: Option<&str>) -> String {
        let (factor, unit) = match display_unit {
            Some("deg") => (1.0 / DEG, "deg"),
            _ => (1.0, unit),
        };
        let (open, close) = (if self.min_open { "(" } else { "[" }, if self.max_open { ")" } else { "]" });
        let text = format!("{open}{}, {}{close}", number(self.min * factor), number(self.max * factor));
        match unit {
            "" | "1" => text,
            unit => format!("{text} {unit}"),
        }
    }
}

/// A bound as people write it: 0.1, 90, 1e6, 1e-4.
pub fn number(x: f64) -> String {
    if x != 0.0 && !(1e-3..1e4).contains(&x.abs()) {
        // rounded to 10 digits first, so that 1e6 deg reads 1e6 after the conversion from rad
        let rounded: f64 = format!("{x:.9e}").parse().unwrap_or(x);
        format!("{rounded:e}")
    } else {
        // rounded to 10 digits, so that 90 deg reads 90 after the conversion from rad
        let rounded = format!("{x:.10}");
        rounded.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_admit_as_they_read() {
        for rule in [Rule::POSITION, Rule::ARRIVAL, Rule::FRACTION, Rule::PROBABILITY, Rule::STEP] {
            let (lo, hi) = (rule.min, rule.max);
            assert_eq!(rule.admits(lo), !rule.min_open || (rule.or_zero && lo == 0.0), "{rule:?} at its min");
            assert_eq!(rule.admits(hi), !rule.max_open, "{rule:?} at its max");
            assert!(rule.admits(0.5 * (lo + hi)), "{rule:?} inside");
            assert!(!rule.admits(hi.next_up()), "{rule:?} above its max");
            assert_eq!(rule.admits(lo.next_down()), rule.or_zero && lo.next_down() == 0.0, "{rule:?} below its min");
            assert!(rule.admits(lo.next_up()) && rule.admits(hi.next_down()), "{rule:?} just inside");
            assert_eq!(rule.admits(0.0), rule.or_zero || (lo < 0.0 && hi > 0.0) || (lo == 0.0 && !rule.min_open));
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert!(!rule.admits(bad), "{rule:?} admits {bad}");
            }
        }
    }
}
