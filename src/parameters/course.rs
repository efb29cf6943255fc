//! The course's String parameters as text: `waypoints` "x,y,theta_deg,t; ..." (m, deg,
//! absolute s) and `obstacles` "x,y,r; ..." (m). Entries are separated by ';', fields by
//! ','; whitespace around either and empty entries are ignored, so "" is none. Each
//! field obeys a rule (positions and times as their parameters', headings as theta's,
//! radii positive), and a bad entry is an error naming it. The canonical text (what the
//! getters return) joins entries with "; " and fields with ",", each number the shortest
//! decimal that reads back to the same value (angles: to the same radians); so
//! `parse(format(c)) == c` for every parsed course, and `format(parse(t))` is a fixed point.
//! Checks that need the time or the planner (waypoint times increasing and before tau, an
//! obstacle over the start or the goal) are the route's and the obstacles'.

use crate::numerics::geometry::{Pose, Vec2};
use crate::parameters::rule::Rule;
use crate::planning::course::{Obstacle, Waypoint};
use std::fmt;

/// A bad entry of a text parameter: its position (from 1, among the non-empty entries),
/// its text and what is wrong with it.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub index: usize,
    pub text: String,
    pub reason: String,
}

impl fmt::Display for Entry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "entry {} ('{}'): {}", self.index, self.text, self.reason)
    }
}

/// A value a text parameter holds: a list of entries.
pub trait Text: Sized {
    /// The shape of an entry, for descriptions: "x,y,theta_deg,t".
    const FORMAT: &'static str;
    fn parse(text: &str) -> Result<Self, Entry>;
    /// The canonical text.
    fn format(&self) -> String;
    /// Whether every entry obeys its fields' rules (a value made in code).
    fn check(&self) -> Result<(), Entry>;
}

/// A field of an entry: its name and rule, in the unit of the value held; `DEGREES`
/// fields hold radians and are written in degrees.
struct Field {
    name: &'static str,
    rule: Rule,
    unit: &'static str,
}

const DEGREES: &str = "deg";

/// What one entry holds, as its fields' values (SI units, radians).
trait Item: Sized {
    const FORMAT: &'static str;
    const FIELDS: &'static [Field];
    fn from_values(values: &[f64]) -> Self;
    fn values(&self) -> Vec<f64>;
}

const X: Field = Field { name: "x", rule: Rule::POSITION, unit: "m" };
const Y: Field = Field { name: "y", rule: Rule::POSITION, unit: "m" };

impl Item for Waypoint {
    const FORMAT: &'static str = "x,y,theta_deg,t";
    const FIELDS: &'static [Field] = &[
        X,
        Y,
        Field { name: "theta_deg", rule: Rule::ANGLE, unit: DEGREES },
        Field { name: "t", rule: Rule::TIME, unit: "s" },
    ];
    fn from_values(v: &[f64]) -> Self {
        Waypoint { pose: Pose { x: v[0], y: v[1], theta: v[2] }, t: v[3] }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.pose.x, self.pose.y, self.pose.theta, self.t]
    }
}

impl Item for Obstacle {
    const FORMAT: &'static str = "x,y,r";
    const FIELDS: &'static [Field] = &[X, Y, Field { name: "r", rule: Rule::OBSTACLE_RADIUS, unit: "m" }];
    fn from_values(v: &[f64]) -> Self {
        Obstacle { centre: Vec2 { x: v[0], y: v[1] }, radius: v[2] }
    }
    fn values(&self) -> Vec<f64> {
        vec![self.centre.x, self.centre.y, self.radius]
    }
}

/// A value as its field holds it, or why not.
fn admitted(field: &Field, value: f64) -> Result<(), String> {
    match field.rule.admits(value) {
        true => Ok(()),
        false if field.unit == DEGREES => Err(format!(
            "{} = {}: it must be a number in {}",
            field.name,
            degrees(value),
            field.rule.interval("rad", Some(DEGREES))
        )),
        false => Err(format!(
            "{} = {}: it must be a number in {}",
            field.name,
            number(value),
            field.rule.interval(field.unit, None)
        )),
    }
}

