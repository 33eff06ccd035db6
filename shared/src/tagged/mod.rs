//! Tagged enums on the wire without serde's buffering.
//!
//! serde's derived `Deserialize` for an internally tagged (`#[serde(tag = "…")]`) or adjacently tagged enum
//! does not know the variant until it has seen the tag, so it first copies the whole object into its private
//! `Content` tree, and every such enum brings that machinery, once per decoder, into the browser's WASM (a fifth
//! of the main module's code). [`tagged_enum!`](crate::tagged_enum) writes the same enum with serde's derived
//! `Serialize` (the JSON is unchanged) and a `Deserialize` that reads the object once as a
//! [`serde_json::Value`], takes the tag out and reads the rest as the variant's fields: the tag may stand
//! anywhere in the object, unknown fields are ignored, and the errors are serde's own words (`missing field
//! `code``, `unknown variant `x`, expected one of …`). A struct variant's fields are taken out of the object one
//! by one ([`field`]), not through a struct derived per variant: the browser's code then holds one reader per
//! field *type* rather than serde's visitors per variant. For the same reason the externally tagged enums the
//! browser reads (serde's default form, which needs no buffering) are written with the macro too.

pub use serde_json::{Error, Map, Value};

use serde::de::{Error as _, Unexpected};

/// `deserializer`'s value read once as a [`Value`], then by `decode`: every hand-written `Deserialize` here goes
/// through this, so that `decode` (a plain function, not generic) is compiled once, whichever decoder reads.
pub fn through_value<'de, D, T>(deserializer: D, decode: fn(Value) -> Result<T, Error>) -> Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
{
    let value = <Value as serde::Deserialize>::deserialize(deserializer)?;
    decode(value).map_err(D::Error::custom)
}

/// The tag's value and the object without it, or why `value` is not a tagged object (`expecting` names the
/// enum, as serde's derive does: "internally tagged enum Said").
pub fn split_tag(
    value: Value,
    tag: &'static str,
    expecting: &'static str,
) -> Result<(Value, Map<String, Value>), Error> {
    split_object(value, tag, expecting)
}

/// A struct variant's field, taken out of its object. Read by hand rather than through a derived struct per
/// variant: this function is compiled once per field *type*, where serde's derive compiles a visitor, its field
/// names' visitor and an array form per *variant* (112 KB of the browser's code before wasm-opt). A missing
/// field reads as `null` when its type allows it (an `Option` is `None`, as with serde's derive), else it is
/// serde's "missing field `name`".
pub fn field<T: serde::de::DeserializeOwned>(object: &mut Map<String, Value>, name: &'static str) -> Result<T, Error> {
    match object.remove(name) {
        Some(value) => T::deserialize(value),
        None => T::deserialize(Value::Null).map_err(|_| Error::missing_field(name)),
    }
}

fn split_object(
    value: Value,
    tag: &'static str,
    expecting: &'static str,
) -> Result<(Value, Map<String, Value>), Error> {
    let Value::Object(mut object) = value else {
        return Err(Error::invalid_type(unexpected(&value), &expecting));
    };
    let tag_value = object.remove(tag).ok_or_else(|| Error::missing_field(tag))?;
    if !tag_value.is_string() {
        return Err(Error::invalid_type(unexpected(&tag_value), &"variant identifier"));
    }
    Ok((tag_value, object))
}

/// An adjacently tagged object's tag and its content (`None`: no content key, or `null`, as for a unit
/// variant).
pub fn split_adjacent(
    value: Value,
    tag: &'static str,
    content: &'static str,
    expecting: &'static str,
) -> Result<(Value, Option<Value>), Error> {
    let (tag_value, mut rest) = split_object(value, tag, expecting)?;
    Ok((tag_value, rest.remove(content).filter(|content| !content.is_null())))
}

/// An externally tagged value's variant name and what it holds: `"Name"` (a unit variant, `None`) or an object
/// of exactly one key, `{"Name": …}`, as serde writes them.
pub fn split_external(value: Value, expecting: &'static str) -> Result<(Value, Option<Value>), Error> {
    match value {
        Value::String(_) => Ok((value, None)),
        Value::Object(object) if object.len() == 1 => {
            let (name, inner) = object.into_iter().next().expect("one entry");
            Ok((Value::String(name), Some(inner)))
        }
        Value::Object(_) => Err(Error::invalid_value(Unexpected::Map, &"map with a single key")),
        other => Err(Error::invalid_type(unexpected(&other), &expecting)),
    }
}

