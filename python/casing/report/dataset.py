"""The whole grid as NetCDF, through xarray.

The file holds ``ManipulabilityGrid.to_xarray()`` (dims ``z, roll, pitch,
yaw``, angles in radians; variables ``lengths``, ``reachable``, ``singular``,
``trans_*`` and ``rot_*``) with a ``long_name`` on each variable and, as global
attributes, the casing version, the geometry (as TOML text) and the workspace
flags. It is written with the netCDF4 engine; xarray stores the boolean
``reachable`` and ``singular`` as int8 with ``dtype: bool`` and reads them back
as bool (``xarray.open_dataset``).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from casing import _casing
from casing.geometry import Geometry
from casing.grid import ManipulabilityGrid
from casing.report.workspace import Workspace

if TYPE_CHECKING:  # pragma: no cover
    import xarray

_PART = {"trans": "translational (J'_T)", "rot": "rotational (J'_R)"}
_FIELD = {
    "singular_values": "singular values σ1 ≥ σ2 ≥ σ3 of the weighted Jacobian",
    "volume": "ellipsoid volume Mev = (4π/3) σ1 σ2 σ3",
    "isotropy": "isotropy σ3/σ1",
    "volume_norm": "normalised volume Π",
    "isotropy_norm": "normalised isotropy Ω",
    "index": "combined index M = Π·Ω",
}
LONG_NAMES: dict[str, str] = {
    "lengths": "actuator lengths L1..L4",
    "reachable": "every actuator length within its stroke limits",
    "singular": "J_ω singular (measures are NaN)",
    **{f"{p}_{f}": f"{_PART[p]} {text}" for p in _PART for f, text in _FIELD.items()},
}


def report_dataset(
    grid: ManipulabilityGrid, geometry: Geometry, *, geometry_source: str, workspace: Workspace
) -> xarray.Dataset:
    """``grid.to_xarray()`` with long names and the report's global attributes."""
    ds = grid.to_xarray()
    for name, var in ds.data_vars.items():
        if name in LONG_NAMES:
            var.attrs["long_name"] = LONG_NAMES[str(name)]
    ds.attrs.update(
        {
            "casing_version": _casing.__version__,
            "geometry_source": geometry_source,
            "geometry_toml": geometry.to_toml(),
            "workspace_flags": workspace.flags(),
        }
    )
    return ds


def write_netcdf(ds: xarray.Dataset, path: Path) -> None:
    """Writes ``ds`` to ``path`` with the netCDF4 engine (overwriting it)."""
    ds.to_netcdf(path, mode="w", engine="netcdf4")
