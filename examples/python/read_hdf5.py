"""Reading a magsheet result file: with magsheet.load (h5py only, no compiled extension
needed), with plain h5py, and its frames with xarray (when installed).

    python examples/python/read_hdf5.py [FILE.h5]      (default: run.h5 of run_and_plot.py)
"""
import sys

import h5py
import numpy as np

import magsheet

path = sys.argv[1] if len(sys.argv) > 1 else "run.h5"
result = magsheet.load(path)
print(result)
print(f"scene {result.provenance['scene_origin']}, magsheet {result.provenance['program_version']}")
if isinstance(result, magsheet.Run):
    print(f"{len(result.time)} frames, t = {result.time[0]:.4f} .. {result.time[-1]:.4f} s, "
          f"{len(result.s)} nodes over {result.s[-1] * 1e3:.2f} mm")
    if result.complete:
        print(f"swim speed {result.swim_speed * 1e3:+.4f} mm/s, R_nor {result.twc['R_nor']:.4f}")
    # Vertical extent of each frame (the sheet stays nearly level on water).
    w = result.z - result.z.mean(axis=1, keepdims=True)
    print(f"largest vertical extent of a frame {np.ptp(w, axis=1).max() * 1e6:.1f} um")

# The same data with h5py alone (layout: docs/hdf5.md).
with h5py.File(path) as f:
    print("root:", {k: f.attrs[k] for k in ("format", "run_kind", "complete")})
    print("frames/x", f["frames/x"].shape, f["frames/x"].attrs["units"])

# The frames as a labelled xarray Dataset, through the file's HDF5 dimension scales (the extra
# magsheet[xarray]: xarray and h5netcdf).
try:
    import xarray as xr
except ImportError:
    print('(pip install "magsheet[xarray]" for the xarray view of the frames)')
else:
    with xr.open_dataset(path, group="frames", engine="h5netcdf") as frames:
        print("xarray: frames/x dims", frames["x"].dims, "units", frames["x"].attrs["units"])
