//! The integer codes by which FMUs and the command-line tool select and report the
//! enumerations, each with its label: one declaration gives `code`, `from_code`,
//! `label` and the "1 PIC, 2 STC" text of the variable descriptions. The enumerations
//! are declared with their meaning in the layers below; their codes are attached here.

use crate::control::controller::ControllerKind;
use crate::control::identification::Identification;
use crate::numerics::geometry::Direction;
use crate::planning::candidate::Assessed;
use crate::planning::options::{DirectionMode, PlannerKind, Target};
use crate::planning::path::Family;
use crate::planning::reference::TimeLaw;

/// An enumeration with an integer code and a label per variant.
pub trait Enumeration: Copy + Sized + 'static {
    /// (code, label) of every variant, in declaration order.
    const CHOICES: &'static [(i32, &'static str)];
    fn code(self) -> i32;
    fn from_code(code: i32) -> Option<Self>;
    fn label(self) -> &'static str;
}

/// "1 PIC, 2 STC": the choices as the variable descriptions list them.
pub fn describe(choices: &[(i32, &str)]) -> String {
    choices.iter().map(|(code, label)| format!("{code} {label}")).collect::<Vec<_>>().join(", ")
}

/// "C_y 70 deg in the 75 deg frame, backward": a chosen path by its family, the cubic's
/// start angle, the frame's turn (unless the paper's) and the direction.
pub fn describe_path(path: &Assessed) -> String {
    let spec = &path.spec;
    let phi = spec.phi.map(|p| format!(" {:.0} deg", p.to_degrees())).unwrap_or_default();
    let frame = match spec.frame {
        0.0 => String::new(),
        alpha => format!(" in the {:.0} deg frame", alpha.to_degrees()),
    };
    format!("{}{phi}{frame}, {}", spec.family.label(), spec.pass.label())
}

macro_rules! enumeration {
    ($ty:ident { $($variant:ident = $code:literal $label:literal),+ $(,)? }) => {
        impl Enumeration for $ty {
            const CHOICES: &'static [(i32, &'static str)] = &[$(($code, $label)),+];
            fn code(self) -> i32 {
                match self {
                    $($ty::$variant => $code,)+
                }
            }
            fn from_code(code: i32) -> Option<Self> {
                match code {
                    $($code => Some($ty::$variant),)+
                    _ => None,
                }
            }
            fn label(self) -> &'static str {
                match self {
                    $($ty::$variant => $label,)+
                }
            }
        }
    };
}

enumeration!(ControllerKind {
    Pic = 1 "PIC",
    Stc = 2 "STC",
    Tracker = 3 "Kanayama tracker (baseline)",
    Stabiliser = 4 "Aicardi stabiliser (baseline)",
});
enumeration!(DirectionMode { Auto = 0 "Algorithm 2 picks", Forward = 1 "forward only", Backward = 2 "backward only" });
enumeration!(Target { VirtualPoint = 0 "virtual point on the goal (paper)", Axle = 1 "axle centre on the goal" });
enumeration!(TimeLaw { Quintic = 0 "quintic", Linear = 1 "linear", Shaped = 2 "shaped by the limits (fastest within them, stretched to tau)" });
enumeration!(PlannerKind { Paper = 0 "the paper's Algorithm 1", HeadingExact = 1 "heading-exact (METHOD.md 11)" });
enumeration!(Family { Qy = 1 "Q_y", Qx = 2 "Q_x", Cy = 3 "C_y", Cx = 4 "C_x" });
enumeration!(Identification { Off = 0 "off", On = 1 "on (the turning point and the omega gain)" });
enumeration!(Direction { Forward = 1 "forward", Backward = -1 "backward" });

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trips<E: Enumeration + PartialEq + std::fmt::Debug>() {
        for &(code, label) in E::CHOICES {
            let e = E::from_code(code).unwrap();
            assert_eq!((e.code(), e.label()), (code, label));
        }
        let unused = E::CHOICES.iter().map(|c| c.0).max().unwrap() + 1;
        assert_eq!(E::from_code(unused), None);
    }

    #[test]
    fn codes_round_trip_and_refuse_others() {
        round_trips::<ControllerKind>();
        round_trips::<DirectionMode>();
        round_trips::<Target>();
        round_trips::<TimeLaw>();
        round_trips::<PlannerKind>();
        round_trips::<Family>();
        round_trips::<Direction>();
        round_trips::<Identification>();
        assert_eq!(&describe(ControllerKind::CHOICES)[..12], "1 PIC, 2 STC");
        assert_eq!(Direction::Backward.code(), -1);
    }
}
