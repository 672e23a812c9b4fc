//! [`ResultWriter`]: writes one run to `"<final>.partial"`, renamed to the final name by
//! [`ResultWriter::finish`]. See `docs/hdf5.md` for the layout.
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use ::hdf5::types::VarLenUnicode;
use ::hdf5::{Dataset, File, Group, H5Type, Location};

use super::{
    git_commit, partial_path, program_version, xdmf_path, Hdf5Context, OutputError, RunKind,
    FORMAT_NAME, FORMAT_VERSION,
};
use crate::io::interrupt;
use crate::io::output_lock::OutputLock;
use crate::io::xdmf;

/// Groups every result file has (created empty at [`ResultWriter::create`]).
pub const GROUPS: [&str; 5] = ["provenance", "mesh", "frames", "analysis", "solver"];
/// Frames per chunk of the extendable frame datasets.
const FRAME_CHUNK: usize = 16;
/// Default of [`ResultWriter::set_flush_interval`]: a SIGKILL loses at most the frames computed
/// in the last this-much wall time (the file keeps every frame flushed before).
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(500);

/// What a run records about where it came from (written to `/provenance`).
#[derive(Debug, Clone)]
pub struct Provenance<'a> {
    /// The scene file's text, verbatim.
    pub scene_text: &'a str,
    /// The scene file's path, or `"<builtin default>"`.
    pub scene_origin: &'a str,
    /// Every resolved parameter in SI (`Scene::resolved_json`).
    pub resolved: &'a serde_json::Value,
    /// The command line that started the run.
    pub command_line: String,
}

/// One frame: the centreline at one time (dynamics) or one field direction (statics).
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Time, s (statics: 0).
    pub time: f64,
    /// Direction of the applied field from +x towards +z, rad.
    pub field_angle: f64,
    /// Horizontal position of each node, m.
    pub x: &'a [f64],
    /// Vertical position of each node, m.
    pub z: &'a [f64],
    /// Tangent angle of each node from +x towards +z, rad.
    pub theta: &'a [f64],
    /// Node velocities `[vx, vz]`, m/s (dynamics; `None` in statics). Every frame of a file has
    /// them or none has.
    pub velocity: Option<[&'a [f64]; 2]>,
}

/// The extendable datasets of `/frames`, created with the first frame.
struct FrameDatasets {
    time: Dataset,
    field_angle: Dataset,
    x: Dataset,
    z: Dataset,
    theta: Dataset,
    /// `/frames/vx`, `/frames/vz` when the first frame had velocities.
    velocity: Option<[Dataset; 2]>,
    xdmf: Group,
}

/// Writes a result file as the run goes; see the module doc of [`crate::io::hdf5`].
pub struct ResultWriter {
    final_path: PathBuf,
    partial: PathBuf,
    kind: RunKind,
    force: bool,
    file: Option<File>,
    frames: Option<FrameDatasets>,
    nodes: Option<usize>,
    axis_values: Vec<f64>,
    mesh_written: bool,
    provenance_written: bool,
    /// Width W of the ribbon the XDMF sidecar draws (sheet.width_m of the resolved
    /// parameters; None: a tenth of the first frame's length).
    ribbon_width: Option<f64>,
    started: Instant,
    last_flush: Instant,
    flush_interval: Duration,
    /// Held from before the `.partial` is created until the writer is finished or dropped.
    _lock: OutputLock,
    /// Registration with [`interrupt::register_open`] (flushed before a forced exit).
    open_id: usize,
    /// Frames written whole so far (the count a forced exit writes as `frame_count`).
    frames_written: Arc<AtomicUsize>,
    /// The value of the root attribute `frame_count` on disk: frames whose data were flushed.
    frames_on_disk: usize,
    /// Where the file is while it is not the `.partial` ([`creating_path`]): from its creation
    /// to its first frame or record, and from the first write after the frames (the
    /// `/analysis` of a finishing run, on a copy) to `finish`.
    staged: Option<Stage>,
}

/// Why the file is under [`creating_path`] instead of its `.partial`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    /// A new file: no `.partial` yet.
    New,
    /// A copy of the `.partial` (which keeps every frame flushed) taking the run's last writes.
    Finishing,
}

impl ResultWriter {
    /// Checks, before any work, that a result can be written to `final_path`: its name is not
    /// reserved, its directory exists, neither it nor its `.partial` exists unless `force`, and
    /// none of the files it would write (result, `.partial`, XDMF sidecars, lock) is a device,
    /// FIFO, socket or directory ([`crate::io::output_file`]).
    pub fn check_target(final_path: &Path, force: bool) -> Result<(), OutputError> {
        use crate::io::output_file::{check_new_derived_files, check_new_files};
        let partial = partial_path(final_path);
        check_new_files([final_path], force)?;
        check_new_derived_files([partial.as_path()], force)?;
        let others = [
            xdmf_path(final_path),
            xdmf_path(&partial),
            crate::io::output_lock::lock_path(final_path),
            creating_path(final_path),
        ];
        check_new_derived_files(others.iter().map(PathBuf::as_path), true)
    }

