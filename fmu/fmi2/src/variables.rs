//! A model's variables, declared once: name, role, unit and accessors. The
//! modelDescription.xml, the value references (the position in the table) and the
//! get/set dispatch are all derived from this table. A builder method that does not
//! apply to the variable (a unit on an Integer, feedthrough on a parameter) panics when
//! the table is built: the table is built once, and any test that builds it catches it.

use crate::Model;

/// Reads a variable of type `T`.
pub type Getter<M, T> = Box<dyn Fn(&M) -> T + Send + Sync>;
/// Writes a variable of type `T`, or says why the value is refused.
pub type Setter<M, T> = Box<dyn Fn(&mut M, T) -> Result<(), <M as Model>::Error> + Send + Sync>;
/// Writes a String variable from text the layer copied out of the importer's buffer.
pub type TextSetter<M> = Box<dyn Fn(&mut M, &str) -> Result<(), <M as Model>::Error> + Send + Sync>;

/// How a variable is read and written; `set` is `None` for outputs.
pub enum Access<M: Model> {
    Real {
        get: Getter<M, f64>,
        set: Option<Setter<M, f64>>,
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer {
        get: Getter<M, i32>,
        set: Option<Setter<M, i32>>,
        min: Option<i32>,
        max: Option<i32>,
    },
    /// Text, read as an owned string (the layer keeps what fmi2GetString hands out).
    String {
        get: Getter<M, String>,
        set: Option<TextSetter<M>>,
    },
}

/// The role of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Set before initialization ends (causality parameter, variability fixed) or, if
    /// `tunable`, also between steps (variability tunable; the model hears of it through
    /// `Model::tuned`).
    Parameter {
        tunable: bool,
    },
    Input,
    /// Calculated; `feedthrough`: depends on the inputs at the same communication point;
    /// `discrete`: changes only at initialization or events.
    Output {
        feedthrough: bool,
        discrete: bool,
    },
}

pub struct Variable<M: Model> {
    pub name: &'static str,
    pub description: String,
    pub role: Role,
    pub access: Access<M>,
}

/// A variable whose role is chosen and whose type is not yet.
pub struct Declared {
    name: &'static str,
    description: String,
    role: Role,
}

impl Declared {
    fn settable(&self, what: &str) {
        assert!(
            !matches!(self.role, Role::Output { .. }),
            "variable '{}': an output cannot be {what}; use the _output builder",
            self.name
        );
    }
    fn readonly(&self) {
        assert!(matches!(self.role, Role::Output { .. }), "variable '{}': only outputs are read-only", self.name);
    }
    fn with<M: Model>(self, access: Access<M>) -> Variable<M> {
        Variable { name: self.name, description: self.description, role: self.role, access }
    }

    /// A Real parameter or input whose every finite value is accepted.
    pub fn real<M: Model>(
        self,
        unit: &'static str,
        get: impl Fn(&M) -> f64 + Send + Sync + 'static,
        set: impl Fn(&mut M, f64) + Send + Sync + 'static,
    ) -> Variable<M> {
        self.real_checked(unit, get, move |m, v| {
            set(m, v);
            Ok(())
        })
    }
    /// A Real parameter or input whose setter may refuse a value.
    pub fn real_checked<M: Model>(
        self,
        unit: &'static str,
        get: impl Fn(&M) -> f64 + Send + Sync + 'static,
        set: impl Fn(&mut M, f64) -> Result<(), M::Error> + Send + Sync + 'static,
    ) -> Variable<M> {
        self.settable("set");
        let unit = (!unit.is_empty()).then_some(unit);
        self.with(Access::Real {
            get: Box::new(get),
            set: Some(Box::new(set)),
            unit,
            display_unit: None,
            min: None,
            max: None,
        })
    }
    /// An Integer parameter or input; the setter may refuse a value (e.g. an
    /// enumeration code out of range).
    pub fn integer<M: Model>(
        self,
        get: impl Fn(&M) -> i32 + Send + Sync + 'static,
        set: impl Fn(&mut M, i32) -> Result<(), M::Error> + Send + Sync + 'static,
    ) -> Variable<M> {
        self.settable("set");
        self.with(Access::Integer { get: Box::new(get), set: Some(Box::new(set)), min: None, max: None })
    }
    /// A Real output.
    pub fn real_output<M: Model>(
        self,
        unit: &'static str,
        get: impl Fn(&M) -> f64 + Send + Sync + 'static,
    ) -> Variable<M> {
        self.readonly();
        let unit = (!unit.is_empty()).then_some(unit);
        self.with(Access::Real { get: Box::new(get), set: None, unit, display_unit: None, min: None, max: None })
    }
    /// A String parameter or input; the setter gets the text (UTF-8, copied) and may
    /// refuse it.
    pub fn text<M: Model>(
        self,
        get: impl Fn(&M) -> String + Send + Sync + 'static,
        set: impl Fn(&mut M, &str) -> Result<(), M::Error> + Send + Sync + 'static,
    ) -> Variable<M> {
        self.settable("set");
        self.with(Access::String { get: Box::new(get), set: Some(Box::new(set)) })
    }
    /// An Integer output.
    pub fn integer_output<M: Model>(self, get: impl Fn(&M) -> i32 + Send + Sync + 'static) -> Variable<M> {
        self.readonly();
        self.with(Access::Integer { get: Box::new(get), set: None, min: None, max: None })
    }
}

