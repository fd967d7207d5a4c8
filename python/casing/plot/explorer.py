"""Interactive maps of a grid, in one self-contained HTML page.

``explore(grid)`` returns an :class:`Explorer`: the page as a string, shown
in Jupyter (inside an ``iframe``) and written by ``.save(path)``. The page
shows the maps of any field of the grid (M_R, M_T, the ellipsoid volumes,
the isotropies, σ3 in m/s and rad/s, the least stroke margin and the
binding actuator, the best l5) over any two of its axes, with a slider for
every other axis (l5 too, on a grid with an l5 axis); poses outside a
stroke limit are hatched grey and singular poses red, as in the report's
PNG maps; hovering a cell shows its value with its unit and the pose in
degrees and metres (the readout under the maps keeps the last cell); the
colour scale is the field's range over the whole grid (``"grid"``, so
slices compare) or each map's own range (``"slice"``). A mapping of labels
to grids (of the same axes) shows their maps side by side on one colour
scale; ``explore(sweep)`` of a ``casing.DesignSweep`` gives the design
study's page (``casing.plot.explore_design``).

The page needs no network and no server: Bokeh's JavaScript and every
number are inside it. The grid is stored quantised to 16 bits per field
and pose (``casing.plot.explore_data``: within 1/131,068 of each field's
range of the grid's value) and gzipped: the default workspace's page
(123,039 poses) takes about 4.5 MB, a 10⁶-pose grid's about 24 MB, and
at most 35 MB whatever its values (``casing.plot.page.page_bytes``). A page
that could exceed ``max_bytes`` (default ``MAX_PAGE_BYTES``, 64 MB, beyond
which a browser is slow to open it, if it can) is refused with
:class:`PageTooLarge` before anything is packed.

Needs bokeh (``pip install "casing[report]"``), imported only when a page is
built.
"""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from casing.grid import REDUCTIONS, ManipulabilityGrid
from casing.plot.explore_data import page_field_count
from casing.plot.page import (
    MAX_PAGE_BYTES,
    Explorer,
    PageTooLarge,
    check_page,
    number_cell,
    readout_block,
    render_page,
)

if TYPE_CHECKING:  # pragma: no cover
    from casing.design import DesignSweep

__all__ = ["MAX_PAGE_BYTES", "Explorer", "PageTooLarge", "explore"]


def _reductions_table(grid: ManipulabilityGrid) -> str:
    s = grid.summary()
    rows = "".join(
        f"<tr><th>{html.escape(name)}</th>{number_cell(name, float(s[name]))}</tr>"
        for name in REDUCTIONS
    )
    return f'<h2>Summary</h2><table class="casing" id="casing-summary">{rows}</table>'


def explore(
    data: ManipulabilityGrid | Mapping[str, ManipulabilityGrid] | DesignSweep,
    *,
    fields: Sequence[str] | None = None,
    field: str | None = None,
    x: str = "yaw",
    y: str = "roll",
    at: Mapping[str, float] | None = None,
    scale: str = "grid",
    title: str | None = None,
    max_bytes: int | None = MAX_PAGE_BYTES,
    objective: str = "rot.gci",
    constraints: Mapping[str, float] | None = None,
) -> Explorer:
    """The interactive page of a grid, of grids side by side, or of a design sweep.

    Parameters
    ----------
    data : ManipulabilityGrid, mapping of str to ManipulabilityGrid, or DesignSweep
        A grid; several grids of the same axes, by label (shown side by
        side); or a ``casing.design_sweep`` result (the design page of
        ``casing.plot.explore_design``, which computes the base and best
        designs' grids over the sweep's workspace).
    fields : sequence of str, optional
        The fields to offer (default every one the grid has, of
        ``casing.plot.explore_data.FIELD_KEYS``).
    field : str, optional
        The field shown first (default the first, M_R).
    x, y : str
        The map's horizontal and vertical axes first shown (``z``, ``roll``,
        ``pitch``, ``yaw``, ``l5``).
    at : dict, optional
        Where the sliders start (m, rad; nearest grid value); default the
        neutral pose, and the middle of an l5 axis.
    scale : {"grid", "slice"}
        The colour scale first chosen (the page can switch it).
    title : str, optional
        The page's title.
    max_bytes : int or None
        Refuse a page that could be larger (None: no limit).
    objective, constraints
        For a design sweep: the reduction maximised and the lower bounds on
        reductions (``casing.optimize_geometry``'s).

    Returns
    -------
    Explorer

    Raises
    ------
    PageTooLarge
        The page could be larger than ``max_bytes``.
    ValueError
        An unknown field or axis, ``x == y``, a bad ``scale``, grids of
        different axes.
    TypeError
        ``data`` is none of the above.
    """
    if not isinstance(data, (ManipulabilityGrid, Mapping)):
        from casing.design import DesignSweep
        from casing.plot.explore_design import design_page

        if isinstance(data, DesignSweep):
            return design_page(
                data,
                objective=objective,
                constraints=constraints or {},
                scale=scale,
                title=title,
                max_bytes=max_bytes,
            )
        raise TypeError(
            "data must be a ManipulabilityGrid, a mapping of labels to grids or a "
            f"DesignSweep, got {type(data).__name__}"
        )
    panels = {"grid": data} if isinstance(data, ManipulabilityGrid) else dict(data)
    grids = list(panels.values())
    if grids and all(isinstance(g, ManipulabilityGrid) for g in grids):
        thin = "explore a grid of fewer poses (fewer values on its largest axes)"
        with_capability = any(g.capability for g in grids)
        n_fields = page_field_count(with_capability) if fields is None else len(fields)
        check_page(int(np.prod(grids[0].shape)), n_fields, len(grids), max_bytes, thin)
    from casing.plot.explore_view import map_view

    view = map_view(panels, fields=fields, x=x, y=y, at=at, scale=scale, field=field)
    name = title or "casing: manipulability explorer"
    blocks: list[Any] = [view.layout, readout_block()]
    if len(grids) == 1:
        blocks.append(_reductions_table(grids[0]))
    return Explorer(render_page(name, blocks, [view.callback]), name)