    /// Starts a result file for `final_path` (root attribute `complete = false`), made under
    /// `"<final>.partial.partial"` and renamed to `"<final>.partial"` once flushed with its first
    /// frame or record (a file without either goes from there to its final name at `finish`;
    /// an error or an interrupt before renames it to its `.partial`). Refuses, without touching anything, when another writer holds the
    /// output's lock ([`OutputLock`], taken first, [`OutputError::Busy`]), or when the final file
    /// or a stale partial file exists and `force` is false.
    pub fn create(
        final_path: &Path,
        kind: RunKind,
        force: bool,
    ) -> Result<ResultWriter, OutputError> {
        let partial = partial_path(final_path);
        Self::check_target(final_path, force)?;
        let lock = OutputLock::acquire(final_path)?;
        // Checked again under the lock: the previous holder may have just finished.
        Self::check_target(final_path, force)?;
        let _writing = interrupt::critical_section();
        // Made under a scratch name and renamed once its first frame (or record) is on disk:
        // HDF5 writes a file's metadata in several pieces at a flush (the superblock and its end
        // of file, the root group, the heaps of its names and strings), and a kill between them
        // left a `.partial` that no reader could open.
        let creating = creating_path(final_path);
        let file = super::child_processes::file_builder()
            .create(&creating)
            .ctx(&creating, || "creating the file".into())?;
        super::child_processes::keep_out_of_child_processes(&creating);
        let frames_written = Arc::new(AtomicUsize::new(0));
        let open_id = interrupt::register_open(&file, frames_written.clone());
        let now = Instant::now();
        let mut writer = ResultWriter {
            final_path: final_path.to_path_buf(),
            partial,
            kind,
            force,
            file: Some(file),
            frames: None,
            nodes: None,
            axis_values: Vec::new(),
            mesh_written: false,
            provenance_written: false,
            ribbon_width: None,
            started: now,
            last_flush: now,
            flush_interval: FLUSH_INTERVAL,
            _lock: lock,
            open_id,
            frames_written,
            frames_on_disk: 0,
            staged: Some(Stage::New),
        };
        writer.write_header()?;
        writer.flush()?;
        Ok(writer)
    }

    /// Opens the `"<final>.partial"` of an interrupted run of `kind` to continue it (a sweep's
    /// `--resume`), under `lock` (taken with [`OutputLock::acquire`] before the caller read the
    /// file). Only for files without frames (sweeps): frames are not reopened. Refuses when the
    /// final name already exists, the partial file is missing or is not a `kind` result.
    pub fn reopen(
        final_path: &Path,
        kind: RunKind,
        lock: OutputLock,
    ) -> Result<ResultWriter, OutputError> {
        let partial = partial_path(final_path);
        if final_path.exists() {
            return Err(OutputError::Exists {
                path: final_path.to_path_buf(),
            });
        }
        let found = super::ResultFile::open(&partial)?;
        if found.kind() != kind || found.frame_count() > 0 {
            return Err(OutputError::NotAResult {
                path: partial,
                reason: format!(
                    "a {} result{} cannot be continued as a {} result",
                    found.kind().as_str(),
                    if found.frame_count() > 0 {
                        " with frames"
                    } else {
                        ""
                    },
                    kind.as_str()
                ),
            });
        }
        let mesh_written = found.hdf5().link_exists("mesh/s");
        let provenance_written = found.hdf5().link_exists("provenance/scene_text");
        drop(found);
        let _writing = interrupt::critical_section();
        let file = super::child_processes::file_builder()
            .open_rw(&partial)
            .ctx(&partial, || "reopening the file".into())?;
        super::child_processes::keep_out_of_child_processes(&partial);
        let frames_written = Arc::new(AtomicUsize::new(0));
        let open_id = interrupt::register_open(&file, frames_written.clone());
        let now = Instant::now();
        let mut writer = ResultWriter {
            final_path: final_path.to_path_buf(),
            partial,
            kind,
            force: false,
            file: Some(file),
            frames: None,
            nodes: None,
            axis_values: Vec::new(),
            mesh_written,
            provenance_written,
            started: now,
            last_flush: now,
            flush_interval: FLUSH_INTERVAL,
            _lock: lock,
            open_id,
            frames_written,
            frames_on_disk: 0,
            // A reopened result (a sweep's): no frames, so no ribbon in its sidecar.
            ribbon_width: None,
            staged: None,
        };
        let path = writer.partial.clone();
        if writer.file().attr("incomplete_reason").is_ok() {
            writer
                .file()
                .delete_attr("incomplete_reason")
                .ctx(&path, || "clearing incomplete_reason".into())?;
        }
        writer.flush()?;
        Ok(writer)
    }