/// A number as the canonical text writes it: the shortest decimal that reads back to it,
/// with an exponent outside [1e-5, 1e16).
fn number(x: f64) -> String {
    if x == 0.0 || (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// An angle (rad) in degrees: the shortest decimal among the floats next to its degrees
/// that converts back to it exactly, if one does (every angle read from degrees does).
fn degrees(rad: f64) -> String {
    let d = rad.to_degrees();
    let nearby = (0..=8i64).map(|k| if k % 2 == 0 { k / 2 } else { -(k + 1) / 2 });
    nearby
        .map(|k| f64::from_bits(d.to_bits().wrapping_add_signed(k)))
        .filter(|c| c.is_finite() && c.to_radians() == rad)
        .map(number)
        .min_by_key(String::len) // the first of the shortest: the nearest
        .unwrap_or_else(|| number(d))
}

fn field_text(field: &Field, value: f64) -> String {
    match field.unit {
        DEGREES => degrees(value),
        _ => number(value),
    }
}

fn item_text<T: Item>(item: &T) -> String {
    T::FIELDS.iter().zip(item.values()).map(|(f, v)| field_text(f, v)).collect::<Vec<_>>().join(",")
}

/// One entry's values, or why it is bad.
fn parse_entry<T: Item>(text: &str) -> Result<T, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != T::FIELDS.len() {
        return Err(format!("{} fields where {} has {}", parts.len(), T::FORMAT, T::FIELDS.len()));
    }
    let mut values = Vec::with_capacity(parts.len());
    for (field, part) in T::FIELDS.iter().zip(parts) {
        let read: f64 = part.parse().map_err(|_| format!("{} '{part}' is not a number", field.name))?;
        let value = if field.unit == DEGREES { read.to_radians() } else { read };
        admitted(field, value)?;
        values.push(value);
    }
    Ok(T::from_values(&values))
}

impl<T: Item> Text for Vec<T> {
    const FORMAT: &'static str = T::FORMAT;

    fn parse(text: &str) -> Result<Self, Entry> {
        let entries = text.split(';').map(str::trim).filter(|e| !e.is_empty());
        entries
            .enumerate()
            .map(|(i, e)| parse_entry(e).map_err(|reason| Entry { index: i + 1, text: e.to_string(), reason }))
            .collect()
    }

    fn format(&self) -> String {
        self.iter().map(item_text).collect::<Vec<_>>().join("; ")
    }

    fn check(&self) -> Result<(), Entry> {
        for (i, item) in self.iter().enumerate() {
            for (field, value) in T::FIELDS.iter().zip(item.values()) {
                admitted(field, value).map_err(|reason| Entry { index: i + 1, text: item_text(item), reason })?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn waypoints(text: &str) -> Result<Vec<Waypoint>, String> {
        Vec::<Waypoint>::parse(text).map_err(|e| e.to_string())
    }
    fn obstacles(text: &str) -> Result<Vec<Obstacle>, String> {
        Vec::<Obstacle>::parse(text).map_err(|e| e.to_string())
    }

    #[test]
    fn entries_parse_with_loose_spacing_and_empty_entries() {
        assert_eq!(waypoints(""), Ok(vec![]));
        assert_eq!(waypoints(" ; ;"), Ok(vec![]));
        let w = waypoints(" 1, 2 ,90,10 ;; -1.5,0,-45,2e1;").unwrap();
        assert_eq!(w.len(), 2);
        assert_eq!(w[0], Waypoint { pose: Pose { x: 1.0, y: 2.0, theta: 90f64.to_radians() }, t: 10.0 });
        assert_eq!((w[1].pose.x, w[1].t), (-1.5, 20.0));
        assert_eq!(w.format(), "1,2,90,10; -1.5,0,-45,20");
        let o = obstacles("1,1,0.25;2,-3,1e-6").unwrap();
        assert_eq!(o[1], Obstacle { centre: Vec2 { x: 2.0, y: -3.0 }, radius: 1e-6 });
        assert_eq!(o.format(), "1,1,0.25; 2,-3,1e-6");
    }

    #[test]
    fn a_bad_entry_is_named() {
        for (text, message) in [
            ("0,0,0,1; 1,2,x,5", "entry 2 ('1,2,x,5'): theta_deg 'x' is not a number"),
            ("1,2,3", "entry 1 ('1,2,3'): 3 fields where x,y,theta_deg,t has 4"),
            ("1,2,3,inf", "entry 1 ('1,2,3,inf'): t = inf: it must be a number in [-1e9, 1e9] s"),
            ("nan,2,3,4", "entry 1 ('nan,2,3,4'): x = NaN: it must be a number in [-1e6, 1e6] m"),
            ("1,2,2e6,4", "entry 1 ('1,2,2e6,4'): theta_deg = 2000000: it must be a number in [-1e6, 1e6] deg"),
            ("1,,3,4", "entry 1 ('1,,3,4'): y '' is not a number"),
        ] {
            assert_eq!(waypoints(text), Err(message.to_string()), "{text}");
        }
        for (text, message) in [
            ("1,1,0", "entry 1 ('1,1,0'): r = 0: it must be a number in (0, 1e6] m"),
            ("1,1,1; 1,1,-0.5", "entry 2 ('1,1,-0.5'): r = -0.5: it must be a number in (0, 1e6] m"),
            ("1,1", "entry 1 ('1,1'): 2 fields where x,y,r has 3"),
        ] {
            assert_eq!(obstacles(text), Err(message.to_string()), "{text}");
        }
    }

    #[test]
    fn values_made_in_code_are_checked() {
        let bad = vec![Obstacle { centre: Vec2 { x: 0.0, y: 0.0 }, radius: f64::NAN }];
        assert_eq!(
            bad.check().unwrap_err().to_string(),
            "entry 1 ('0,0,NaN'): r = NaN: it must be a number in (0, 1e6] m"
        );
        assert_eq!(Vec::<Waypoint>::new().check(), Ok(()));
    }

    fn entry() -> impl Strategy<Value = String> {
        let position = -1e6..1e6f64;
        let angle = -1e6..1e6f64;
        let time = -1e9..1e9f64;
        let spaces = "[ ]{0,2}";
        (position.clone(), position, angle, time, spaces)
            .prop_map(|(x, y, a, t, s)| format!("{s}{x},{y}{s},{a},{t}{s}"))
    }

    proptest! {
        #[test]
        fn canonical_text_reads_back_exactly(entries in proptest::collection::vec(entry(), 0..6), trailing: bool) {
            let text = entries.join(";") + if trailing { ";" } else { "" };
            let parsed = Vec::<Waypoint>::parse(&text).unwrap();
            let canonical = parsed.format();
            let again = Vec::<Waypoint>::parse(&canonical).unwrap();
            prop_assert_eq!(&again, &parsed);
            for (a, b) in again.iter().zip(&parsed) {
                prop_assert_eq!(a.pose.theta.to_bits(), b.pose.theta.to_bits());
            }
            prop_assert_eq!(again.format(), canonical);
        }

        #[test]
        fn obstacles_read_back_exactly(list in proptest::collection::vec((-1e6..1e6f64, -1e6..1e6f64, 1e-9..1e6f64), 0..6)) {
            let obstacles: Vec<Obstacle> =
                list.iter().map(|&(x, y, r)| Obstacle { centre: Vec2 { x, y }, radius: r }).collect();
            let canonical = obstacles.format();
            prop_assert_eq!(Vec::<Obstacle>::parse(&canonical).unwrap(), obstacles);
        }

        #[test]
        fn degrees_read_back_to_the_same_radians(d in -1e6..1e6f64) {
            let rad = d.to_radians();
            let text = degrees(rad);
            prop_assert_eq!(text.parse::<f64>().unwrap().to_radians().to_bits(), rad.to_bits(), "{}", text);
        }
    }
}
