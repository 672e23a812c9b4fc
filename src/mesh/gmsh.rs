//! Gmsh MSH file format version 2.2, ASCII (the format `meshio` reads as "gmsh22").
//!
//! Written: `$MeshFormat 2.2 0 8`, `$Nodes` (1-based ids), `$Elements` with element type 3
//! (4-node quadrangle) or 2 (3-node triangle), two tags (physical group 1, elementary entity 1).
//! Read: the same, plus any node ids (mapped to 0-based order) and any tag count; element types
//! other than 2 and 3 (points, lines) are skipped, since only surface cells matter here.
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::{Cell, SurfaceMesh};

/// Why a mesh file could not be read or written.
#[derive(thiserror::Error, Debug)]
pub enum MeshFileError {
    /// I/O on the file failed.
    #[error("cannot {action} mesh file {path}")]
    Io {
        /// "read" or "write".
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid MSH 2.2 ASCII.
    #[error("mesh file {path}, line {line}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        message: String,
    },
}

/// The text of `mesh` in MSH 2.2 ASCII.
pub fn to_msh22_string(mesh: &SurfaceMesh) -> String {
    let mut out = String::new();
    out.push_str("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n");
    let _ = writeln!(out, "$Nodes\n{}", mesh.nodes.len());
    for (i, p) in mesh.nodes.iter().enumerate() {
        let _ = writeln!(out, "{} {:e} {:e} {:e}", i + 1, p[0], p[1], p[2]);
    }
    out.push_str("$EndNodes\n");
    let _ = writeln!(out, "$Elements\n{}", mesh.cells.len());
    for (i, c) in mesh.cells.iter().enumerate() {
        match c {
            Cell::Triangle(n) => {
                let _ = writeln!(
                    out,
                    "{} 2 2 1 1 {} {} {}",
                    i + 1,
                    n[0] + 1,
                    n[1] + 1,
                    n[2] + 1
                );
            }
            Cell::Quad(n) => {
                let _ = writeln!(
                    out,
                    "{} 3 2 1 1 {} {} {} {}",
                    i + 1,
                    n[0] + 1,
                    n[1] + 1,
                    n[2] + 1,
                    n[3] + 1
                );
            }
        }
    }
    out.push_str("$EndElements\n");
    out
}

/// Writes `mesh` to `path` in MSH 2.2 ASCII.
pub fn write_msh22(path: &Path, mesh: &SurfaceMesh) -> Result<(), MeshFileError> {
    std::fs::write(path, to_msh22_string(mesh)).map_err(|source| MeshFileError::Io {
        action: "write",
        path: path.to_path_buf(),
        source,
    })
}

/// Reads a MSH 2.2 ASCII file.
pub fn read_msh22(path: &Path) -> Result<SurfaceMesh, MeshFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| MeshFileError::Io {
        action: "read",
        path: path.to_path_buf(),
        source,
    })?;
    parse_msh22(&text, path)
}