    /// Appends one JSON document to the extendable string dataset `/<group>/<name>` (created on
    /// first use, attribute `content_type = "application/x-ndjson"`: one JSON text per element)
    /// and flushes: a record of things as they finish (a sweep's points), each on disk before the
    /// next one starts. A kill during an append can tear only that element.
    pub fn append_record(
        &mut self,
        group: &str,
        name: &str,
        value: &serde_json::Value,
    ) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        check_name(name, "dataset", &self.partial)?;
        let path = self.partial.clone();
        let g = self.group(group)?;
        let ds = if g.link_exists(name) {
            g.dataset(name)
                .ctx(&path, || format!("opening /{group}/{name}"))?
        } else {
            let ds = g
                .new_dataset::<VarLenUnicode>()
                .chunk(64)
                .shape(0..)
                .create(name)
                .ctx(&path, || format!("creating /{group}/{name}"))?;
            set_str_attr(&ds, "content_type", "application/x-ndjson", &path)?;
            ds
        };
        let text = serde_json::to_string(value).map_err(|source| OutputError::Json {
            path: path.clone(),
            what: format!("/{group}/{name}"),
            source,
        })?;
        let k = ds.shape().first().copied().unwrap_or(0);
        let at = || format!("appending record {k} to /{group}/{name}");
        ds.resize(k + 1).ctx(&path, at)?;
        ds.write_slice(&[unicode(&text, &path)?], k..k + 1)
            .ctx(&path, at)?;
        self.flush()?;
        self.publish()
    }

    /// The final path given to [`ResultWriter::create`].
    pub fn final_path(&self) -> &Path {
        &self.final_path
    }

    /// The temporary path of the run (`"<final>.partial"`): the file being written from its
    /// first frame or record on, until the run's last writes go to a copy of it (see
    /// [`ResultWriter::create`] and `docs/hdf5.md`).
    pub fn partial_path(&self) -> &Path {
        &self.partial
    }

    /// Frames written so far.
    pub fn frame_count(&self) -> usize {
        self.axis_values.len()
    }

    /// Dates the run's start back to `start` (for a result written after its work, such as a
    /// sweep's table): rewrites `/provenance@start_time` and `@start_time_unix`, and counts
    /// `@wall_time` from `start`. A `start` in the future is taken as now.
    pub fn set_start(&mut self, start: SystemTime) -> Result<(), OutputError> {
        let ago = SystemTime::now().duration_since(start).unwrap_or_default();
        self.started = Instant::now().checked_sub(ago).unwrap_or(self.started);
        let since = start.duration_since(UNIX_EPOCH).unwrap_or_default();
        let prov = self.group("provenance")?;
        let path = self.partial.clone();
        set_str_attr(
            &prov,
            "start_time",
            &iso8601_utc(since.as_secs() as i64),
            &path,
        )?;
        set_attr(&prov, "start_time_unix", &since.as_secs_f64(), &path)?;
        self.flush()
    }

    /// How often frames are flushed to disk at most (default [`FLUSH_INTERVAL`]; zero flushes
    /// every frame).
    pub fn set_flush_interval(&mut self, interval: Duration) {
        self.flush_interval = interval;
    }

    fn file(&self) -> &File {
        self.file
            .as_ref()
            .expect("the file stays open until finish or drop consume the writer")
    }

    fn write_header(&self) -> Result<(), OutputError> {
        let path = &self.partial;
        let file = self.file();
        set_str_attr(file, "format", FORMAT_NAME, path)?;
        set_attr(file, "format_version", &FORMAT_VERSION, path)?;
        set_str_attr(file, "run_kind", self.kind.as_str(), path)?;
        set_str_attr(file, "frame_axis", self.kind.frame_axis(), path)?;
        set_attr(file, "complete", &false, path)?;
        set_attr(file, "frame_count", &0u64, path)?;
        for name in GROUPS {
            file.create_group(name)
                .ctx(path, || format!("creating group /{name}"))?;
        }
        let prov = self.group("provenance")?;
        set_str_attr(&prov, "program", "magsheet", path)?;
        set_str_attr(&prov, "program_version", program_version(), path)?;
        set_str_attr(&prov, "git_commit", git_commit().unwrap_or("unknown"), path)?;
        let (unix, iso) = now_utc();
        set_str_attr(&prov, "start_time", &iso, path)?;
        set_attr(&prov, "start_time_unix", &unix, path)?;
        set_attr(&prov, "wall_time", &0.0f64, path)?;
        Ok(())
    }

    fn group(&self, name: &str) -> Result<Group, OutputError> {
        let file = self.file();
        let mut group: Group = file.group("/").ctx(&self.partial, || "opening /".into())?;
        for part in name.split('/') {
            check_name(part, "group", &self.partial)?;
            group = if group.link_exists(part) {
                group.group(part)
            } else {
                group.create_group(part)
            }
            .ctx(&self.partial, || format!("opening group /{name}"))?;
        }
        Ok(group)
    }

    /// Writes `/provenance`: the scene text and origin, the resolved parameters (JSON) and the
    /// command line (program version, git commit and start time are written at creation).
    pub fn write_provenance(&mut self, provenance: &Provenance) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        self.ribbon_width = provenance
            .resolved
            .pointer("/sheet/width_m")
            .and_then(serde_json::Value::as_f64)
            .filter(|w| w.is_finite() && *w > 0.0);
        if self.provenance_written {
            return Err(OutputError::AlreadyWritten {
                path: self.partial.clone(),
                what: "/provenance".into(),
            });
        }
        let path = self.partial.clone();
        let prov = self.group("provenance")?;
        set_str_attr(&prov, "command_line", &provenance.command_line, &path)?;
        set_str_attr(&prov, "scene_origin", provenance.scene_origin, &path)?;
        write_string_dataset(&prov, "scene_text", provenance.scene_text, &path)?;
        let json = serde_json::to_string_pretty(provenance.resolved).map_err(|source| {
            OutputError::Json {
                path: path.clone(),
                what: "resolved parameters".into(),
                source,
            }
        })?;
        let ds = write_string_dataset(&prov, "resolved_parameters", &json, &path)?;
        set_str_attr(&ds, "content_type", "application/json", &path)?;
        set_str_attr(&ds, "units", "SI", &path)?;
        self.provenance_written = true;
        Ok(())
    }

    /// Records that this run continues another one (`magsheet run --restart`): attributes
    /// `/provenance@restart_from` (the source file's path as given) and
    /// `/provenance@restart_time` (s, the time of the source's last frame, where this run starts).
    pub fn write_restart_origin(&mut self, source: &Path, time: f64) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        let path = self.partial.clone();
        let prov = self.group("provenance")?;
        if prov.attr("restart_from").is_ok() {
            return Err(OutputError::AlreadyWritten {
                path,
                what: "/provenance@restart_from".into(),
            });
        }
        set_str_attr(&prov, "restart_from", &source.display().to_string(), &path)?;
        set_attr(&prov, "restart_time", &time, &path)?;
        Ok(())
    }

    /// Writes `/mesh/s` (arc-length of the nodes, m) and `/mesh/segments` (the polyline's node
    /// pairs, used by the XDMF sidecar).
    pub fn write_mesh(&mut self, s: &[f64]) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        if self.mesh_written {
            return Err(OutputError::AlreadyWritten {
                path: self.partial.clone(),
                what: "/mesh".into(),
            });
        }
        self.check_nodes("mesh s", s.len())?;
        let path = self.partial.clone();
        let mesh = self.group("mesh")?;
        let ds = mesh
            .new_dataset_builder()
            .with_data(s)
            .create("s")
            .ctx(&path, || "writing /mesh/s".into())?;
        set_str_attr(&ds, "units", "m", &path)?;
        set_str_attr(
            &ds,
            "description",
            "arc length of the nodes from the s = 0 end",
            &path,
        )?;
        self.write_segments(&mesh, s.len())?;
        self.mesh_written = true;
        Ok(())
    }

    fn write_segments(&self, mesh: &Group, nodes: usize) -> Result<(), OutputError> {
        if mesh.link_exists("segments") || nodes < 2 {
            return Ok(());
        }
        let flat: Vec<i64> = (0..nodes as i64 - 1).flat_map(|i| [i, i + 1]).collect();
        let ds = mesh
            .new_dataset::<i64>()
            .shape((nodes - 1, 2))
            .create("segments")
            .ctx(&self.partial, || "creating /mesh/segments".into())?;
        ds.write_raw(&flat)
            .ctx(&self.partial, || "writing /mesh/segments".into())?;
        set_str_attr(
            &ds,
            "description",
            "node index pairs of the centreline polyline",
            &self.partial,
        )?;
        Ok(())
    }

    fn check_nodes(&mut self, what: &str, got: usize) -> Result<(), OutputError> {
        match self.nodes {
            Some(expected) if expected != got => Err(OutputError::Shape {
                path: self.partial.clone(),
                what: what.into(),
                got,
                expected,
            }),
            Some(_) => Ok(()),
            None if got < 2 => Err(OutputError::Shape {
                path: self.partial.clone(),
                what: format!("{what} (a centreline needs at least 2 nodes)"),
                got,
                expected: 2,
            }),
            None => {
                self.nodes = Some(got);
                Ok(())
            }
        }
    }

    fn create_frame_datasets(
        &mut self,
        nodes: usize,
        velocity: bool,
    ) -> Result<FrameDatasets, OutputError> {
        let path = self.partial.clone();
        let frames = self.group("frames")?;
        let series = |name: &str, units: &str, description: &str| -> Result<Dataset, OutputError> {
            let ds = frames
                .new_dataset::<f64>()
                .chunk(256)
                .shape(0..)
                .create(name)
                .ctx(&path, || format!("creating /frames/{name}"))?;
            set_str_attr(&ds, "units", units, &path)?;
            set_str_attr(&ds, "description", description, &path)?;
            Ok(ds)
        };
        let field = |name: &str, units: &str, description: &str| -> Result<Dataset, OutputError> {
            let ds = frames
                .new_dataset::<f64>()
                .chunk((FRAME_CHUNK, nodes))
                .shape((0.., nodes))
                .create(name)
                .ctx(&path, || format!("creating /frames/{name}"))?;
            set_str_attr(&ds, "units", units, &path)?;
            set_str_attr(&ds, "description", description, &path)?;
            Ok(ds)
        };
        let datasets = FrameDatasets {
            time: series("time", "s", "time of each frame")?,
            field_angle: series(
                "field_angle",
                "rad",
                "direction of the applied field, from +x towards +z",
            )?,
            x: field("x", "m", "horizontal position of each node [frame][node]")?,
            z: field("z", "m", "vertical position of each node [frame][node]")?,
            theta: field(
                "theta",
                "rad",
                "tangent angle of each node from +x towards +z [frame][node]",
            )?,
            velocity: if velocity {
                Some([
                    field(
                        "vx",
                        "m/s",
                        "horizontal velocity of each node [frame][node]",
                    )?,
                    field("vz", "m/s", "vertical velocity of each node [frame][node]")?,
                ])
            } else {
                None
            },
            xdmf: self.group("xdmf")?,
        };
        set_str_attr(
            &datasets.xdmf,
            "description",
            "per-frame virtual datasets (no copies) into /frames for XDMF readers: ribbon_NNNNNN (2N, 3) m, theta_NNNNNN (2N,) rad",
            &path,
        )?;
        let mesh = self.group("mesh")?;
        self.write_segments(&mesh, nodes)?;
        self.label_frame_dimensions(&frames, &mesh, velocity)?;
        Ok(datasets)
    }

    /// The dimension scales of `/frames` ([`super::dimension_scales`]): the frame axis
    /// (`time` for dynamics, `field_angle` for statics: [`RunKind::frame_axis`]) on the first
    /// dimension of every frame dataset, and `/frames/s`, a copy of `/mesh/s` (N,) m, on the
    /// node dimension of the (F, N) ones. Without `/mesh/s` (a writer given frames before its
    /// mesh) only the 1-D series are labelled.
    fn label_frame_dimensions(
        &self,
        frames: &Group,
        mesh: &Group,
        velocity: bool,
    ) -> Result<(), OutputError> {
        let path = &self.partial;
        let axis = match self.kind.frame_axis() {
            "field_angle" => "field_angle",
            _ => "time",
        };
        let mut series = vec!["time", "field_angle"];
        series.retain(|n| *n != axis);
        let mut fields = vec!["x", "z", "theta"];
        if velocity {
            fields.extend(["vx", "vz"]);
        }
        let mut labelled: Vec<(&str, Vec<&str>)> =
            series.iter().map(|n| (*n, vec![axis])).collect();
        let mut scales = vec![axis];
        if mesh.link_exists("s") {
            let s: Vec<f64> = mesh
                .dataset("s")
                .and_then(|d| d.read_raw::<f64>())
                .ctx(path, || "reading /mesh/s".into())?;
            let ds = frames
                .new_dataset_builder()
                .with_data(&s)
                .create("s")
                .ctx(path, || "writing /frames/s".into())?;
            set_str_attr(&ds, "units", "m", path)?;
            set_str_attr(
                &ds,
                "description",
                "arc length of the nodes from the s = 0 end (a copy of /mesh/s, the node dimension \
                 scale)",
                path,
            )?;
            scales.push("s");
            labelled.extend(fields.iter().map(|n| (*n, vec![axis, "s"])));
        }
        super::dimension_scales::label_dimensions(frames, &scales, &labelled, path)
    }

    /// `/mesh/ribbon_y` (2N,) m: the y of the ribbon's nodes, -W/2 for the first N (edge 0) and
    /// +W/2 for the next N; `/mesh/ribbon_quads` (N-1, 4) int64: its quadrilaterals
    /// (j, j+1, N+j+1, N+j).
    fn write_ribbon_mesh(&self, nodes: usize, width: f64) -> Result<(), OutputError> {
        let mesh = self.group("mesh")?;
        let path = &self.partial;
        let y: Vec<f64> = (0..2 * nodes)
            .map(|i| if i < nodes { -0.5 * width } else { 0.5 * width })
            .collect();
        let ds = mesh
            .new_dataset_builder()
            .with_data(&y)
            .create("ribbon_y")
            .ctx(path, || "writing /mesh/ribbon_y".into())?;
        set_str_attr(&ds, "units", "m", path)?;
        let quads: Vec<i64> = (0..nodes - 1)
            .flat_map(|j| {
                let (j, n) = (j as i64, nodes as i64);
                [j, j + 1, n + j + 1, n + j]
            })
            .collect();
        let ds = mesh
            .new_dataset::<i64>()
            .shape((nodes - 1, 4))
            .create("ribbon_quads")
            .ctx(path, || "creating /mesh/ribbon_quads".into())?;
        ds.write_raw(&quads)
            .ctx(path, || "writing /mesh/ribbon_quads".into())?;
        set_str_attr(
            &ds,
            "description",
            "node quadruples of the ribbon (XDMF Quadrilateral topology)",
            path,
        )?;
        Ok(())
    }

    /// Frame `k`'s virtual datasets in `/xdmf` (no data of their own): `ribbon_k` (2N, 3) =
    /// (x, y, z) with x, z from row k of `/frames/x`, `/frames/z` (twice, one per edge) and y
    /// from `/mesh/ribbon_y`; `theta_k` (2N,) from row k of `/frames/theta` (twice).
    fn write_xdmf_views(&self, xdmf_group: &Group, k: usize, n: usize) -> Result<(), OutputError> {
        let path = &self.partial;
        let at = |what: &str| format!("creating the virtual dataset /xdmf/{what}");
        // The source dataspace: rows unlimited, as the frame datasets are, and one row more than
        // row k, so that the selection stays a hyperslab. (A selection of the whole source space
        // is stored as "all", which HDF5 reads as every row the source has by then.)
        let rows = || (k + 2.., n);
        let row = (k..k + 1, 0..n);
        let mut ribbon = xdmf_group.new_dataset::<f64>().shape((2 * n, 3));
        for edge in 0..2 {
            let nodes = edge * n..(edge + 1) * n;
            ribbon = ribbon
                .virtual_map(
                    ".",
                    "/frames/x",
                    rows(),
                    row.clone(),
                    (2 * n, 3),
                    (nodes.clone(), 0..1),
                )
                .virtual_map(
                    ".",
                    "/frames/z",
                    rows(),
                    row.clone(),
                    (2 * n, 3),
                    (nodes, 2..3),
                );
        }
        let ribbon = ribbon.virtual_map(
            ".",
            "/mesh/ribbon_y",
            2 * n,
            0..2 * n,
            (2 * n, 3),
            (0..2 * n, 1..2),
        );
        let name = xdmf::ribbon_name(k);
        ribbon.create(name.as_str()).ctx(path, || at(&name))?;
        let mut theta = xdmf_group.new_dataset::<f64>().shape(2 * n);
        for edge in 0..2 {
            theta = theta.virtual_map(
                ".",
                "/frames/theta",
                rows(),
                row.clone(),
                2 * n,
                edge * n..(edge + 1) * n,
            );
        }
        let name = xdmf::theta_name(k);
        theta.create(name.as_str()).ctx(path, || at(&name))?;
        Ok(())
    }

    /// Appends one frame to `/frames` (and its XDMF copy to `/xdmf`); flushed to disk at most
    /// [`ResultWriter::set_flush_interval`] after the previous flush.
    pub fn append_frame(&mut self, frame: &Frame) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        let n = frame.x.len();
        self.check_nodes("frame x", n)?;
        for (what, len) in [
            ("frame z", frame.z.len()),
            ("frame theta", frame.theta.len()),
        ] {
            self.check_nodes(what, len)?;
        }
        if let Some([vx, vz]) = frame.velocity {
            self.check_nodes("frame vx", vx.len())?;
            self.check_nodes("frame vz", vz.len())?;
        }
        if let Some(ds) = &self.frames {
            let (had, has) = (ds.velocity.is_some(), frame.velocity.is_some());
            if had != has {
                return Err(OutputError::Shape {
                    path: self.partial.clone(),
                    what: "frame node velocities (every frame has them or none has)".into(),
                    got: has as usize,
                    expected: had as usize,
                });
            }
        }
        if self.frames.is_none() {
            let datasets = self.create_frame_datasets(n, frame.velocity.is_some())?;
            self.frames = Some(datasets);
        }
        let k = self.axis_values.len();
        let path = self.partial.clone();
        let ds = self.frames.as_ref().expect("created above");
        let at = |what: &str| format!("appending frame {k} to /frames/{what}");
        for (set, value, name) in [
            (&ds.time, frame.time, "time"),
            (&ds.field_angle, frame.field_angle, "field_angle"),
        ] {
            set.resize(k + 1).ctx(&path, || at(name))?;
            set.write_slice(&[value], k..k + 1)
                .ctx(&path, || at(name))?;
        }
        for (set, values, name) in [
            (&ds.x, frame.x, "x"),
            (&ds.z, frame.z, "z"),
            (&ds.theta, frame.theta, "theta"),
        ] {
            set.resize((k + 1, n)).ctx(&path, || at(name))?;
            set.write_slice(values, (k, ..)).ctx(&path, || at(name))?;
        }
        if let (Some(sets), Some(values)) = (&ds.velocity, frame.velocity) {
            for ((set, values), name) in sets.iter().zip(values).zip(["vx", "vz"]) {
                set.resize((k + 1, n)).ctx(&path, || at(name))?;
                set.write_slice(values, (k, ..)).ctx(&path, || at(name))?;
            }
        }
        if k == 0 {
            let width = self.ribbon_width.unwrap_or_else(|| {
                let (x, z) = (frame.x, frame.z);
                0.1 * x
                    .windows(2)
                    .zip(z.windows(2))
                    .map(|(a, b)| (a[1] - a[0]).hypot(b[1] - b[0]))
                    .sum::<f64>()
            });
            self.write_ribbon_mesh(n, width)?;
        }
        let xdmf_group = self.frames.as_ref().expect("created above").xdmf.clone();
        self.write_xdmf_views(&xdmf_group, k, n)?;
        let axis = match self.kind {
            RunKind::Statics => frame.field_angle,
            RunKind::Dynamics | RunKind::Track => frame.time,
            RunKind::Sweep | RunKind::Flow | RunKind::Response => k as f64,
        };
        self.axis_values.push(axis);
        self.frames_written
            .store(self.axis_values.len(), Ordering::SeqCst);
        if k == 0 || self.last_flush.elapsed() >= self.flush_interval {
            self.flush()?;
        }
        self.publish()
    }

    /// Writes a 1-D dataset `/<group>/<name>` with a `units` attribute, e.g.
    /// `("analysis", "twc_r", values, "m")`. `group` may be nested (`"analysis/sweep"`).
    pub fn write_series(
        &mut self,
        group: &str,
        name: &str,
        values: &[f64],
        units: &str,
    ) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        let g = self.new_entry(group, name)?;
        let path = self.partial.clone();
        let ds = g
            .new_dataset_builder()
            .with_data(values)
            .create(name)
            .ctx(&path, || format!("writing /{group}/{name}"))?;
        set_str_attr(&ds, "units", units, &path)?;
        Ok(())
    }

    /// Writes an N-dimensional dataset `/<group>/<name>` of `shape` (row-major `values`) with a
    /// `units` attribute, e.g. a velocity field `(frames, rows, columns, 3)`.
    pub fn write_array(
        &mut self,
        group: &str,
        name: &str,
        shape: &[usize],
        values: &[f64],
        units: &str,
    ) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        let expected: usize = shape.iter().product();
        if values.len() != expected {
            return Err(OutputError::Shape {
                path: self.partial.clone(),
                what: format!("/{group}/{name}"),
                got: values.len(),
                expected,
            });
        }
        let g = self.new_entry(group, name)?;
        let path = self.partial.clone();
        let ds = g
            .new_dataset::<f64>()
            .shape(shape)
            .create(name)
            .ctx(&path, || format!("creating /{group}/{name}"))?;
        ds.write_raw(values)
            .ctx(&path, || format!("writing /{group}/{name}"))?;
        set_str_attr(&ds, "units", units, &path)?;
        Ok(())
    }

    /// Writes a scalar dataset `/<group>/<name>` with a `units` attribute.
    pub fn write_scalar(
        &mut self,
        group: &str,
        name: &str,
        value: f64,
        units: &str,
    ) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        let g = self.new_entry(group, name)?;
        let path = self.partial.clone();
        let ds = g
            .new_dataset::<f64>()
            .create(name)
            .ctx(&path, || format!("creating /{group}/{name}"))?;
        ds.write_scalar(&value)
            .ctx(&path, || format!("writing /{group}/{name}"))?;
        set_str_attr(&ds, "units", units, &path)?;
        Ok(())
    }

    /// Writes a JSON document as a string dataset `/<group>/<name>` (attribute
    /// `content_type = "application/json"`), e.g. solver statistics or summaries.
    pub fn write_json(
        &mut self,
        group: &str,
        name: &str,
        value: &serde_json::Value,
    ) -> Result<(), OutputError> {
        let _writing = interrupt::critical_section();
        let g = self.new_entry(group, name)?;
        let path = self.partial.clone();
        let text = serde_json::to_string_pretty(value).map_err(|source| OutputError::Json {
            path: path.clone(),
            what: format!("/{group}/{name}"),
            source,
        })?;
        let ds = write_string_dataset(&g, name, &text, &path)?;
        set_str_attr(&ds, "content_type", "application/json", &path)?;
        Ok(())
    }

    fn new_entry(&mut self, group: &str, name: &str) -> Result<Group, OutputError> {
        check_name(name, "dataset", &self.partial)?;
        self.seal()?;
        if group == "frames" || group == "mesh" || group == "xdmf" {
            return Err(OutputError::BadName {
                path: self.partial.clone(),
                what: "group (frames, mesh and xdmf are written by the writer itself)",
                name: group.into(),
            });
        }
        let g = self.group(group)?;
        if g.link_exists(name) {
            return Err(OutputError::AlreadyWritten {
                path: self.partial.clone(),
                what: format!("/{group}/{name}"),
            });
        }
        Ok(g)
    }

    /// A new file becomes the `.partial` once flushed with its first frame or record (renamed
    /// from [`creating_path`]); a no-op in any other stage.
    fn publish(&mut self) -> Result<(), OutputError> {
        if self.staged != Some(Stage::New) {
            return Ok(());
        }
        self.flush()?;
        rename_to(&creating_path(&self.final_path), &self.partial)?;
        self.staged = None;
        Ok(())
    }

    /// Before the first write after the frames (a finishing run's `/analysis`): flushes, then
    /// goes on in a copy under [`creating_path`], so that the `.partial`, with every frame,
    /// stays as its last flush left it until `finish` renames the copy to the final name (a
    /// flush is several writes, and a kill inside one of them tears what it was rewriting).
    fn seal(&mut self) -> Result<(), OutputError> {
        if self.staged.is_some() {
            return Ok(());
        }
        self.flush()?;
        let had_velocity = self.frames.take().map(|d| d.velocity.is_some());
        interrupt::unregister_open(self.open_id);
        let file = self.file.take().expect("open until finish or abandon");
        file.close()
            .ctx(&self.partial, || "closing the file".into())?;
        let copy = creating_path(&self.final_path);
        std::fs::copy(&self.partial, &copy).map_err(|source| OutputError::Fs {
            path: copy.clone(),
            action: format!("copying {} to finish it", self.partial.display()),
            source,
        })?;
        let file = super::child_processes::file_builder()
            .open_rw(&copy)
            .ctx(&copy, || "reopening the copy".into())?;
        super::child_processes::keep_out_of_child_processes(&copy);
        self.open_id = interrupt::register_open(&file, self.frames_written.clone());
        self.file = Some(file);
        self.staged = Some(Stage::Finishing);
        if let Some(velocity) = had_velocity {
            self.frames = Some(self.open_frame_datasets(velocity)?);
        }
        Ok(())
    }

    /// The frame datasets of the file, reopened (after [`Self::seal`]).
    fn open_frame_datasets(&self, velocity: bool) -> Result<FrameDatasets, OutputError> {
        let path = &self.partial;
        let open = |name: &str| {
            self.file()
                .dataset(&format!("frames/{name}"))
                .ctx(path, || format!("reopening /frames/{name}"))
        };
        Ok(FrameDatasets {
            time: open("time")?,
            field_angle: open("field_angle")?,
            x: open("x")?,
            z: open("z")?,
            theta: open("theta")?,
            velocity: if velocity {
                Some([open("vx")?, open("vz")?])
            } else {
                None
            },
            xdmf: self.group("xdmf")?,
        })
    }

    /// Flushes in two steps so that a kill at any moment leaves `frame_count` no larger than the
    /// frames whose data are on disk: first everything written so far (frame data included), then,
    /// once that returned, the new `frame_count`. A reader trusts `frame_count` over the
    /// datasets' extent (which HDF5 may write before the chunks it covers). Then (re)writes the
    /// sidecar of the frames flushed so far beside the temporary file, `"<final>.partial.xdmf"`,
    /// so that an unfinished run can be opened in ParaView too.
    fn flush(&mut self) -> Result<(), OutputError> {
        let wall = self.started.elapsed().as_secs_f64();
        if let Ok(prov) = self.file().group("provenance") {
            set_attr(&prov, "wall_time", &wall, &self.partial)?;
        }
        let flush = |file: &File| {
            file.flush()
                .ctx(&self.partial, || "flushing to disk".into())
        };
        flush(self.file())?;
        let frames = self.axis_values.len();
        if frames != self.frames_on_disk {
            set_attr(self.file(), "frame_count", &(frames as u64), &self.partial)?;
            flush(self.file())?;
            self.frames_on_disk = frames;
        }
        self.last_flush = Instant::now();
        if frames > 0 {
            xdmf::write_sidecar(
                &xdmf_path(&self.partial),
                &file_name(&self.partial),
                self.nodes.unwrap_or(0),
                &self.axis_values[..frames],
                self.kind,
            )?;
        }
        Ok(())
    }

    /// Completes the run: sets `complete = true` and the wall time, closes the file, renames it
    /// to the final name and writes the XDMF sidecar `"<final>.xdmf"` (when there are frames).
    /// Returns the final path.
    pub fn finish(mut self) -> Result<PathBuf, OutputError> {
        let _writing = interrupt::critical_section();
        if !self.force && self.final_path.exists() {
            return Err(OutputError::Exists {
                path: self.final_path.clone(),
            });
        }
        let path = self.partial.clone();
        self.seal()?;
        set_attr(self.file(), "complete", &true, &path)?;
        self.flush()?;
        self.frames = None;
        interrupt::unregister_open(self.open_id);
        let file = self.file.take().expect("open until finish");
        file.close().ctx(&path, || "closing the file".into())?;

        let sidecar = xdmf_path(&self.final_path);
        let sidecar_tmp = partial_path(&sidecar);
        let write_sidecar = !self.axis_values.is_empty();
        if write_sidecar {
            xdmf::write_sidecar(
                &sidecar_tmp,
                &file_name(&self.final_path),
                self.nodes.unwrap_or(0),
                &self.axis_values,
                self.kind,
            )?;
        }
        if write_sidecar {
            // Before the result's rename, so a sidecar name taken by a FIFO or a device leaves
            // the whole run under its temporary name instead of half of it renamed.
            crate::io::output_file::check_regular_or_absent(&sidecar)?;
        }
        let source = match self.staged {
            Some(_) => creating_path(&self.final_path),
            None => self.partial.clone(),
        };
        crate::io::output_file::rename_onto_output(&source, &self.final_path)?;
        if self.staged == Some(Stage::Finishing) {
            // The frames' file this run finished a copy of.
            std::fs::remove_file(&self.partial).map_err(|source| OutputError::Fs {
                path: self.partial.clone(),
                action: "removing the temporary file (its run is finished)".into(),
                source,
            })?;
        }
        // The temporary file's sidecar describes a file that no longer exists.
        let partial_sidecar = xdmf_path(&self.partial);
        if partial_sidecar.exists() {
            std::fs::remove_file(&partial_sidecar).map_err(|source| OutputError::Fs {
                path: partial_sidecar.clone(),
                action: "removing the sidecar of the temporary file".into(),
                source,
            })?;
        }
        if write_sidecar {
            crate::io::output_file::rename_onto_output(&sidecar_tmp, &sidecar)?;
        } else if self.force && sidecar.exists() {
            // A sidecar of an overwritten run would describe frames this file does not have.
            std::fs::remove_file(&sidecar).map_err(|source| OutputError::Fs {
                path: sidecar.clone(),
                action: "removing the stale XDMF sidecar".into(),
                source,
            })?;
        }
        Ok(self.final_path.clone())
    }
}

