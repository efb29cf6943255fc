//! The integer codes by which FMUs and the command-line tool select the enumerations.

use crate::controller::ControllerKind;
use crate::error::Error;
use crate::planner::{DirectionMode, Target};
use crate::reference::TimeLaw;

macro_rules! codes {
    ($ty:ident, $name:literal, $allowed:literal, { $($variant:ident = $code:literal),+ $(,)? }) => {
        impl $ty {
            /// The variant with this code, or `Error::InvalidOption`.
            pub fn from_code(code: i32) -> Result<Self, Error> {
                match code {
                    $($code => Ok($ty::$variant),)+
                    _ => Err(Error::InvalidOption { name: $name, value: code.into(), allowed: $allowed }),
                }
            }
            pub fn code(self) -> i32 {
                match self {
                    $($ty::$variant => $code,)+
                }
            }
        }
    };
}

codes!(ControllerKind, "controller", "1 (PIC) and 2 (STC)", { Pic = 1, Stc = 2 });
codes!(DirectionMode, "direction_mode", "0 (Algorithm 2 picks), 1 (forward only) and 2 (backward only)",
    { Auto = 0, Forward = 1, Backward = 2 });
codes!(Target, "target", "0 (virtual point on the goal) and 1 (axle centre on the goal)", { VirtualPoint = 0, Axle = 1 });
codes!(TimeLaw, "time_law", "0 (quintic) and 1 (linear)", { Quintic = 0, Linear = 1 });

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_and_refuse_others() {
        for code in 0..=2 {
            assert_eq!(DirectionMode::from_code(code).unwrap().code(), code);
        }
        assert_eq!(ControllerKind::from_code(2), Ok(ControllerKind::Stc));
        let e = ControllerKind::from_code(3).unwrap_err();
        assert_eq!(e.to_string(), "invalid option controller = 3: allowed are 1 (PIC) and 2 (STC)");
        assert!(Target::from_code(-1).is_err());
        assert!(TimeLaw::from_code(2).is_err());
    }
}
