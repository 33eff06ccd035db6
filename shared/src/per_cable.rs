//! `PerCable<T>`: one value per cable (3 to 8), stored inline so that hot paths never allocate.

use std::fmt;
use std::ops::{Deref, DerefMut};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::GeometryError;
use crate::point::MAX_COILS;

/// One value per cable, A first. Serialises as a plain list, e.g. `[2.345, 2.345, 2.345, 2.345]`.
///
/// Dereferences to a slice of its `len()` values.
#[derive(Clone, Copy)]
pub struct PerCable<T> {
    len: u8,
    values: [T; MAX_COILS],
}

impl<T: Copy + Default> PerCable<T> {
    /// `n` copies of `T::default()`; `n` is capped at [`MAX_COILS`].
    pub fn filled(n: usize) -> Self {
        Self {
            len: n.min(MAX_COILS) as u8,
            values: [T::default(); MAX_COILS],
        }
    }

    /// Copies a slice; refuses more than [`MAX_COILS`] values.
    pub fn from_slice(values: &[T]) -> Result<Self, GeometryError> {
        if values.len() > MAX_COILS {
            return Err(GeometryError::WrongCount {
                what: "values (at most one per cable)".into(),
                expected: MAX_COILS,
                got: values.len(),
            });
        }
        let mut out = Self::filled(values.len());
        out.values[..values.len()].copy_from_slice(values);
        Ok(out)
    }

    /// `f(0), f(1), …, f(n−1)`; `n` is capped at [`MAX_COILS`].
    pub fn from_fn(n: usize, mut f: impl FnMut(usize) -> T) -> Self {
        let mut out = Self::filled(n);
        for (i, v) in out.iter_mut().enumerate() {
            *v = f(i);
        }
        out
    }

    /// Like [`PerCable::from_fn`] but stops at the first error.
    pub fn try_from_fn<E>(n: usize, mut f: impl FnMut(usize) -> Result<T, E>) -> Result<Self, E> {
        let mut out = Self::filled(n);
        for (i, v) in out.iter_mut().enumerate() {
            *v = f(i)?;
        }
        Ok(out)
    }
}

impl<T> PerCable<T> {
    /// The values as a slice.
    pub fn as_slice(&self) -> &[T] {
        &self.values[..self.len as usize]
    }
}

impl<T> Deref for PerCable<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        &self.values[..self.len as usize]
    }
}

impl<T> DerefMut for PerCable<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        &mut self.values[..self.len as usize]
    }
}

impl<T: PartialEq> PartialEq for PerCable<T> {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl<T: fmt::Debug> fmt::Debug for PerCable<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

impl<T: Serialize> Serialize for PerCable<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.as_slice())
    }
}

impl<'de, T: Deserialize<'de> + Copy + Default> Deserialize<'de> for PerCable<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<T>::deserialize(d)?;
        Self::from_slice(&v).map_err(serde::de::Error::custom)
    }
}