impl ResultWriter {
    /// Ends an unfinished run on purpose (an error, an interrupt): records `reason` in the root
    /// attribute `incomplete_reason`, flushes and closes. The file stays under its temporary name
    /// with `complete = false`; returns that path. (Dropping the writer does the same without a
    /// reason.)
    pub fn abandon(mut self, reason: &str) -> Result<PathBuf, OutputError> {
        let _writing = interrupt::critical_section();
        let path = self.partial.clone();
        set_str_attr(self.file(), "incomplete_reason", reason, &path)?;
        self.flush()?;
        self.frames = None;
        interrupt::unregister_open(self.open_id);
        let file = self.file.take().expect("open until finish or abandon");
        file.close().ctx(&path, || "closing the file".into())?;
        if self.staged.take().is_some() {
            rename_to(&creating_path(&self.final_path), &path)?;
        }
        Ok(path)
    }
}

impl Drop for ResultWriter {
    /// Not finished (an error or an interrupt): record the wall time, flush and close; the file
    /// stays under its temporary name with `complete = false`.
    fn drop(&mut self) {
        if self.file.is_some() {
            let _writing = interrupt::critical_section();
            let _ = self.flush();
            self.frames = None;
            interrupt::unregister_open(self.open_id);
            if let Some(file) = self.file.take() {
                let _ = file.close();
            }
            // Flushed: a new file or the finishing copy (a superset of the `.partial`) takes
            // the `.partial`'s name.
            if self.staged.take().is_some() {
                let _ = rename_to(&creating_path(&self.final_path), &self.partial);
            }
        }
    }
}

