//! Typed lesson settings. A lesson declares its own switches once, as a struct
//! with [`settings!`] (and its options as enums with [`choice!`]); the macro
//! writes the key=value table ([`Spec`]s) that the CLI `--set`, page URLs, "copy
//! link", `shadowlab lessons` and the egui controls share, and the conversions
//! between that table and the struct. Inside a lesson, settings are fields:
//! `settings.bias`, `settings.filter == Filter::Pcf`, never a key read as text.

use crate::i18n::Tr;
use crate::state::params::{Spec, Value};
use glam::Vec3;

/// A lesson's settings struct, as [`settings!`] writes it.
pub trait Settings: Clone + Default + PartialEq + std::fmt::Debug + 'static {
    /// One row per field, in declaration order: the key, label, kind and default.
    const SPECS: &'static [Spec];
    /// Read from the table (one value per spec). A value of the wrong kind, which
    /// only a bug can produce, reads as the field's default.
    fn from_values(values: &[Value]) -> Self;
    fn to_values(&self) -> Vec<Value>;
}

/// A field type a setting can have: one [`Value`] variant.
pub trait SettingValue: Sized + Copy {
    fn from_value(value: Value) -> Option<Self>;
    fn to_value(self) -> Value;
}

/// The field types that are one `Value` variant as they are.
macro_rules! plain_setting_value {
    ($($ty:ty => $variant:ident),*) => {$(
        impl SettingValue for $ty {
            fn from_value(value: Value) -> Option<Self> {
                if let Value::$variant(v) = value {
                    Some(v)
                } else {
                    None
                }
            }
            fn to_value(self) -> Value {
                Value::$variant(self)
            }
        }
    )*};
}

// A `Vec3` setting is a light position, checked against the plane by `State::apply`.
plain_setting_value!(f32 => Float, bool => Bool, Vec3 => Point);

/// Counts and sizes: `Int` values, never negative (their ranges start at 0 or more).
impl SettingValue for u32 {
    fn from_value(value: Value) -> Option<Self> {
        if let Value::Int(v) = value {
            u32::try_from(v).ok()
        } else {
            None
        }
    }
    fn to_value(self) -> Value {
        Value::Int(i32::try_from(self).unwrap_or(i32::MAX))
    }
}

/// An enum of options, as [`choice!`] writes it.
pub trait Choice: Copy + PartialEq + 'static {
    /// (key, label) per variant, in declaration order.
    const OPTIONS: &'static [(&'static str, Tr)];
    const ALL: &'static [Self];
}

