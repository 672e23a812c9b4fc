//! Studies on top of the dynamics: spatial and temporal convergence and work precision
//! ([`convergence`]), the flow around a Stokeslet run ([`flow`]), the frequency response ([`response`]), parameter sweeps over any scene keys
//! ([`crate::scene::sweep_spec`] the file and its points, [`sweep_run`] running them in
//! parallel, [`crate::results::sweep`] the HDF5/CSV table and shard merging, [`sweep_plot`] the
//! figures), and the
//! seed's two experiments built on runs of a scene: [`track`] (closed-loop path following, Fig. 9)
//! and [`mill`] (two swimmers turning a beam, Fig. S5).
pub mod convergence;
pub mod flow;
pub mod mill;
pub mod response;
pub mod sweep_plot;
pub mod sweep_run;
pub mod track;
