//! Boilerplate shared by every message file.

/// An enumeration whose unknown raw values are kept as `Unknown(raw)`, after smoltcp's
/// `enum_with_unknown!`.
macro_rules! enum_with_unknown {
    (
        $(#[$attr:meta])*
        pub enum $name:ident($ty:ty) {
            $( $(#[$vattr:meta])* $variant:ident = $value:expr ),+ $(,)?
        }
    ) => {
        $(#[$attr])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        pub enum $name {
            $( $(#[$vattr])* $variant, )+
            /// A raw value this codec does not know.
            Unknown($ty),
        }

        impl From<$ty> for $name {
            fn from(raw: $ty) -> Self {
                match raw {
                    $( $value => $name::$variant, )+
                    other => $name::Unknown(other),
                }
            }
        }

        impl From<$name> for $ty {
            fn from(v: $name) -> Self {
                match v {
                    $( $name::$variant => $value, )+
                    $name::Unknown(other) => other,
                }
            }
        }
    };
}

/// The `Packet` view of a message: construction, length check and the raw accessors.
macro_rules! packet_view {
    ($spec:path) => {
        /// A checked view over the payload bytes of this message.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct Packet<T: AsRef<[u8]>> {
            buffer: T,
        }

        impl<T: AsRef<[u8]>> Packet<T> {
            /// A view without a length check. Getters on a short buffer read missing bits as
            /// zero rather than panicking.
            pub const fn new_unchecked(buffer: T) -> Self {
                Self { buffer }
            }

            /// A view, after checking the buffer holds at least the message's DLC.
            pub fn new_checked(buffer: T) -> Result<Self, $crate::wire::WireError> {
                let p = Self::new_unchecked(buffer);
                p.check_len()?;
                Ok(p)
            }

            /// Checks the buffer holds at least the message's DLC.
            pub fn check_len(&self) -> Result<(), $crate::wire::WireError> {
                let got = self.buffer.as_ref().len();
                if got < usize::from($spec.dlc) {
                    Err($crate::wire::WireError::Truncated {
                        needed: $spec.dlc,
                        got: got.min(255) as u8,
                    })
                } else {
                    Ok(())
                }
            }

            /// The underlying buffer.
            pub fn into_inner(self) -> T {
                self.buffer
            }

            /// A raw signal value by table entry.
            #[inline]
            fn raw(&self, sig: &$crate::wire::Signal) -> u64 {
                sig.get(self.buffer.as_ref())
            }
        }

        impl<T: AsRef<[u8]> + AsMut<[u8]>> Packet<T> {
            /// Writes a raw signal value by table entry.
            #[inline]
            fn set_raw(&mut self, sig: &$crate::wire::Signal, raw: u64) {
                sig.set(self.buffer.as_mut(), raw)
            }
        }
    };
}

/// Typed raw getters and setters, each bound to one signal of the table.
macro_rules! raw_fields {
    ($( $(#[$attr:meta])* $get:ident / $set:ident : $ty:ty = $sig:path ;)+) => {
        impl<T: AsRef<[u8]>> Packet<T> {
            $(
                $(#[$attr])*
                #[inline]
                pub fn $get(&self) -> $ty {
                    // The signal's width fits `$ty`; the table test checks every length.
                    self.raw(&$sig) as $ty
                }
            )+
        }
        impl<T: AsRef<[u8]> + AsMut<[u8]>> Packet<T> {
            $(
                $(#[$attr])*
                #[inline]
                pub fn $set(&mut self, raw: $ty) {
                    self.set_raw(&$sig, u64::from(raw))
                }
            )+
        }
    };
}
