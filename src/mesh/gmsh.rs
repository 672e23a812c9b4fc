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
    let mut r = MshReader {
        lines: text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty())
            .collect(),
        idx: 0,
        path,
    };
    let mut version_ok = false;
    let mut node_ids: std::collections::HashMap<usize, usize> = Default::default();
    let mut nodes = Vec::new();
    let mut cells = Vec::new();
    while r.idx < r.lines.len() {
        let (line, l) = r.lines[r.idx];
        r.idx += 1;
        match l {
            "$MeshFormat" => {
                r.format()?;
                version_ok = true;
            }
            "$Nodes" => r.nodes(&mut node_ids, &mut nodes)?,
            "$Elements" => r.elements(&node_ids, &mut cells)?,
            other if other.starts_with('$') && !version_ok && other != "$MeshFormat" => {
                return Err(r.err(line, format!("section {other:?} before $MeshFormat")));
            }
            other if other.starts_with('$') => r.skip_section(other),
            _ => return Err(r.err(line, format!("unexpected line {l:?}"))),
        }
    }
    if !version_ok {
        return Err(r.err(0, "no $MeshFormat section".into()));
    }
    if cells.is_empty() {
        return Err(r.err(0, "no triangle or quad cells".into()));
    }
    Ok(SurfaceMesh { nodes, cells })
}

/// The non-empty lines of a MSH file (with their 1-based numbers) and the reading position.
struct MshReader<'a> {
    lines: Vec<(usize, &'a str)>,
    idx: usize,
    path: &'a Path,
}

impl<'a> MshReader<'a> {
    fn err(&self, line: usize, message: String) -> MeshFileError {
        MeshFileError::Format {
            path: self.path.to_path_buf(),
            line,
            message,
        }
    }

    /// The next line inside section `what`.
    fn next(&mut self, what: &str) -> Result<(usize, &'a str), MeshFileError> {
        let r = self.lines.get(self.idx).copied().ok_or_else(|| {
            self.err(
                self.lines.last().map_or(0, |l| l.0),
                format!("file ends inside {what}"),
            )
        })?;
        self.idx += 1;
        Ok(r)
    }

    /// The count line of section `section` (`what` it counts).
    fn count(&mut self, section: &str, what: &str) -> Result<usize, MeshFileError> {
        let (line, l) = self.next(section)?;
        l.parse::<usize>()
            .map_err(|_| self.err(line, format!("expected the number of {what}, found {l:?}")))
    }

    /// The closing line `end` of section `section`.
    fn end(&mut self, section: &str, end: &str) -> Result<(), MeshFileError> {
        let (ln, e) = self.next(section)?;
        if e != end {
            return Err(self.err(ln, format!("expected {end}, found {e:?}")));
        }
        Ok(())
    }

    /// `$MeshFormat`: version 2.2, ASCII.
    fn format(&mut self) -> Result<(), MeshFileError> {
        let (ln, v) = self.next("$MeshFormat")?;
        let mut f = v.split_whitespace();
        let version = f.next().unwrap_or("");
        let file_type = f.next().unwrap_or("");
        if !version.starts_with("2.2") {
            return Err(self.err(ln, format!("MSH version {version:?}, expected 2.2")));
        }
        if file_type != "0" {
            return Err(self.err(ln, "binary MSH is not supported (file-type 1)".into()));
        }
        self.end("$MeshFormat", "$EndMeshFormat")
    }

    /// `$Nodes`: `id x y z` lines; `node_ids` maps each id to its index in `nodes`.
    fn nodes(
        &mut self,
        node_ids: &mut std::collections::HashMap<usize, usize>,
        nodes: &mut Vec<[f64; 3]>,
    ) -> Result<(), MeshFileError> {
        let n = self.count("$Nodes", "nodes")?;
        for _ in 0..n {
            let (ln, v) = self.next("$Nodes")?;
            let f: Vec<&str> = v.split_whitespace().collect();
            if f.len() < 4 {
                return Err(self.err(ln, format!("node line needs id x y z: {v:?}")));
            }
            let id: usize = f[0]
                .parse()
                .map_err(|_| self.err(ln, format!("bad node id {:?}", f[0])))?;
            let mut p = [0.0; 3];
            for d in 0..3 {
                p[d] = f[1 + d]
                    .parse()
                    .map_err(|_| self.err(ln, format!("bad coordinate {:?}", f[1 + d])))?;
            }
            node_ids.insert(id, nodes.len());
            nodes.push(p);
        }
        self.end("$Nodes", "$EndNodes")
    }

    /// `$Elements`: the triangles (type 2) and quads (type 3); other element types are skipped.
    fn elements(
        &mut self,
        node_ids: &std::collections::HashMap<usize, usize>,
        cells: &mut Vec<Cell>,
    ) -> Result<(), MeshFileError> {
        let n = self.count("$Elements", "elements")?;
        for _ in 0..n {
            let (ln, v) = self.next("$Elements")?;
            let f: Vec<usize> = v
                .split_whitespace()
                .map(|t| t.parse::<usize>())
                .collect::<Result<_, _>>()
                .map_err(|_| self.err(ln, format!("bad element line {v:?}")))?;
            if f.len() < 3 {
                return Err(self.err(ln, format!("element line too short: {v:?}")));
            }
            let (kind, ntags) = (f[1], f[2]);
            let conn = &f[(3 + ntags).min(f.len())..];
            let want = match kind {
                2 => 3,
                3 => 4,
                _ => continue,
            };
            if conn.len() != want {
                return Err(self.err(
                    ln,
                    format!("element type {kind} needs {want} nodes, has {}", conn.len()),
                ));
            }
            let mut ids = [0usize; 4];
            for (k, id) in conn.iter().enumerate() {
                ids[k] = *node_ids
                    .get(id)
                    .ok_or_else(|| self.err(ln, format!("element refers to unknown node {id}")))?;
            }
            cells.push(if want == 3 {
                Cell::Triangle([ids[0], ids[1], ids[2]])
            } else {
                Cell::Quad(ids)
            });
        }
        self.end("$Elements", "$EndElements")
    }

    /// Skips an unknown section (`$PhysicalNames`, `$NodeData`, ...) up to its `$End` line.
    fn skip_section(&mut self, section: &str) {
        let end = format!("$End{}", &section[1..]);
        while self.idx < self.lines.len() && self.lines[self.idx].1 != end {
            self.idx += 1;
        }
        self.idx += 1;
    }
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
