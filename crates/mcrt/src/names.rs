//! The names of enum variants, one table per enum: `name_table!` lists `(variant, name)`
//! pairs once, and parsing, printing, the lists of allowed values in messages and help
//! texts, and serde (`serde_by_name!`) all read that table. It depends on nothing else in the
//! crate, so any layer may use it.

/// An enum whose variants have names.
pub trait Named: Copy + PartialEq + Sized + 'static {
    /// Every variant with its name, in the order lists show them.
    const TABLE: &'static [(Self, &'static str)];

    /// The name of `self`.
    fn name(self) -> &'static str {
        Self::TABLE.iter().find(|(v, _)| *v == self).map_or("?", |(_, n)| n)
    }

    /// The variant named `s` (exactly, case included).
    fn from_name(s: &str) -> Option<Self> {
        Self::TABLE.iter().find(|(_, n)| *n == s).map(|(v, _)| *v)
    }

    /// Every variant, in table order.
    fn all() -> impl Iterator<Item = Self> {
        Self::TABLE.iter().map(|(v, _)| *v)
    }

    /// Every name, in table order.
    fn names() -> Vec<&'static str> {
        Self::TABLE.iter().map(|(_, n)| *n).collect()
    }

    /// The names as a list for messages: `a, b, c`.
    fn allowed() -> String {
        Self::names().join(", ")
    }
}

/// `name_table!(Type { Variant => "name", … })`: implements [`Named`] for `Type` and gives
/// it `Type::NAMES`, the names in table order, from the one list.
macro_rules! name_table {
    ($ty:ident { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $crate::names::Named for $ty {
            const TABLE: &'static [($ty, &'static str)] = &[$(($ty::$variant, $name)),+];
        }
        impl $ty {
            /// Every name of the type's variants, in the order of its name table.
            pub const NAMES: &'static [&'static str] = &[$($name),+];
        }
    };
}
pub(crate) use name_table;

/// `serde_by_name!(Type)`: serialises a [`Named`] type as its name and deserialises it from
/// one, naming the allowed values when a name is unknown.
macro_rules! serde_by_name {
    ($ty:ident) => {
        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str($crate::names::Named::name(*self))
            }
        }
        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let s = <std::borrow::Cow<'de, str> as serde::Deserialize>::deserialize(d)?;
                <$ty as $crate::names::Named>::from_name(&s).ok_or_else(|| {
                    serde::de::Error::custom(format!(
                        "unknown name `{}`; allowed: {}",
                        s.escape_debug(),
                        <$ty as $crate::names::Named>::allowed()
                    ))
                })
            }
        }
    };
}
pub(crate) use serde_by_name;

#[cfg(test)]
mod tests {
    use super::Named;

    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Fruit {
        Apple,
        Pear,
    }
    name_table!(Fruit { Apple => "apple", Pear => "pear" });
    serde_by_name!(Fruit);

    #[test]
    fn names_round_trip_through_the_table_and_serde() {
        for v in Fruit::all() {
            assert_eq!(Fruit::from_name(v.name()), Some(v));
            let text = toml::Value::try_from(v).unwrap();
            assert_eq!(text.as_str(), Some(v.name()));
            assert_eq!(text.try_into::<Fruit>().unwrap(), v);
        }
        assert_eq!(Fruit::NAMES, Fruit::names());
        assert_eq!(Fruit::allowed(), "apple, pear");
        assert_eq!(Fruit::from_name("Apple"), None);
        let e = toml::Value::String("fig".into()).try_into::<Fruit>().unwrap_err().to_string();
        assert!(e.contains("unknown name `fig`; allowed: apple, pear"), "{e}");
    }
}
