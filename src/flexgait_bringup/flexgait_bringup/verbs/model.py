"""``flexgait model``: inspect the model generated from a parameter file."""
from __future__ import annotations


def add_arguments(p) -> None:
    p.add_argument("action", choices=["mjcf", "muscles", "joints", "info"], help="what to print")
    p.add_argument("--model", default="human_3d", help="model name or parameter-file path")
    p.add_argument("--sagittal", action="store_true", help="the sagittal-plane variant")


def main(args) -> int:
    from flexgait_sim import mjcf
    from flexgait_common.layout import Layout
    from flexgait_sim.params import ModelFileError, load_model

    try:
        p = load_model(args.model, sagittal=args.sagittal)
    except ModelFileError as exc:
        print(f"flexgait model: {exc}")
        return 2
    lay = Layout.from_params(p)
    if args.action == "mjcf":
        print(mjcf.build_mjcf(p))
    elif args.action == "muscles":
        for i, n in enumerate(lay.muscles):
            print(i, n)
    elif args.action == "joints":
        for i, n in enumerate(lay.joints):
            print(i, n)
    else:
        m = mjcf.build_model(p)
        print(f"model {p.name} ({p.path}), digest {p.digest()}, layout {lay.layout_id}")
        print(f"  {lay.n_muscles} muscles, {lay.n_joints} actuated joints, nq={m.nq}, nv={m.nv}, "
              f"mass={sum(m.body_mass):.2f} kg, timestep={m.opt.timestep} s")
    return 0