impl<M: Model> Variable<M> {
    pub fn parameter(name: &'static str, description: impl Into<String>) -> Declared {
        Declared { name, description: description.into(), role: Role::Parameter { tunable: false } }
    }
    pub fn input(name: &'static str, description: impl Into<String>) -> Declared {
        Declared { name, description: description.into(), role: Role::Input }
    }
    /// An output that does not depend on the inputs at the same instant.
    pub fn output(name: &'static str, description: impl Into<String>) -> Declared {
        Declared { name, description: description.into(), role: Role::Output { feedthrough: false, discrete: false } }
    }

    fn output_flags(&mut self, what: &str) -> (&mut bool, &mut bool) {
        match &mut self.role {
            Role::Output { feedthrough, discrete } => (feedthrough, discrete),
            _ => panic!("variable '{}': only outputs can be {what}", self.name),
        }
    }
    /// The parameter may also be set between steps (variability tunable).
    pub fn tunable(mut self) -> Self {
        match &mut self.role {
            Role::Parameter { tunable } => *tunable = true,
            _ => panic!("variable '{}': only parameters can be tunable", self.name),
        }
        self
    }
    /// The output depends directly on the inputs (direct feedthrough).
    pub fn feedthrough(mut self) -> Self {
        *self.output_flags("feedthrough").0 = true;
        self
    }
    /// The output changes only when initialization ends.
    pub fn discrete(mut self) -> Self {
        *self.output_flags("discrete").1 = true;
        self
    }
    pub fn display_unit(mut self, display: &'static str) -> Self {
        match &mut self.access {
            Access::Real { unit: Some(_), display_unit, .. } => *display_unit = Some(display),
            _ => panic!("variable '{}': a display unit needs a Real with a unit", self.name),
        }
        self
    }
    /// Inclusive bounds advertised in the description (Real).
    pub fn bounds(mut self, lo: Option<f64>, hi: Option<f64>) -> Self {
        match &mut self.access {
            Access::Real { min, max, .. } => (*min, *max) = (lo, hi),
            Access::Integer { .. } => panic!("variable '{}': Real bounds on an Integer; use range", self.name),
            Access::String { .. } => panic!("variable '{}': bounds on a String", self.name),
        }
        self
    }
    /// Inclusive range advertised in the description (Integer).
    pub fn range(mut self, lo: i32, hi: i32) -> Self {
        match &mut self.access {
            Access::Integer { min, max, .. } => (*min, *max) = (Some(lo), Some(hi)),
            Access::Real { .. } => panic!("variable '{}': an Integer range on a Real; use bounds", self.name),
            Access::String { .. } => panic!("variable '{}': a range on a String", self.name),
        }
        self
    }

    pub fn type_name(&self) -> &'static str {
        match self.access {
            Access::Real { .. } => "Real",
            Access::Integer { .. } => "Integer",
            Access::String { .. } => "String",
        }
    }

    pub fn unit(&self) -> Option<&'static str> {
        match self.access {
            Access::Real { unit, .. } => unit,
            Access::Integer { .. } | Access::String { .. } => None,
        }
    }
}
