"""The files a report writes, with what each holds."""

from __future__ import annotations

from dataclasses import dataclass

from casing.manipulability import Part


@dataclass(frozen=True)
class MapSpec:
    """One map of the paper's Fig. 2.

    Attributes
    ----------
    file : str
        PNG file name in the report folder.
    panel : str
        The paper's panel letter.
    part : {"trans", "rot"}
        M_T or M_R.
    tilt : {"roll", "pitch"}
        The map's vertical axis; the other tilt angle is held at 0 (the grid
        value nearest to it). The horizontal axis is yaw.
    """

    file: str
    panel: str
    part: str
    tilt: str

    @property
    def held(self) -> str:
        """The tilt angle held at 0."""
        return "pitch" if self.tilt == "roll" else "roll"


#: Fig. 2 of the paper: M_R (a, b) and M_T (c, d); roll × yaw at pitch 0 (a, c),
#: pitch × yaw at roll 0 (b, d).
MAPS: tuple[MapSpec, ...] = (
    MapSpec("fig2a_rot_roll_yaw.png", "a", "rot", "roll"),
    MapSpec("fig2b_rot_pitch_yaw.png", "b", "rot", "pitch"),
    MapSpec("fig2c_trans_roll_yaw.png", "c", "trans", "roll"),
    MapSpec("fig2d_trans_pitch_yaw.png", "d", "trans", "pitch"),
)

#: Which actuator's stroke limit binds, with the margin (roll × yaw, pitch × yaw).
STROKE_PNG = "stroke_limits.png"

#: Ellipsoid pictures, one per part: at the neutral, best and worst pose of that part.
ELLIPSOIDS: dict[Part, str] = {"trans": "ellipsoids_trans.png", "rot": "ellipsoids_rot.png"}

#: With ``--l5``: pitch range, GCI and mean M_R over l5 (``casing.report.l5``).
L5_PNG = "l5_pitch.png"

SUMMARY_JSON = "summary.json"
SUMMARY_MD = "summary.md"
GRID_NC = "grid.nc"
GEOMETRY_TOML = "geometry.toml"
#: The whole report as one interactive, self-contained page (``casing.report.html``).
REPORT_HTML = "report.html"

#: Every file of a report, with a one-line description.
FILES: dict[str, str] = {
    **{
        m.file: f"Fig. 2({m.panel}): {'M_R' if m.part == 'rot' else 'M_T'} over "
        f"{m.tilt} × yaw at {m.held} 0"
        for m in MAPS
    },
    STROKE_PNG: "which actuator's stroke limit binds, with the margin's contours (mm), over "
    "roll × yaw and pitch × yaw",
    ELLIPSOIDS["trans"]: "translational ellipsoids (J'_T) at the neutral, best and worst M_T pose",
    ELLIPSOIDS["rot"]: "rotational ellipsoids (J'_R) at the neutral, best and worst M_R pose",
    SUMMARY_JSON: "the summary, machine-readable",
    SUMMARY_MD: "the summary, human-readable",
    GRID_NC: "the whole grid (every field) as NetCDF, dims (z, roll, pitch, yaw), radians",
    GEOMETRY_TOML: "the geometry used (casing report --geometry reads it back)",
    REPORT_HTML: "the whole report as one interactive page for a browser (no network): maps of "
    "any field over any two axes with sliders for the others, hover readouts, the summary",
}

#: The files ``--l5`` adds, with a one-line description.
L5_FILES: dict[str, str] = {
    L5_PNG: "reachable pitch range (roll = yaw = 0), GCI and mean M_R over l5 at the neutral "
    "height, mid-stroke marked",
}