/// Parses MSH 2.2 ASCII text; `path` only names the source in errors.
pub fn parse_msh22(text: &str, path: &Path) -> Result<SurfaceMesh, MeshFileError> {
    let err = |line: usize, message: String| MeshFileError::Format {
        path: path.to_path_buf(),
        line,
        message,
    };
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty())
        .collect();
    let mut idx = 0;
    let mut version_ok = false;
    let mut node_ids: std::collections::HashMap<usize, usize> = Default::default();
    let mut nodes = Vec::new();
    let mut cells = Vec::new();
    let next = |idx: &mut usize, what: &str| -> Result<(usize, &str), MeshFileError> {
        let r = lines.get(*idx).copied().ok_or_else(|| {
            err(
                lines.last().map_or(0, |l| l.0),
                format!("file ends inside {what}"),
            )
        })?;
        *idx += 1;
        Ok(r)
    };
    let count = |(line, l): (usize, &str), what: &str| -> Result<usize, MeshFileError> {
        l.parse::<usize>()
            .map_err(|_| err(line, format!("expected the number of {what}, found {l:?}")))
    };
    while idx < lines.len() {
        let (line, l) = lines[idx];
        idx += 1;
        match l {
            "$MeshFormat" => {
                let (ln, v) = next(&mut idx, "$MeshFormat")?;
                let mut f = v.split_whitespace();
                let version = f.next().unwrap_or("");
                let file_type = f.next().unwrap_or("");
                if !version.starts_with("2.2") {
                    return Err(err(ln, format!("MSH version {version:?}, expected 2.2")));
                }
                if file_type != "0" {
                    return Err(err(ln, "binary MSH is not supported (file-type 1)".into()));
                }
                version_ok = true;
                let (ln, e) = next(&mut idx, "$MeshFormat")?;
                if e != "$EndMeshFormat" {
                    return Err(err(ln, format!("expected $EndMeshFormat, found {e:?}")));
                }
            }
            "$Nodes" => {
                let n = count(next(&mut idx, "$Nodes")?, "nodes")?;
                for _ in 0..n {
                    let (ln, v) = next(&mut idx, "$Nodes")?;
                    let f: Vec<&str> = v.split_whitespace().collect();
                    if f.len() < 4 {
                        return Err(err(ln, format!("node line needs id x y z: {v:?}")));
                    }
                    let id: usize = f[0]
                        .parse()
                        .map_err(|_| err(ln, format!("bad node id {:?}", f[0])))?;
                    let mut p = [0.0; 3];
                    for d in 0..3 {
                        p[d] = f[1 + d]
                            .parse()
                            .map_err(|_| err(ln, format!("bad coordinate {:?}", f[1 + d])))?;
                    }
                    node_ids.insert(id, nodes.len());
                    nodes.push(p);
                }
                let (ln, e) = next(&mut idx, "$Nodes")?;
                if e != "$EndNodes" {
                    return Err(err(ln, format!("expected $EndNodes, found {e:?}")));
                }
            }
            "$Elements" => {
                let n = count(next(&mut idx, "$Elements")?, "elements")?;
                for _ in 0..n {
                    let (ln, v) = next(&mut idx, "$Elements")?;
                    let f: Vec<usize> = v
                        .split_whitespace()
                        .map(|t| t.parse::<usize>())
                        .collect::<Result<_, _>>()
                        .map_err(|_| err(ln, format!("bad element line {v:?}")))?;
                    if f.len() < 3 {
                        return Err(err(ln, format!("element line too short: {v:?}")));
                    }
                    let (kind, ntags) = (f[1], f[2]);
                    let conn = &f[(3 + ntags).min(f.len())..];
                    let want = match kind {
                        2 => 3,
                        3 => 4,
                        _ => continue,
                    };
                    if conn.len() != want {
                        return Err(err(
                            ln,
                            format!("element type {kind} needs {want} nodes, has {}", conn.len()),
                        ));
                    }
                    let mut ids = [0usize; 4];
                    for (k, id) in conn.iter().enumerate() {
                        ids[k] = *node_ids.get(id).ok_or_else(|| {
                            err(ln, format!("element refers to unknown node {id}"))
                        })?;
                    }
                    cells.push(if want == 3 {
                        Cell::Triangle([ids[0], ids[1], ids[2]])
                    } else {
                        Cell::Quad(ids)
                    });
                }
                let (ln, e) = next(&mut idx, "$Elements")?;
                if e != "$EndElements" {
                    return Err(err(ln, format!("expected $EndElements, found {e:?}")));
                }
            }
            other if other.starts_with('$') && !version_ok && other != "$MeshFormat" => {
                return Err(err(line, format!("section {other:?} before $MeshFormat")));
            }
            other if other.starts_with('$') => {
                // Skip an unknown section ($PhysicalNames, $NodeData, ...).
                let end = format!("$End{}", &other[1..]);
                while idx < lines.len() && lines[idx].1 != end {
                    idx += 1;
                }
                idx += 1;
            }
            _ => return Err(err(line, format!("unexpected line {l:?}"))),
        }
    }
    if !version_ok {
        return Err(err(0, "no $MeshFormat section".into()));
    }
    if cells.is_empty() {
        return Err(err(0, "no triangle or quad cells".into()));
    }
    Ok(SurfaceMesh { nodes, cells })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Write then read gives the same mesh (coordinates printed with 17 significant digits by
    /// `{:e}`, which round-trips f64 exactly).
    #[test]
    fn round_trip() {
        let mut m = SurfaceMesh::rectangle(2.2e-3, 2.1e-3, 5, 3);
        m.cells.push(Cell::Triangle([0, 1, 4]));
        let text = to_msh22_string(&m);
        let back = parse_msh22(&text, Path::new("<memory>")).unwrap();
        assert_eq!(back, m);
    }

    /// Malformed files give an error naming the line.
    #[test]
    fn errors_name_the_line() {
        let bad = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
        let e = parse_msh22(bad, Path::new("x.msh"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.msh") && e.contains("line 2"), "{e}");
        let bad2 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0\n$EndNodes\n";
        let e2 = parse_msh22(bad2, Path::new("y.msh"))
            .unwrap_err()
            .to_string();
        assert!(e2.contains("line 6"), "{e2}");
    }
}
