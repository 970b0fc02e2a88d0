"""Write the authors' force-sharing network (their public repository's WSL_1000_*.csv and
ZSL_1000_*.csv: 5 inputs, 1000 sigmoid units, no biases, 9 outputs) as a weight file of
flexgait's ForceNetwork: the planner's default network, shipped as
src/flexgait_supraspinal/flexgait_supraspinal/data/force_network_authors.npz (its provenance in
that folder's README; this script is how it was made and how to make it again).

    python tools/original_model/authors_network.py AUTHORS_REPO [OUT]   # OUT: the shipped file

AUTHORS_REPO: a clone or a bare git directory of github.com/Rachidramadan1990/FlexibleGait. The
conversion is exact algebra: sigmoid(z) = (1 + tanh(z / 2)) / 2, so
flexgait's tanh layer gets W1 = W / 2 and no bias, its output layer W2 = Z / 2 and b2 = Z's column
sums / 2; the authors scale the two angles by 1 / 3.0543 rad, flexgait's plain input map by 1 / L
over [-L, L], here L = 2 x 3.0543 rad, so their rows of W1 are doubled; torques by 1 / 960 N m as
flexgait's.
"""
from __future__ import annotations

import io
import pathlib
import subprocess
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
FILES = ("WSL_1000_Norm_Sigmoid_MSE_cont.csv", "ZSL_1000_Norm_Sigmoid_MSE_cont.csv")
AUTHORS_ANGLE_SCALE_RAD = 3.0543     # their input map: phi / 3.0543
TORQUE_SCALE_N_M = 960.0
SHIPPED = "src/flexgait_supraspinal/flexgait_supraspinal/data/force_network_authors.npz"


def read_authors_file(repo: pathlib.Path, name: str) -> np.ndarray:
    """A CSV of the authors' repository, from a clone (a file) or a bare git directory (git show)."""
    f = repo / name
    if f.is_file():
        return np.loadtxt(f, delimiter=",")
    out = subprocess.run(["git", "--git-dir", str(repo), "show", f"HEAD:{name}"], capture_output=True, timeout=60)
    if out.returncode:
        raise SystemExit(f"{repo}: no {name} (a clone or a bare git directory of the authors' repository expected)")
    return np.loadtxt(io.StringIO(out.stdout.decode()), delimiter=",")


def convert(W: np.ndarray, Z: np.ndarray, out: pathlib.Path) -> pathlib.Path:
    from flexgait_sim.params import load_model
    from flexgait_supraspinal.force_sharing import sagittal_fingerprint

    if W.shape != (5, 1000) or Z.shape != (1000, 9):
        raise SystemExit(f"unexpected shapes W {W.shape}, Z {Z.shape} (5 x 1000 and 1000 x 9 expected)")
    L = 2.0 * AUTHORS_ANGLE_SCALE_RAD
    W1 = W / 2.0
    W1[3:5] *= L / AUTHORS_ANGLE_SCALE_RAD
    out.parent.mkdir(parents=True, exist_ok=True)
    np.savez(out, W1=W1, b1=np.zeros(W.shape[1]), W2=Z / 2.0, b2=Z.sum(axis=0) / 2.0,
             muscles=np.array(["HFL", "GLU", "HAM", "RF", "VAS", "BFSH", "GAS", "SOL", "TA"]),
             tau_scale_nm=np.full((2, 3), TORQUE_SCALE_N_M), angle_lo_rad=np.array([-L, -L]),
             angle_hi_rad=np.array([L, L]), input_map=np.array("plain"),
             fingerprint=np.array(sagittal_fingerprint(load_model("human_3d"))))
    return out


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not 1 <= len(argv) <= 2:
        print(__doc__, file=sys.stderr)
        return 2
    repo = pathlib.Path(argv[0])
    out = pathlib.Path(argv[1]) if len(argv) > 1 else ROOT / SHIPPED
    W, Z = (read_authors_file(repo, n) for n in FILES)
    print(f"wrote {convert(W, Z, out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