/// Declare an enum of options: `Variant = ("key", tr("English", "Русский"))`.
/// The variants are numbered from 0 in order (`as u32` gives the number the
/// shaders see).
///
/// `choice! { impl Name { Variant = ("key", label), ... } }` makes an enum declared
/// elsewhere a setting's options (the truth's `Formula` and `LightShape`, which know
/// nothing of settings): its keys and labels are the lesson's.
#[macro_export]
macro_rules! choice {
    (impl $name:ident { $($variant:ident = ($key:literal, $label:expr)),+ $(,)? }) => {
        impl $crate::state::settings::Choice for $name {
            const OPTIONS: &'static [(&'static str, $crate::i18n::Tr)] = &[$(($key, $label)),+];
            const ALL: &'static [Self] = &[$($name::$variant),+];
        }

        impl $crate::state::settings::SettingValue for $name {
            fn from_value(value: $crate::state::params::Value) -> Option<Self> {
                match value {
                    $crate::state::params::Value::Choice(i) => {
                        <Self as $crate::state::settings::Choice>::ALL.get(i).copied()
                    }
                    _ => None,
                }
            }
            fn to_value(self) -> $crate::state::params::Value {
                let all = <Self as $crate::state::settings::Choice>::ALL;
                $crate::state::params::Value::Choice(all.iter().position(|v| *v == self).unwrap_or(0))
            }
        }
    };
    ($(#[$meta:meta])* $vis:vis enum $name:ident {
        $($(#[$vmeta:meta])* $variant:ident = ($key:literal, $label:expr)),+ $(,)?
    }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(u32)]
        $vis enum $name { $($(#[$vmeta])* $variant),+ }

        $crate::choice!(impl $name { $($variant = ($key, $label)),+ });

        impl $name {
            /// The option as a setting's value (typed, usable in a `const`).
            #[allow(dead_code)]
            pub const fn as_value(self) -> $crate::state::params::Value {
                $crate::state::params::Value::Choice(self as usize)
            }
        }
    };
}

/// Declare a lesson's settings struct. Each field is
/// `name: Type = default, "url-key", label, Kind`, with `Kind` one of
/// `Float { min, max }`, `Int { min, max }` (a `u32` field), `Size { min, max,
/// texture }` (a `u32` field: what sizes the lesson's work), `Bool`, `Point` (a
/// light position, a `Vec3`) or `Choice` (an enum declared with [`choice!`]).
#[macro_export]
macro_rules! settings {
    ($(#[$meta:meta])* $vis:vis struct $name:ident {
        $($(#[$fmeta:meta])* $field:ident : $ty:ty = $default:expr, $key:literal, $label:expr, $kind:ident $({ $($args:tt)* })?);* $(;)?
    }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        $vis struct $name { $($(#[$fmeta])* pub $field: $ty),* }

        impl Default for $name {
            fn default() -> Self {
                Self { $($field: $default),* }
            }
        }

        impl $crate::state::settings::Settings for $name {
            const SPECS: &'static [$crate::state::params::Spec] = &[$(
                $crate::state::params::Spec {
                    key: $key,
                    label: $label,
                    kind: $crate::settings!(@kind $ty, $kind $({ $($args)* })?),
                    default: $crate::settings!(@value $kind, $default),
                }
            ),*];

            fn from_values(values: &[$crate::state::params::Value]) -> Self {
                let mut settings = Self::default();
                let mut values = values.iter().copied();
                $(
                    if let Some(v) = values.next().and_then(<$ty as $crate::state::settings::SettingValue>::from_value) {
                        settings.$field = v;
                    }
                )*
                settings
            }

            fn to_values(&self) -> Vec<$crate::state::params::Value> {
                vec![$($crate::state::settings::SettingValue::to_value(self.$field)),*]
            }
        }
    };
    (@kind $ty:ty, Choice) => { $crate::state::params::Kind::Choice(<$ty as $crate::state::settings::Choice>::OPTIONS) };
    (@kind $ty:ty, $kind:ident $({ $($args:tt)* })?) => { $crate::state::params::Kind::$kind $({ $($args)* })? };
    (@value Float, $d:expr) => { $crate::state::params::Value::Float($d) };
    (@value Int, $d:expr) => { $crate::state::params::Value::Int($d as i32) };
    (@value Size, $d:expr) => { $crate::state::params::Value::Int($d as i32) };
    (@value Bool, $d:expr) => { $crate::state::params::Value::Bool($d) };
    (@value Point, $d:expr) => { $crate::state::params::Value::Point($d) };
    (@value Choice, $d:expr) => { $crate::state::params::Value::Choice($d as usize) };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::i18n::tr;
    use crate::state::params::Kind;

    crate::choice! {
        enum Mode {
            Off = ("off", tr("off", "выкл")),
            On = ("on", tr("on", "вкл")),
        }
    }

    crate::settings! {
        struct Demo {
            size: f32 = 2.5, "size", tr("Size", "Размер"), Float { min: 0.0, max: 5.0 };
            count: u32 = 3, "count", tr("Count", "Число"), Int { min: 1, max: 9 };
            on: bool = true, "on", tr("On", "Вкл"), Bool;
            at: Vec3 = Vec3::ONE, "at", tr("At", "Где"), Point;
            mode: Mode = Mode::On, "mode", tr("Mode", "Режим"), Choice;
        }
    }

    #[test]
    fn the_table_and_the_struct_agree() {
        let keys: Vec<&str> = Demo::SPECS.iter().map(|s| s.key).collect();
        assert_eq!(keys, ["size", "count", "on", "at", "mode"]);
        assert!(matches!(Demo::SPECS[1].kind, Kind::Int { min: 1, max: 9 }));
        assert!(matches!(Demo::SPECS[4].kind, Kind::Choice(o) if o.len() == 2 && o[1].0 == "on"));
        let defaults: Vec<Value> = Demo::SPECS.iter().map(|s| s.default).collect();
        assert_eq!(defaults, Demo::default().to_values());
        let changed = Demo { size: 1.0, count: 7, on: false, at: Vec3::X, mode: Mode::Off };
        assert_eq!(Demo::from_values(&changed.to_values()), changed);
    }

    #[test]
    fn a_value_of_the_wrong_kind_reads_as_the_default() {
        let values =
            [Value::Bool(true), Value::Int(-1), Value::Float(1.0), Value::Choice(0), Value::Choice(9)];
        assert_eq!(Demo::from_values(&values), Demo::default());
        assert_eq!(Demo::from_values(&[]), Demo::default());
    }
}
