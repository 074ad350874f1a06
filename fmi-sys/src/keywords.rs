//! The keywords of a `ScalarVariable` in `modelDescription.xml` (FMI 2.0 §2.2.7), each with
//! its XML spelling both ways.

use std::fmt;
use std::str::FromStr;

/// A keyword that is not one of its attribute's values.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownKeyword {
    /// The attribute: `causality`, `variability` or `initial`.
    pub attribute: &'static str,
    /// What the document said.
    pub found: String,
}

impl fmt::Display for UnknownKeyword {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} {:?}", self.attribute, self.found)
    }
}

impl std::error::Error for UnknownKeyword {}

macro_rules! keyword_enum {
    ($(#[$doc:meta])* $ty:ident, $attribute:literal { $($(#[$vdoc:meta])* $text:literal => $variant:ident,)* }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $ty {
            $($(#[$vdoc])* $variant,)*
        }

        impl $ty {
            /// The spelling in `modelDescription.xml`.
            pub const fn xml_name(self) -> &'static str {
                match self {
                    $($ty::$variant => $text,)*
                }
            }
        }

        impl FromStr for $ty {
            type Err = UnknownKeyword;
            fn from_str(s: &str) -> Result<Self, UnknownKeyword> {
                match s {
                    $($text => Ok($ty::$variant),)*
                    other => Err(UnknownKeyword { attribute: $attribute, found: other.to_string() }),
                }
            }
        }
    };
}

keyword_enum!(
    /// `causality`.
    Causality, "causality" {
        "parameter" => Parameter,
        "calculatedParameter" => CalculatedParameter,
        "input" => Input,
        "output" => Output,
        "local" => Local,
        /// the independent variable (time); an FMU may declare at most one
        "independent" => Independent,
    }
);

keyword_enum!(
    /// `variability`.
    Variability, "variability" {
        "constant" => Constant,
        "fixed" => Fixed,
        "tunable" => Tunable,
        "discrete" => Discrete,
        "continuous" => Continuous,
    }
);

keyword_enum!(
    /// `initial`.
    Initial, "initial" {
        "exact" => Exact,
        "approx" => Approx,
        "calculated" => Calculated,
    }
);

keyword_enum!(
    /// The type element of a `ScalarVariable`, which decides the `fmi2Get*`/`fmi2Set*`
    /// family (an `Enumeration` goes through the Integer functions).
    VarType, "type" {
        "Real" => Real,
        "Integer" => Integer,
        "Boolean" => Boolean,
        "String" => String,
        "Enumeration" => Enumeration,
    }
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_keyword_reads_back_as_itself() {
        for c in [
            Causality::Parameter,
            Causality::CalculatedParameter,
            Causality::Input,
            Causality::Output,
            Causality::Local,
            Causality::Independent,
        ] {
            assert_eq!(c.xml_name().parse::<Causality>(), Ok(c));
        }
        for v in [
            Variability::Constant,
            Variability::Fixed,
            Variability::Tunable,
            Variability::Discrete,
            Variability::Continuous,
        ] {
            assert_eq!(v.xml_name().parse::<Variability>(), Ok(v));
        }
        for i in [Initial::Exact, Initial::Approx, Initial::Calculated] {
            assert_eq!(i.xml_name().parse::<Initial>(), Ok(i));
        }
    }

    #[test]
    fn an_unknown_keyword_names_its_attribute() {
        let e = "Parameter".parse::<Causality>().unwrap_err();
        assert_eq!(e.to_string(), "unknown causality \"Parameter\"");
    }
}
