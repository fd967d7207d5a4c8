"""The whole grid as NetCDF, through xarray.

The file holds ``ManipulabilityGrid.to_xarray()`` (dims ``z, roll, pitch,
yaw``, angles in radians; variables ``lengths``, ``reachable``,
``singular``, ``trans_*`` and ``rot_*``, each with ``units`` and
``long_name``; CF ``Conventions``, the options and the geometry as global
attributes) and the report's own attributes: the geometry's source and the
workspace flags. It is written with the netCDF4 engine, every variable
compressed (zlib level ``COMPLEVEL`` with the shuffle filter). The flags
``reachable`` and ``singular`` are stored as int8 0/1 with the CF flag
attributes (``flag_values = [0, 1]``, ``flag_meanings = "false true"``),
which any netCDF reader can interpret, and xarray reads them back as bool.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from casing.grid import ManipulabilityGrid
from casing.report.workspace import Workspace

if TYPE_CHECKING:  # pragma: no cover
    import xarray

#: zlib level of every variable of ``grid.nc`` (1 to 9): measured, level 1
#: is within a few per cent of 9's size at a fraction of its time.
COMPLEVEL = 1


def report_dataset(
    grid: ManipulabilityGrid, *, geometry_source: str, workspace: Workspace
) -> xarray.Dataset:
    """``grid.to_xarray()`` with the report's global attributes."""
    ds = grid.to_xarray()
    ds.attrs.update({"geometry_source": geometry_source, "workspace_flags": workspace.flags()})
    return ds


def write_netcdf(ds: xarray.Dataset, path: Path) -> None:
    """Writes ``ds`` to ``path`` with the netCDF4 engine (overwriting it),
    every variable compressed."""
    encoding = {
        name: {"zlib": True, "complevel": COMPLEVEL, "shuffle": True}
        for name in ds.variables
        if ds[name].dtype.kind != "U"
    }
    ds.to_netcdf(path, mode="w", engine="netcdf4", encoding=encoding)
