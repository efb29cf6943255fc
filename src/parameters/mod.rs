//! Layer 6, the parameters: one record per user-settable parameter (`table`, with the
//! rules of `rule`), the enumerations' codes and labels (`codes`), the text of the
//! course's String parameters (`course`), the one error type
//! (`error`), and the checks with the crate's checked entry points (`check`). No layer
//! below imports this one.

pub mod check;
pub mod codes;
pub mod course;
pub mod error;
pub mod rule;
pub mod table;