/// The fields of an externally tagged struct variant.
pub fn struct_variant(inner: Option<Value>) -> Result<Map<String, Value>, Error> {
    match inner {
        Some(Value::Object(fields)) => Ok(fields),
        Some(other) => Err(Error::invalid_type(unexpected(&other), &"struct variant")),
        None => Err(Error::invalid_type(Unexpected::UnitVariant, &"struct variant")),
    }
}

/// The value of an externally tagged newtype variant.
pub fn newtype_variant(inner: Option<Value>) -> Result<Value, Error> {
    inner.ok_or_else(|| Error::invalid_type(Unexpected::UnitVariant, &"newtype variant"))
}

/// The content of an adjacently tagged variant that has one.
pub fn required(content: Option<Value>, name: &'static str) -> Result<Value, Error> {
    content.ok_or_else(|| Error::missing_field(name))
}

/// A value as serde names it in "invalid type: …" errors.
fn unexpected(value: &Value) -> Unexpected<'_> {
    match value {
        Value::Null => Unexpected::Unit,
        Value::Bool(b) => Unexpected::Bool(*b),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => Unexpected::Unsigned(u),
            (None, Some(i)) => Unexpected::Signed(i),
            (None, None) => Unexpected::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        Value::String(s) => Unexpected::Str(s),
        Value::Array(_) => Unexpected::Seq,
        Value::Object(_) => Unexpected::Map,
    }
}

