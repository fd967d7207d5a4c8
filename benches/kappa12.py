"""σ1/σ2 of the weighted Jacobians over the default workspace: how often
a route to the singular values without Jacobi sweeps (σ1, σ2 from the Gram
matrix's eigenvalues, σ3 from the volume; accurate where σ1 < 4 σ2) would
still need the Jacobi SVD (BENCHMARKS.md, issue 24).

    python benches/kappa12.py
"""

from __future__ import annotations

import numpy as np

import casing


def main() -> None:
    g = casing.manipulability_grid(casing.Geometry.default())
    print(f"default workspace: {g.trans.isotropy.size:,} poses")
    head = " ".join(f"{h:>7s}" for h in ("min", "median", "p99", "p99.9", "max"))
    print(f"  {'part':6s} {head}  >2   >3   >4")
    for part in ("trans", "rot"):
        s = getattr(g, part).singular_values.reshape(-1, 3)
        k = s[:, 0] / s[:, 1]
        k = k[np.isfinite(k)]
        q = np.quantile(k, [0.0, 0.5, 0.99, 0.999, 1.0])
        above = [int((k > t).sum()) for t in (2, 3, 4)]
        print(
            f"  {part:6s} "
            + " ".join(f"{x:7.3f}" for x in q)
            + "  "
            + " ".join(f"{a:4d}" for a in above)
        )


if __name__ == "__main__":
    main()
