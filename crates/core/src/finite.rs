//! Whether every number a value serializes is finite: a serde serializer that writes nothing and
//! walks everything, so a report's check cannot skip a figure that is added later. (JSON cannot
//! tell: serde_json writes NaN and infinity as null, as it writes a missing value.)
//!
//! ```
//! # use printready_core::finite::first_non_finite;
//! assert_eq!(first_non_finite(&[1.0, 2.0]), None);
//! let (path, value) = first_non_finite(&vec![(1.0, [0.5, f64::NAN])]).unwrap();
//! assert_eq!(path, "[0][1][1]");
//! assert!(value.is_nan());
//! ```

use serde::ser::{self, Serialize};
use std::fmt;

/// The path (as `field.list[2].x`) and value of the first number in `value` that is not finite.
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<(String, f64)> {
    let mut walk = Walk { path: Vec::new(), found: None };
    // The walk only fails to stop early, once it has found one.
    let _ = value.serialize(&mut walk);
    walk.found
}

struct Walk {
    path: Vec<String>,
    found: Option<(String, f64)>,
}

#[derive(Debug)]
struct Found;

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number that is not finite")
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<M: fmt::Display>(_: M) -> Self {
        Found
    }
}

impl Walk {
    fn number(&mut self, x: f64) -> Result<(), Found> {
        if x.is_finite() {
            return Ok(());
        }
        let path = self.path.concat();
        self.found = Some((path.strip_prefix('.').unwrap_or(&path).to_owned(), x));
        Err(Found)
    }

    fn within<T: Serialize + ?Sized>(&mut self, step: String, value: &T) -> Result<(), Found> {
        self.path.push(step);
        let walked = value.serialize(&mut *self);
        self.path.pop();
        walked
    }
}

/// Serializer methods that carry no number.
macro_rules! nothing {
    ($($method:ident($($t:ty),*)),* $(,)?) => {
        $(fn $method(self, $(_: $t),*) -> Result<(), Found> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut Walk {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Items<'a>;
    type SerializeTuple = Items<'a>;
    type SerializeTupleStruct = Items<'a>;
    type SerializeTupleVariant = Items<'a>;
    type SerializeMap = Items<'a>;
    type SerializeStruct = &'a mut Walk;
    type SerializeStructVariant = &'a mut Walk;

    nothing!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_none(),
        serialize_unit(),
        serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str),
    );

    fn serialize_f32(self, x: f32) -> Result<(), Found> {
        self.number(f64::from(x))
    }

    fn serialize_f64(self, x: f64) -> Result<(), Found> {
        self.number(x)
    }

    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }

    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }

    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.within(format!(".{variant}"), value)
    }

    fn serialize_seq(self, _: Option<usize>) -> Result<Items<'a>, Found> {
        Ok(Items { walk: self, next: 0 })
    }

    fn serialize_tuple(self, _: usize) -> Result<Items<'a>, Found> {
        Ok(Items { walk: self, next: 0 })
    }

    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Items<'a>, Found> {
        Ok(Items { walk: self, next: 0 })
    }

    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Items<'a>, Found> {
        Ok(Items { walk: self, next: 0 })
    }

    fn serialize_map(self, _: Option<usize>) -> Result<Items<'a>, Found> {
        Ok(Items { walk: self, next: 0 })
    }

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<&'a mut Walk, Found> {
        Ok(self)
    }

    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<&'a mut Walk, Found> {
        Ok(self)
    }
}

/// The items of a list, a tuple or a map, numbered in the path (a map's keys are walked too).
struct Items<'a> {
    walk: &'a mut Walk,
    next: usize,
}

impl Items<'_> {
    fn item<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.next += 1;
        self.walk.within(format!("[{}]", self.next - 1), value)
    }
}

/// A list, a tuple, a tuple struct and a tuple variant are walked alike: item by item.
macro_rules! walked_item_by_item {
    ($($compound:ident::$method:ident),*) => {$(
        impl ser::$compound for Items<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
                self.item(value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}

walked_item_by_item!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Items<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        key.serialize(&mut *self.walk)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.item(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

/// A struct and a struct variant are walked field by field, each named in the path.
macro_rules! walked_field_by_field {
    ($($compound:ident),*) => {$(
        impl ser::$compound for &mut Walk {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, name: &'static str, value: &T) -> Result<(), Found> {
                self.within(format!(".{name}"), value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}

walked_field_by_field!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Inner {
        at_mm: [f64; 3],
        factor: Option<f64>,
    }

    #[derive(Serialize)]
    #[serde(tag = "kind")]
    enum Kind {
        Strut { radius_mm: f64 },
    }

    #[derive(Serialize)]
    struct Outer {
        name: String,
        inner: Vec<Inner>,
        kind: Kind,
    }

    #[test]
    fn the_path_names_the_figure_however_deep() {
        let good = Inner { at_mm: [0.0; 3], factor: Some(2.0) };
        let mut outer = Outer { name: "x".into(), inner: vec![good], kind: Kind::Strut { radius_mm: 1.0 } };
        assert_eq!(first_non_finite(&outer), None);
        outer.inner.push(Inner { at_mm: [0.0, f64::INFINITY, 0.0], factor: None });
        assert_eq!(first_non_finite(&outer), Some(("inner[1].at_mm[1]".to_owned(), f64::INFINITY)));
        outer.inner.pop();
        outer.inner[0].factor = Some(f64::NEG_INFINITY);
        assert_eq!(first_non_finite(&outer), Some(("inner[0].factor".to_owned(), f64::NEG_INFINITY)));
        outer.inner[0].factor = None;
        outer.kind = Kind::Strut { radius_mm: f64::NAN };
        assert_eq!(first_non_finite(&outer).map(|(path, _)| path), Some("kind.radius_mm".to_owned()));
    }
}