/// The scratch name a result file is made under until its header is on disk:
/// `"<final>.partial.partial"` (renamed to `"<final>.partial"` by [`ResultWriter::create`]; one
/// left by a kill in those first milliseconds holds no frame and is overwritten by the next run).
fn creating_path(final_path: &Path) -> PathBuf {
    partial_path(&partial_path(final_path))
}

fn rename_to(from: &Path, to: &Path) -> Result<(), OutputError> {
    std::fs::rename(from, to).map_err(|source| OutputError::Fs {
        path: from.to_path_buf(),
        action: format!("renaming it to {}", to.display()),
        source,
    })
}

/// The last component of `path` (the name sidecars reference, relative to themselves).
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn check_name(name: &str, what: &'static str, path: &Path) -> Result<(), OutputError> {
    let ok = !name.is_empty()
        && name != "."
        && name != ".."
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if ok {
        Ok(())
    } else {
        Err(OutputError::BadName {
            path: path.to_path_buf(),
            what,
            name: name.into(),
        })
    }
}

fn unicode(text: &str, path: &Path) -> Result<VarLenUnicode, OutputError> {
    // Only fails on interior NUL bytes, which HDF5 strings cannot hold.
    text.replace('\0', "\u{FFFD}")
        .parse::<VarLenUnicode>()
        .map_err(|e| OutputError::Hdf5 {
            path: path.to_path_buf(),
            action: "encoding a string".into(),
            source: ::hdf5::Error::from(e.to_string()),
        })
}