/// An enum tagged as serde tags it, whose `Deserialize` needs no buffering (see the module's comment).
///
/// The first attribute is serde's, in one of three forms: `#[serde(tag = "code", rename_all = "snake_case")]`
/// (internally tagged: unit, struct and newtype variants, the newtype's fields beside the tag),
/// `#[serde(tag = "kind", content = "text", rename_all = "snake_case")]` (adjacently tagged: unit and newtype
/// variants) or `#[serde(rename_all = "PascalCase")]` alone (externally tagged, serde's default: `"Name"` or
/// `{"Name": …}`; unit, struct and newtype variants, the newtype's field may carry attributes such as
/// thiserror's `#[from]`). The enum derives `Serialize` itself; every other attribute, the variants' included, stays as
/// written. A variant's own `#[serde(…)]` attributes are not read by the `Deserialize` (none is used), nor are a
/// field's: a field is read by its Rust name, a missing `Option` as `None` (so `#[serde(default)]` on an `Option`
/// changes nothing), and a field cannot be `flatten`ed (that would bring the buffering back: make the variant a
/// newtype instead).
#[macro_export]
macro_rules! tagged_enum {
    (
        #[serde(tag = $tag:literal, rename_all = $rename:literal)]
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $(
                $(#[$vmeta:meta])*
                $variant:ident
                $( { $( $(#[$fmeta:meta])* $field:ident : $fty:ty ),* $(,)? } )?
                $( ( $nty:ty ) )?
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(serde::Serialize)]
        #[serde(tag = $tag, rename_all = $rename)]
        $vis enum $name {
            $(
                $(#[$vmeta])*
                $variant
                $( { $( $(#[$fmeta])* $field : $fty ),* } )?
                $( ( $nty ) )?
            ),*
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                fn decode(value: $crate::tagged::Value) -> Result<$name, $crate::tagged::Error> {
                    #[derive(serde::Deserialize)]
                    #[serde(rename_all = $rename)]
                    enum Tag { $( $variant ),* }
                    let (tag, rest) = $crate::tagged::split_tag(
                        value,
                        $tag,
                        concat!("internally tagged enum ", stringify!($name)),
                    )?;
                    match <Tag as serde::Deserialize>::deserialize(tag)? {
                        $(
                            Tag::$variant => $crate::tagged_enum!(
                                @variant $name $variant rest
                                $( { $( $(#[$fmeta])* $field : $fty ),* } )?
                                $( ( $nty ) )?
                            ),
                        )*
                    }
                }
                $crate::tagged::through_value(deserializer, decode)
            }
        }

        $crate::tagged_enum!(@count $name $( $variant )*);
    };

    (
        #[serde(tag = $tag:literal, content = $content:literal, rename_all = $rename:literal)]
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $(
                $(#[$vmeta:meta])*
                $variant:ident $( ( $nty:ty ) )?
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(serde::Serialize)]
        #[serde(tag = $tag, content = $content, rename_all = $rename)]
        $vis enum $name {
            $(
                $(#[$vmeta])*
                $variant $( ( $nty ) )?
            ),*
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                fn decode(value: $crate::tagged::Value) -> Result<$name, $crate::tagged::Error> {
                    #[derive(serde::Deserialize)]
                    #[serde(rename_all = $rename)]
                    enum Tag { $( $variant ),* }
                    let (tag, content) = $crate::tagged::split_adjacent(
                        value,
                        $tag,
                        $content,
                        concat!("adjacently tagged enum ", stringify!($name)),
                    )?;
                    match <Tag as serde::Deserialize>::deserialize(tag)? {
                        $(
                            Tag::$variant => $crate::tagged_enum!(
                                @adjacent $name $variant content $content $( ( $nty ) )?
                            ),
                        )*
                    }
                }
                $crate::tagged::through_value(deserializer, decode)
            }
        }

        $crate::tagged_enum!(@count $name $( $variant )*);
    };

    (
        #[serde(rename_all = $rename:literal)]
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $(
                $(#[$vmeta:meta])*
                $variant:ident
                $( { $( $(#[$fmeta:meta])* $field:ident : $fty:ty ),* $(,)? } )?
                $( ( $(#[$nmeta:meta])* $nty:ty ) )?
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(serde::Serialize)]
        #[serde(rename_all = $rename)]
        $vis enum $name {
            $(
                $(#[$vmeta])*
                $variant
                $( { $( $(#[$fmeta])* $field : $fty ),* } )?
                $( ( $(#[$nmeta])* $nty ) )?
            ),*
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                fn decode(value: $crate::tagged::Value) -> Result<$name, $crate::tagged::Error> {
                    #[derive(serde::Deserialize)]
                    #[serde(rename_all = $rename)]
                    enum Tag { $( $variant ),* }
                    let (tag, inner) = $crate::tagged::split_external(value, concat!("enum ", stringify!($name)))?;
                    match <Tag as serde::Deserialize>::deserialize(tag)? {
                        $(
                            Tag::$variant => $crate::tagged_enum!(
                                @external $name $variant inner
                                $( { $( $(#[$fmeta])* $field : $fty ),* } )?
                                $( ( $nty ) )?
                            ),
                        )*
                    }
                }
                $crate::tagged::through_value(deserializer, decode)
            }
        }

        $crate::tagged_enum!(@count $name $( $variant )*);
    };

    // A struct variant of any form, from the object of its fields: each taken out by its name.
    (@fields $name:ident $variant:ident $object:ident { $( $field:ident : $fty:ty ),* }) => {{
        #[allow(unused_mut)]
        let mut object = $object;
        Ok($name::$variant { $( $field: $crate::tagged::field::<$fty>(&mut object, stringify!($field))? ),* })
    }};
    // How many variants the enum has (a test checks its samples cover them all).
    (@count $name:ident $( $variant:ident )*) => {
        impl $name {
            #[cfg(test)]
            pub(crate) const VARIANT_COUNT: usize = [$( stringify!($variant) ),*].len();
        }
    };

    // A unit variant: whatever else the object holds is ignored, as serde's derive does.
    (@variant $name:ident $variant:ident $rest:ident) => {{
        let _ = $rest;
        Ok($name::$variant)
    }};
    // A struct variant: each field taken out of the object by its name.
    (@variant $name:ident $variant:ident $rest:ident
        { $( $(#[$fmeta:meta])* $field:ident : $fty:ty ),* }
    ) => {
        $crate::tagged_enum!(@fields $name $variant $rest { $( $field : $fty ),* })
    };
    // A newtype variant: the inner value is the rest of the object.
    (@variant $name:ident $variant:ident $rest:ident ( $nty:ty )) => {
        Ok($name::$variant(<$nty as serde::Deserialize>::deserialize($crate::tagged::Value::Object($rest))?))
    };

    (@external $name:ident $variant:ident $inner:ident) => {{
        let _ = $inner;
        Ok($name::$variant)
    }};
    (@external $name:ident $variant:ident $inner:ident
        { $( $(#[$fmeta:meta])* $field:ident : $fty:ty ),* }
    ) => {{
        let fields = $crate::tagged::struct_variant($inner)?;
        $crate::tagged_enum!(@fields $name $variant fields { $( $field : $fty ),* })
    }};
    (@external $name:ident $variant:ident $inner:ident ( $nty:ty )) => {
        Ok($name::$variant(<$nty as serde::Deserialize>::deserialize(
            $crate::tagged::newtype_variant($inner)?,
        )?))
    };

    (@adjacent $name:ident $variant:ident $content:ident $key:literal) => {{
        let _ = $content;
        Ok($name::$variant)
    }};
    (@adjacent $name:ident $variant:ident $content:ident $key:literal ( $nty:ty )) => {
        Ok($name::$variant(<$nty as serde::Deserialize>::deserialize(
            $crate::tagged::required($content, $key)?,
        )?))
    };
}

/// `sample` as serde's derived `Serialize` writes it (what the server sends), once checked to read back equal
/// from that value (as the browser reads it: `JSON.parse`, then the value).
fn written_and_read_back<T>(sample: &T) -> Result<Value, String>
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let value = serde_json::to_value(sample).map_err(|e| format!("{sample:?} is not written: {e}"))?;
    match T::deserialize(value.clone()) {
        Ok(read) if read == *sample => Ok(value),
        Ok(read) => Err(format!("{value} reads as {read:?}, not {sample:?}")),
        Err(e) => Err(format!("{value} does not read: {e}")),
    }
}

/// Checks that every sample, written by serde's derived `Serialize` (what the server sends), reads back equal
/// through its `Deserialize` from the JSON value (as the browser reads it: `JSON.parse` then the value), and
/// reads from the JSON text (as the server reads it) the same with the tag moved to the object's end; gives the
/// tags seen (so that a test can check every variant has a sample), or the first sample that does not come back
/// and how. (From text, serde_json may round a float's last digit, with serde's derive as well.)
pub fn round_trip_tags<T>(samples: &[T], tag: &str) -> Result<std::collections::BTreeSet<String>, String>
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let mut tags = std::collections::BTreeSet::new();
    for sample in samples {
        let value = written_and_read_back(sample)?;
        let text = value.to_string();
        let Value::Object(mut object) = value else {
            return Err(format!("{sample:?} is not written as an object: {text}"));
        };
        let Some(tag_value) = object.remove(tag) else {
            return Err(format!("{sample:?} is written without its tag `{tag}`: {text}"));
        };
        tags.insert(tag_value.as_str().unwrap_or_default().to_string());
        let mut moved = Value::Object(object).to_string();
        moved.pop();
        let comma = if moved.len() > 1 { "," } else { "" };
        let moved = format!("{moved}{comma}\"{tag}\":{tag_value}}}");
        match (serde_json::from_str::<T>(&text), serde_json::from_str::<T>(&moved)) {
            (Ok(first), Ok(last)) if first == last => {}
            (Ok(first), Ok(last)) => return Err(format!("{text} reads as {first:?}, {moved} as {last:?}")),
            (Err(e), _) => return Err(format!("{text} does not read: {e}")),
            (_, Err(e)) => return Err(format!("{moved} does not read: {e}")),
        }
    }
    Ok(tags)
}

/// Checks that every sample of an externally tagged enum, written by serde's derived `Serialize`, reads back
/// equal from the JSON value and from its text; gives the variant names seen, or the first sample that does not
/// come back and how.
pub fn round_trip_names<T>(samples: &[T]) -> Result<std::collections::BTreeSet<String>, String>
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let mut names = std::collections::BTreeSet::new();
    for sample in samples {
        let value = written_and_read_back(sample)?;
        let text = value.to_string();
        match serde_json::from_str::<T>(&text) {
            Ok(read) if read == *sample => {}
            Ok(read) => return Err(format!("{text} reads as {read:?}, not {sample:?}")),
            Err(e) => return Err(format!("{text} does not read: {e}")),
        }
        let name = match value {
            Value::String(name) => name,
            Value::Object(object) if object.len() == 1 => object.keys().next().cloned().unwrap_or_default(),
            _ => return Err(format!("{sample:?} is not written externally tagged: {text}")),
        };
        names.insert(name);
    }
    Ok(names)
}

#[cfg(test)]
mod tests;
