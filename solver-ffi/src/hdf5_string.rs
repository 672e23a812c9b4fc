//! The HDF5 calls magsheet needs that hdf5-metno's safe API lacks, behind a safe API. Every
//! unsafe block carries a `// SAFETY:` comment, and every call into the C library holds
//! hdf5-metno's global HDF5 lock ([`hdf5::sync::sync`]), as hdf5-metno's own calls do.
//!
//! - [`null_terminated_ascii`]: a fixed-length ASCII string datatype padded `H5T_STR_NULLTERM`.
//!   hdf5-metno's fixed-length strings are `H5T_STR_NULLPAD`; the HDF5 Dimension Scale library
//!   (H5DS, which netCDF-4 and h5py's `Dataset.dims` use) takes a dataset for a dimension scale
//!   only when its `CLASS` attribute is `"DIMENSION_SCALE"` in a null-terminated string of 16
//!   bytes (`H5DSis_scale`).
//!
//! ```
//! let t = solver_ffi::hdf5_string::null_terminated_ascii(16)?;
//! assert_eq!(t.size(), 16);
//! # Ok::<(), hdf5::Error>(())
//! ```

use hdf5::Datatype;
use hdf5_sys::h5t::{
    H5T_cset_t, H5T_str_t, H5Tcopy, H5Tset_cset, H5Tset_size, H5Tset_strpad, H5T_C_S1,
};

/// A fixed-length string datatype of `size` bytes (at least 1), ASCII, null-terminated
/// (`H5T_STR_NULLTERM`): the file type of an attribute that H5DS reads, written with
/// hdf5-metno from a `FixedAscii` value (HDF5 converts the padding).
pub fn null_terminated_ascii(size: usize) -> hdf5::Result<Datatype> {
    if size == 0 {
        return Err("a fixed-length string needs at least one byte".into());
    }
    hdf5::sync::sync(|| {
        // SAFETY: H5T_C_S1 is a predefined type of the library, initialised by `sync` (which
        // opens the library first); H5Tcopy returns a new type id or a negative number.
        let id = unsafe { H5Tcopy(*H5T_C_S1) };
        if id < 0 {
            return Err("H5Tcopy(H5T_C_S1) failed".into());
        }
        // SAFETY: `id` is a datatype id just created by H5Tcopy with a reference count of one,
        // owned by nothing else: the handle takes it over and closes it when dropped.
        let dtype: Datatype = unsafe { hdf5::from_id(id) }?;
        // SAFETY: `id` is the valid, transient (not committed, not locked) string type held by
        // `dtype`; each setter only changes that type and returns a negative number on error.
        let status = unsafe {
            [
                H5Tset_size(id, size),
                H5Tset_strpad(id, H5T_str_t::H5T_STR_NULLTERM),
                H5Tset_cset(id, H5T_cset_t::H5T_CSET_ASCII),
            ]
        };
        if status.iter().any(|s| *s < 0) {
            return Err(
                format!("setting a {size}-byte null-terminated ASCII string type failed").into(),
            );
        }
        Ok(dtype)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_type_is_a_fixed_ascii_string_of_the_size_asked() {
        let t = null_terminated_ascii(16).unwrap();
        assert_eq!(t.size(), 16);
        assert_eq!(
            t.to_descriptor().unwrap(),
            hdf5::types::TypeDescriptor::FixedAscii(16)
        );
        assert!(null_terminated_ascii(0).is_err());
    }
}
