//! Command-line values that name a member of an enum by its id: one parser
//! for every enum that lists its members (`ALL`) and names them (`id`), so
//! the command line accepts exactly the ids the rest of gfxlab uses.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use gfxlab_core::ray_sphere::{Precision, Solver};
use gfxlab_core::subdivision::Scheme;
use gfxlab_core::tessellation::Fit;

use crate::state::subdivision::{Compare, Part, View};
use crate::theme::ThemeChoice;
use crate::viewport::Shading;

/// An enum whose members the command line names by their ids.
pub trait Choice: Copy + Send + Sync + 'static {
    /// Every member, in the order `--help` lists them.
    fn all() -> &'static [Self];
    /// The member's id.
    fn id(self) -> &'static str;
}

/// The clap parser for a [`Choice`]: it accepts the members' ids, lists them
/// in `--help`, and refuses anything else with that list.
pub fn choice<T: Choice>() -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(T::all().iter().map(|member| member.id())).map(|id: String| {
        *T::all()
            .iter()
            .find(|member| member.id() == id)
            .expect("clap passes on only the ids it was given")
    })
}

macro_rules! choices {
    ($($t:ty),* $(,)?) => {
        $(impl Choice for $t {
            fn all() -> &'static [Self] {
                &<$t>::ALL
            }
            fn id(self) -> &'static str {
                <$t>::id(self)
            }
        })*
    };
}

choices!(
    Compare,
    Fit,
    Part,
    Precision,
    Scheme,
    Shading,
    Solver,
    ThemeChoice,
    View,
);

#[cfg(test)]
mod tests {
    use super::*;

    fn parse<T: Choice>(text: &str) -> Result<T, clap::Error> {
        let command = clap::Command::new("gfxlab");
        choice::<T>().parse_ref(&command, None, std::ffi::OsStr::new(text))
    }

    #[test]
    fn every_id_parses_to_its_member_and_others_are_refused() {
        fn round_trip<T: Choice + PartialEq + std::fmt::Debug>() {
            for &member in T::all() {
                assert_eq!(parse::<T>(member.id()).expect("an id parses"), member);
            }
            assert!(parse::<T>("no-such-id").is_err());
        }
        round_trip::<Compare>();
        round_trip::<Fit>();
        round_trip::<Part>();
        round_trip::<Precision>();
        round_trip::<Scheme>();
        round_trip::<Shading>();
        round_trip::<Solver>();
        round_trip::<ThemeChoice>();
        round_trip::<View>();
    }

    #[test]
    fn the_command_line_ids_are_the_ones_scripts_use() {
        assert_eq!(
            parse::<Scheme>("catmull-clark").ok(),
            Some(Scheme::CatmullClark)
        );
        assert_eq!(
            parse::<Compare>("kobbelt").ok(),
            Some(Compare::Preset(gfxlab_core::subdivision::Preset::Kobbelt {
                omega: 1.0
            }))
        );
        assert_eq!(parse::<Precision>("f32").ok(), Some(Precision::F32));
    }
}
