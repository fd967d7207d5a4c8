//! Named options (`constraint="exact"`, `part="rot"`, …): one parser and one
//! error message for all of them.
//!
//! The core's functions take the enums; only a binding parses names.

use super::error::{Error, Result};

/// An option with a fixed set of names.
pub trait Choice: Copy + PartialEq + Sized + 'static {
    /// The argument's name in errors (`"constraint"`).
    const ARGUMENT: &'static str;
    /// Every value with its name, the default first.
    const CHOICES: &'static [(&'static str, Self)];

    /// The value called `name`, or [`Error::UnknownChoice`].
    fn parse(name: &str) -> Result<Self> {
        Self::CHOICES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, v)| v)
            .ok_or_else(|| Self::unknown(format!("'{name}'")))
    }

    /// The error for a value that is not a name (`got` as the caller prints it).
    fn unknown(got: String) -> Error {
        Error::UnknownChoice {
            argument: Self::ARGUMENT,
            got,
            choices: Self::names(),
        }
    }

    /// The name of `self`.
    fn name(self) -> &'static str {
        Self::CHOICES
            .iter()
            .find(|(_, v)| *v == self)
            .map_or("", |(n, _)| n)
    }

    /// Every name, the default first.
    fn names() -> Vec<&'static str> {
        Self::CHOICES.iter().map(|(n, _)| *n).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Colour {
        Red,
        Blue,
    }
    impl Choice for Colour {
        const ARGUMENT: &'static str = "colour";
        const CHOICES: &'static [(&'static str, Self)] =
            &[("red", Colour::Red), ("blue", Colour::Blue)];
    }

    #[test]
    fn names_round_trip_and_unknown_names_list_the_choices() {
        for &(name, value) in Colour::CHOICES {
            assert_eq!(Colour::parse(name), Ok(value));
            assert_eq!(value.name(), name);
        }
        let e = Colour::parse("green").unwrap_err();
        assert_eq!(
            e.to_string(),
            "colour must be one of 'red', 'blue'; got 'green'"
        );
    }
}
