//! `with_*` builder setters for the `#[non_exhaustive]` parameter structs, written once.

/// Implements `pub fn with_<field>(mut self, value) -> Self` for each listed field of a
/// parameter struct, documented as "Sets [`Struct::field`].".
macro_rules! with_setters {
    ($ty:ident { $($setter:ident => $field:ident: $field_ty:ty),* $(,)? }) => {
        impl $ty {
            $(
                #[doc = concat!("Sets [`", stringify!($ty), "::", stringify!($field), "`].")]
                #[must_use]
                pub fn $setter(mut self, $field: $field_ty) -> Self {
                    self.$field = $field;
                    self
                }
            )*
        }
    };
}

pub(crate) use with_setters;
