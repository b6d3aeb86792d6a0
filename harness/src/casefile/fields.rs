//! The field names of a `Deserialize` struct, read from its derive (the
//! names it asks its deserializer for): the top-level tables a case file
//! may hold are those of its own struct and those of the core's `Config`,
//! with no list kept by hand.

use serde::de::{self, Deserialize, Deserializer, Visitor};

/// A deserializer that records the field names of the struct asked of it
/// and fails.
struct Probe<'a>(&'a mut &'static [&'static str]);

impl<'de> Deserializer<'de> for Probe<'_> {
    type Error = de::value::Error;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
        Err(de::Error::custom("not a struct"))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Self::Error> {
        *self.0 = fields;
        Err(de::Error::custom("probed"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map enum identifier ignored_any
    }
}

/// The serialized field names of struct `T` (skipped fields left out).
pub(crate) fn fields_of<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    let mut names: &'static [&'static str] = &[];
    let _ = T::deserialize(Probe(&mut names));
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_config_tables_are_its_groups() {
        assert_eq!(
            fields_of::<mps_core::Config>(),
            &[
                "kernel",
                "time",
                "physics",
                "surface",
                "pressure",
                "linear_solver",
                "collision",
                "shifting"
            ]
        );
    }
}
