//! XDMF 3 sidecar `"<final>.xdmf"` describing the frames of a result file for ParaView and
//! meshio's `xdmf.TimeSeriesReader`.
//!
//! One temporal collection, one uniform grid per frame: a `Polyline` topology (the centreline's
//! node pairs, `/mesh/segments`), an `XYZ` geometry (`/xdmf/points_NNNNNN`, y = 0, m) and the
//! node attributes `position` (the same points, so meshio, which reads the geometry of the first
//! grid only, sees every frame's shape) and `theta` (`/xdmf/theta_NNNNNN`, rad). Every data item
//! is a whole HDF5 dataset referenced by `file:/path` relative to the sidecar, which is what
//! meshio supports (no hyperslabs). The grid's `Time` is the frame's time (dynamics), field angle
//! in rad (statics) or index (sweeps).
use std::fmt::Write as _;
use std::path::Path;

use super::hdf5::{OutputError, RunKind};

/// Name of frame `k`'s point dataset in `/xdmf`.
pub fn points_name(k: usize) -> String {
    format!("points_{k:06}")
}

/// Name of frame `k`'s tangent-angle dataset in `/xdmf`.
pub fn theta_name(k: usize) -> String {
    format!("theta_{k:06}")
}

/// The sidecar's XML for `h5_name` (file name relative to the sidecar) with `nodes` nodes and one
/// frame per entry of `axis` (time, field angle or index by `kind`).
pub fn sidecar_xml(h5_name: &str, nodes: usize, axis: &[f64], kind: RunKind) -> String {
    let file = escape(h5_name);
    let segments = nodes.saturating_sub(1);
    let mut xml = String::new();
    xml.push_str("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n");
    xml.push_str("<Xdmf Version=\"3.0\">\n  <Domain>\n");
    // Information sits in the Domain: meshio counts every child of the collection as a step.
    let _ = writeln!(
        xml,
        "    <Information Name=\"run_kind\" Value=\"{}\"/>\n    \
         <Information Name=\"time_is\" Value=\"{}\"/>\n    \
         <Grid Name=\"centreline\" GridType=\"Collection\" CollectionType=\"Temporal\">",
        kind.as_str(),
        kind.frame_axis()
    );
    for (k, t) in axis.iter().enumerate() {
        let _ = write!(
            xml,
            "      <Grid Name=\"frame_{k:06}\" GridType=\"Uniform\">\n        \
             <Time Value=\"{t:e}\"/>\n        \
             <Topology TopologyType=\"Polyline\" NumberOfElements=\"{segments}\" NodesPerElement=\"2\">\n          \
             <DataItem Dimensions=\"{segments} 2\" DataType=\"Int\" Precision=\"8\" Format=\"HDF\">{file}:/mesh/segments</DataItem>\n        \
             </Topology>\n        \
             <Geometry GeometryType=\"XYZ\">\n          \
             <DataItem Dimensions=\"{nodes} 3\" DataType=\"Float\" Precision=\"8\" Format=\"HDF\">{file}:/xdmf/{p}</DataItem>\n        \
             </Geometry>\n        \
             <Attribute Name=\"position\" AttributeType=\"Vector\" Center=\"Node\">\n          \
             <DataItem Dimensions=\"{nodes} 3\" DataType=\"Float\" Precision=\"8\" Format=\"HDF\">{file}:/xdmf/{p}</DataItem>\n        \
             </Attribute>\n        \
             <Attribute Name=\"theta\" AttributeType=\"Scalar\" Center=\"Node\">\n          \
             <DataItem Dimensions=\"{nodes}\" DataType=\"Float\" Precision=\"8\" Format=\"HDF\">{file}:/xdmf/{th}</DataItem>\n        \
             </Attribute>\n      \
             </Grid>\n",
            p = points_name(k),
            th = theta_name(k),
        );
    }
    xml.push_str("    </Grid>\n  </Domain>\n</Xdmf>\n");
    xml
}

/// Writes the sidecar to `path` (see [`sidecar_xml`]).
pub fn write_sidecar(
    path: &Path,
    h5_name: &str,
    nodes: usize,
    axis: &[f64],
    kind: RunKind,
) -> Result<(), OutputError> {
    std::fs::write(path, sidecar_xml(h5_name, nodes, axis, kind)).map_err(|source| {
        OutputError::Fs {
            path: path.to_path_buf(),
            action: "writing the XDMF sidecar".into(),
            source,
        }
    })
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_grid_per_frame_with_escaped_file_name() {
        let xml = sidecar_xml("a&b.h5", 5, &[0.0, 0.5, 1.0], RunKind::Dynamics);
        assert_eq!(xml.matches("GridType=\"Uniform\"").count(), 3);
        assert!(xml.contains("a&amp;b.h5:/xdmf/points_000002"));
        assert!(xml.contains("NumberOfElements=\"4\""));
        assert!(xml.contains("<Time Value=\"5e-1\"/>"));
        assert!(!xml.contains("a&b"));
    }
}
