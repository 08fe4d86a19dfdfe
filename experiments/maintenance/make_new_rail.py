"""Write new_rail.csv: the profile of a re-laid port top rail over 11.8-16 m (synthetic).

The replacement what-if of maintenance.toml lays a new rail over port_top segments 6 and 7
(12-16 m, the bundled rails' worst portion). Its profile is made up with the generator of the
bundled rails (data/rails/README.md): the FRA class 6 PSD shape scaled by 0.005 (a quarter of
the bundled port_top's 0.02: half its amplitude), wavelengths 0.25-32 m, seed 15, every 0.01 m,
without the bundled set's envelope (x1.6 at 16 m), joints or dip: a new, machined rail.
Run from the repository root:

    python experiments/maintenance/make_new_rail.py
"""

from pathlib import Path

import numpy as np

from rpvuq.excitation.correlated_rails import generate_rail_set
from rpvuq.excitation.psd_models import fra_psd
from rpvuq.excitation.rail_profiles import write_rail_csv

HERE = Path(__file__).resolve().parent


def main() -> None:
    rails = generate_rail_set(
        fra_psd(6, scale=0.005),
        None,
        rails=("port_top",),
        rng=np.random.default_rng(15),
        spacing=0.01,
    )
    x = np.round(np.arange(1180, 1601) * 0.01, 2)  # 11.8 ... 16.0 m
    z = rails.evaluate("port_top", x)[0]
    write_rail_csv(HERE / "new_rail.csv", x, {"port_top": z})
    print(f"new_rail.csv: {x.size} stations, port_top RMS {1e3 * np.sqrt(np.mean(z * z)):.3f} mm")


if __name__ == "__main__":
    main()