/// Creates or overwrites a scalar attribute.
pub(crate) fn set_attr<T: H5Type>(
    loc: &Location,
    name: &str,
    value: &T,
    path: &Path,
) -> Result<(), OutputError> {
    let attr = if loc
        .attr_names()
        .unwrap_or_default()
        .iter()
        .any(|a| a == name)
    {
        loc.attr(name)
    } else {
        loc.new_attr::<T>().create(name)
    }
    .ctx(path, || format!("creating attribute {name}"))?;
    attr.write_scalar(value)
        .ctx(path, || format!("writing attribute {name}"))
}

pub(crate) fn set_str_attr(
    loc: &Location,
    name: &str,
    value: &str,
    path: &Path,
) -> Result<(), OutputError> {
    set_attr(loc, name, &unicode(value, path)?, path)
}

fn write_string_dataset(
    group: &Group,
    name: &str,
    text: &str,
    path: &Path,
) -> Result<Dataset, OutputError> {
    let ds = group
        .new_dataset::<VarLenUnicode>()
        .create(name)
        .ctx(path, || format!("creating {}/{name}", group.name()))?;
    ds.write_scalar(&unicode(text, path)?)
        .ctx(path, || format!("writing {}/{name}", group.name()))?;
    Ok(ds)
}

/// Now as (seconds since the Unix epoch, ISO 8601 UTC text).
fn now_utc() -> (f64, String) {
    let since = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default();
    let secs = since.as_secs() as i64;
    (since.as_secs_f64(), iso8601_utc(secs))
}

