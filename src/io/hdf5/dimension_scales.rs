//! HDF5 dimension scales for `/frames`, written with hdf5-metno's safe API: the attributes of
//! the HDF5 Dimension Scale specification (H5DS, "HDF5 Dimension Scale Specification and Design
//! Notes", The HDF Group 2005) that netCDF-4, h5netcdf, h5py's `Dataset.dims` and xarray read,
//! so that `xarray.open_dataset(file, group="frames", engine="h5netcdf")` names the dimensions
//! (`time` and `s` for a dynamics file).
//!
//! hdf5-metno 0.15 has no binding of the H5DS library (libhdf5_hl), so the attributes H5DS
//! itself would write are written here, with hdf5-metno's safe API except for one datatype:
//! H5DS takes `CLASS` only in a null-terminated fixed-length string, which hdf5-metno cannot
//! make (its fixed strings are null-padded); `solver_ffi::hdf5_string::null_terminated_ascii` makes it, in the
//! workspace's small crate for the HDF5 calls hdf5-metno lacks.
//!
//! - on a scale: `CLASS` = `"DIMENSION_SCALE"` (null-terminated ASCII, 16 bytes), `NAME` = its
//!   name (null-terminated ASCII), and `REFERENCE_LIST`, one compound `{dataset: object reference,
//!   dimension: int32}` per dimension the scale is attached to;
//! - on a dataset whose dimensions are labelled: `DIMENSION_LIST`, one variable-length array of
//!   object references per dimension (the scales attached to it; here always one).
//!
//! The references are HDF5's pre-1.12 object references (`H5T_STD_REF_OBJ`), the kind H5DS,
//! netCDF-4 and h5py use.
use std::path::Path;

use ::hdf5::types::{FixedAscii, VarLenArray};
use ::hdf5::{Group, H5Type, Location, ObjectReference1};

use super::Hdf5Context;
use super::OutputError;

/// One entry of a scale's `REFERENCE_LIST`: the dataset it is attached to and which of its
/// dimensions (the compound H5DS writes, member names included).
#[derive(H5Type, Clone, Copy)]
#[repr(C)]
struct AttachedDimension {
    dataset: ObjectReference1,
    dimension: i32,
}

/// The value of a scale's `CLASS` attribute.
const SCALE_CLASS: &str = "DIMENSION_SCALE";

fn fixed_ascii<const N: usize>(text: &str, path: &Path) -> Result<FixedAscii<N>, OutputError> {
    FixedAscii::<N>::from_ascii(text).map_err(|e| OutputError::Hdf5 {
        path: path.to_path_buf(),
        action: format!("encoding {text:?} as an ASCII string of at most {N} bytes"),
        source: ::hdf5::Error::from(e.to_string()),
    })
}

/// Writes `text` (at most 63 ASCII bytes) as the attribute `name` of `loc` in a null-terminated
/// fixed-length string of `text.len() + 1` bytes, as H5DS writes its `CLASS` and `NAME`
/// (`DIMENSION_SCALE` in 16 bytes); the file type comes from [`solver_ffi::hdf5_string`], the value from a
/// null-padded `FixedAscii` that HDF5 converts.
fn write_c_string(loc: &Location, name: &str, text: &str, path: &Path) -> Result<(), OutputError> {
    let at = || format!("writing attribute {name} of {}", loc.name());
    let value = fixed_ascii::<64>(text, path)?;
    let dtype = solver_ffi::hdf5_string::null_terminated_ascii(text.len() + 1).ctx(path, at)?;
    let attr = loc
        .new_attr_builder()
        .empty_as(&dtype)
        .create(name)
        .ctx(path, at)?;
    attr.write_scalar(&value).ctx(path, at)
}

fn reference(group: &Group, name: &str, path: &Path) -> Result<ObjectReference1, OutputError> {
    group
        .reference::<ObjectReference1>(name)
        .ctx(path, || format!("referencing {}/{name}", group.name()))
}

/// Writes a 1-D attribute `name` of `values` on `loc`.
fn write_list_attr<T: H5Type>(
    loc: &Location,
    name: &str,
    values: &[T],
    path: &Path,
) -> Result<(), OutputError> {
    let at = || format!("writing attribute {name} of {}", loc.name());
    let attr = loc
        .new_attr::<T>()
        .shape(values.len())
        .create(name)
        .ctx(path, at)?;
    attr.write_raw(values).ctx(path, at)
}

/// Makes the 1-D datasets `scales` of `group` dimension scales and attaches them: each entry
/// `(dataset, dims)` of `labelled` gets the scale `dims[i]` on its dimension i (every dimension
/// labelled, each with a name from `scales`). Written once, after every dataset exists.
pub(crate) fn label_dimensions(
    group: &Group,
    scales: &[&str],
    labelled: &[(&str, Vec<&str>)],
    path: &Path,
) -> Result<(), OutputError> {
    let mut attached: Vec<Vec<AttachedDimension>> = vec![Vec::new(); scales.len()];
    for (name, dims) in labelled {
        let ds = group
            .dataset(name)
            .ctx(path, || format!("opening {}/{name}", group.name()))?;
        let mut list = Vec::with_capacity(dims.len());
        for (dimension, dim) in dims.iter().enumerate() {
            let Some(k) = scales.iter().position(|s| s == dim) else {
                return Err(OutputError::BadName {
                    path: path.to_path_buf(),
                    what: "dimension scale (not among the scales of the group)",
                    name: (*dim).to_string(),
                });
            };
            list.push(VarLenArray::from_slice(&[reference(group, dim, path)?]));
            attached[k].push(AttachedDimension {
                dataset: reference(group, name, path)?,
                dimension: dimension as i32,
            });
        }
        write_list_attr(&ds, "DIMENSION_LIST", &list, path)?;
    }
    for (scale, attached) in scales.iter().zip(&attached) {
        let ds = group
            .dataset(scale)
            .ctx(path, || format!("opening {}/{scale}", group.name()))?;
        write_c_string(&ds, "CLASS", SCALE_CLASS, path)?;
        write_c_string(&ds, "NAME", scale, path)?;
        if !attached.is_empty() {
            write_list_attr(&ds, "REFERENCE_LIST", attached, path)?;
        }
    }
    Ok(())
}
