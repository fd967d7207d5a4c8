"""The whole grid as NetCDF, through xarray.

The file holds ``ManipulabilityGrid.to_xarray()`` (dims ``z, roll, pitch,
yaw``, angles in radians; variables ``lengths``, ``reachable``,
``singular``, ``trans_*`` and ``rot_*``, each with ``units`` and
``long_name``; CF ``Conventions``, the options and the geometry as global
attributes) and the report's own attributes: the geometry's source and the
workspace flags. It is written with the netCDF4 engine, every variable
compressed (zlib level ``COMPLEVEL`` with the shuffle filter, in chunks of
one z slab, with a small chunk cache). The flags
``reachable`` and ``singular`` are stored as int8 0/1 with the CF flag
attributes (``flag_values = [0, 1]``, ``flag_meanings = "false true"``),
which any netCDF reader can interpret, and xarray reads them back as bool.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from casing.grid import ManipulabilityGrid
from casing.report.workspace import Workspace

if TYPE_CHECKING:  # pragma: no cover
    import xarray

#: zlib level of every variable of ``grid.nc`` (1 to 9). Measured on the
#: 0.92 M-pose workspace of the README (BENCHMARKS.md): level 1 with the
#: shuffle filter writes 158 MB as 116 MB; higher levels gain under 1 %.
COMPLEVEL = 1

#: The HDF5 chunk cache while ``grid.nc`` is written (bytes): with netCDF's
#: default, every compressed variable keeps its own cache, some 150 MB more
#: at peak for that workspace; 4 MB keeps the peak within a few tens.
CHUNK_CACHE_BYTES = 4 << 20


def report_dataset(
    grid: ManipulabilityGrid, *, geometry_source: str, workspace: Workspace
) -> xarray.Dataset:
    """``grid.to_xarray()`` with the report's global attributes."""
    ds = grid.to_xarray()
    ds.attrs.update({"geometry_source": geometry_source, "workspace_flags": workspace.flags()})
    return ds


def encoding(ds: xarray.Dataset) -> dict[str, dict[str, Any]]:
    """Compression for every numeric variable, in chunks of one slab of the
    first grid axis (one value of z) for the grid's arrays."""
    out: dict[str, dict[str, Any]] = {}
    for name, var in ds.variables.items():
        if var.dtype.kind == "U":
            continue
        enc: dict[str, Any] = {"zlib": True, "complevel": COMPLEVEL, "shuffle": True}
        if var.ndim >= 4:
            enc["chunksizes"] = (1, *var.shape[1:])
        out[str(name)] = enc
    return out


def write_netcdf(ds: xarray.Dataset, path: Path) -> None:
    """Writes ``ds`` to ``path`` with the netCDF4 engine (overwriting it),
    every variable compressed (module docs)."""
    import netCDF4

    cache = netCDF4.get_chunk_cache()
    netCDF4.set_chunk_cache(size=CHUNK_CACHE_BYTES)
    try:
        ds.to_netcdf(path, mode="w", engine="netcdf4", encoding=encoding(ds))
    finally:
        netCDF4.set_chunk_cache(*cache)