/// Formats seconds since the Unix epoch as `YYYY-MM-DDTHH:MM:SSZ` (RFC 3339, UTC; the `time`
/// crate's calendar). A time outside its years -9999..9999 falls back to the epoch seconds.
pub(crate) fn iso8601_utc(secs: i64) -> String {
    time::OffsetDateTime::from_unix_timestamp(secs)
        .ok()
        .and_then(|t| {
            t.format(&time::format_description::well_known::Rfc3339)
                .ok()
        })
        .unwrap_or_else(|| format!("{secs} s since 1970-01-01T00:00:00Z"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso8601_matches_known_dates() {
        // References: `date -u -d @SECS +%FT%TZ`.
        assert_eq!(iso8601_utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(iso8601_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(iso8601_utc(1_798_761_599), "2026-12-31T23:59:59Z");
        assert_eq!(iso8601_utc(-1), "1969-12-31T23:59:59Z");
    }

    #[test]
    fn names_are_checked() {
        let p = Path::new("f.h5");
        assert!(check_name("twc_r", "dataset", p).is_ok());
        assert!(check_name("R-nor.2", "dataset", p).is_ok());
        for bad in ["", "..", "a/b", "a b", "é"] {
            assert!(check_name(bad, "dataset", p).is_err(), "{bad:?}");
        }
    }
}
