"""flexgait render: offscreen frames of a known state, videos of recorded runs, bad input.

Expected pixel places come from projecting known world points through the rendered scene's
camera (FrameRenderer.project); expected world points come from the parameter file's segment
dimensions, derived in the comments.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import visual_fixtures as vf
from flexgait_bringup import cli
from flexgait_bringup.visual import VisualError, VisualWarning, gl
from flexgait_bringup.visual.errors import GLBackendError
from flexgait_bringup.visual.overlay import draw_text, overlay_lines
from flexgait_bringup.visual.renderer import FrameRenderer, StateSampler, frame_times
from flexgait_bringup.visual.run import BodyTimeline, load_run
from flexgait_sim.params import load_model

W, H = 320, 240
BODY_DIFF = 12.0     # mean |difference| (grey levels, 0-255) of a 3x3 patch where the body is drawn
SAME_DIFF = 2.0      # ... where it is not (the same scene rendered twice differs by ~0)


@pytest.fixture(scope="module")
def params():
    return load_model("human_3d")


@pytest.fixture(scope="module")
def renderers(params):
    out = {cam: FrameRenderer(params, W, H, cam, quality="fast") for cam in ("follow", "side", "front")}
    yield out
    for r in out.values():
        r.close()


def _patch(img, uv, r=1):
    u, v = int(round(uv[0])), int(round(uv[1]))
    assert r <= u < img.shape[1] - r and r <= v < img.shape[0] - r, f"point projects outside the frame: {uv}"
    return img[v - r:v + r + 1, u - r:u + r + 1].astype(float)


def _diff(a, b, uv) -> float:
    return float(np.abs(_patch(a, uv) - _patch(b, uv)).mean())


def _standing_points(p):
    """World points inside the standing body (standing_qpos: every hinge 0, trunk at z0).

    z0 = 0.35 (hip below the trunk reference) + 0.46 + 0.46 (thigh, shank) + 0.08 (ankle height)
    = 1.35 m; the hips are at y = +-0.10, z = z0 - 0.35 = 1.00, the knees at 0.54, the ankles
    at 0.08. The foot box spans heel_x -0.04 to ball_x 0.16, so its centre is at x = 0.06 and,
    between the sole (0) and the ankle, at z = 0.04.
    """
    seg = p.section("segments")
    z0 = -seg["trunk"]["hip_offset_m"][2] + seg["thigh"]["length_m"] + seg["shank"]["length_m"] \
        + seg["foot"]["ankle_height_m"]
    hy = seg["trunk"]["hip_offset_m"][1]
    fx = (seg["foot"]["heel_x_m"] + seg["foot"]["ball_x_m"]) / 2
    fz = seg["foot"]["ankle_height_m"] / 2
    hip = z0 + seg["trunk"]["hip_offset_m"][2]
    knee = hip - seg["thigh"]["length_m"]
    return {"trunk": (0.0, 0.0, z0), "thigh_r": (0.0, -hy, (hip + knee) / 2),
            "foot_l": (fx, hy, fz), "foot_r": (fx, -hy, fz)}


@pytest.mark.parametrize("camera, visible, away", [
    # follow looks along +y from -y: the right leg is in front of the left one, so the left foot
    # (behind the right foot at the same x and z) is not checked; 'away' is 1.2 m ahead of the
    # trunk at head height (sky or floor, never body)
    ("follow", ("trunk", "thigh_r", "foot_r"), (1.2, 0.0, 1.6)),
    # the model's tracking cameras sit 0.1 m above the trunk reference, 3.2 m away, with a 45 deg
    # vertical field of view: they see down to 1.45 - 3.2 tan 22.5 deg = 0.1 m, so the feet
    # (z = 0.04) are just out of the frame
    ("side", ("trunk", "thigh_r"), (1.2, 0.0, 1.6)),
    ("front", ("trunk", "thigh_r"), (0.0, 1.0, 1.6)),
])
def test_standing_body_is_drawn_where_it_projects(renderers, params, camera, visible, away):
    fr = renderers[camera]
    q = vf.standing_qpos(params)
    body = fr.render(q, decorations=False)
    empty = fr.render(q, body=False)       # the same scene and camera without the body's geoms
    pts = _standing_points(params)
    fr.render(q, decorations=False)         # project with the camera of the body render
    for name in visible:
        uv = fr.project([pts[name]])[0]
        assert _diff(body, empty, uv) > BODY_DIFF, f"{camera}: no body drawn at the {name} ({uv})"
    uv = fr.project([away])[0]
    assert _diff(body, empty, uv) < SAME_DIFF, f"{camera}: something drawn at {away}, away from the body"


def test_muscles_contacts_and_force_arrows_are_drawn(renderers, params):
    fr = renderers["follow"]
    q = vf.standing_qpos(params)
    seg = params.section("segments")
    hy = seg["trunk"]["hip_offset_m"][1]
    plain = fr.render(q, decorations=False)
    # right foot loaded with 800 N straight up: the arrow starts at the mean of the 4 touching
    # contact spheres, x = (heel_x + ball_x) / 2 = 0.06, y = -0.10, and ends 0.8 m up (1 m per
    # 1000 N); at z = 0.3 it is clear of the shank (radius 0.025 at x = 0). No muscles drawn.
    grf = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 800.0])
    arrow = fr.render(q, None, grf, [0, 1])
    uv = fr.project([(0.06, -hy, 0.3)])[0]
    px = _patch(arrow, uv).mean(axis=(0, 1))
    # yellow-orange (the arrow's rgba 1, 0.75, 0.05): red and green well above blue; the grey
    # floor and the blue-grey sky behind it have R, G <= B + 10
    assert px[0] > px[2] + 60 and px[1] > px[2] + 40, f"no yellow arrow at {uv}: {px}"
    assert _diff(arrow, plain, uv) > BODY_DIFF
    # the highlighted ball_out sphere of the right foot: x = ball_x = 0.16, y = -0.10 - 0.05 (outer
    # side), z = sphere radius; green only while the foot's contact flag is set
    ball = (seg["foot"]["ball_x_m"], -hy - seg["foot"]["ball_half_width_m"], 0.005)
    uv = fr.project([ball])[0]
    on = _patch(arrow, uv, r=0).ravel()
    off = _patch(fr.render(q, None, None, [0, 0]), uv, r=0).ravel()
    assert on[1] > on[0] + 40 and on[1] > on[2] + 40, f"contact sphere not green: {on}"
    assert not (off[1] > off[0] + 40 and off[1] > off[2] + 40), f"sphere green without contact: {off}"
    # TA_r runs in front of the right shank (moment-arm side, scene.py): red at activation 1,
    # blue at 0. Around the middle of its path (a line about 1 px wide here) some pixel must be
    # clearly red (R - B > 40) or blue (B - R > 40); the undecorated body there is grey.
    path = next(p for p in fr.decorator.paths if p.name == "TA_r")
    mid = fr.decorator.world_points(fr.data, path).mean(axis=0)
    uv = fr.project([mid])[0]
    grey = _patch(plain, uv, r=2).astype(int)
    assert np.abs(grey[..., 0] - grey[..., 2]).max() < 25
    for a, sign in ((1.0, 1), (0.0, -1)):
        act = np.zeros(22)
        act[fr.decorator.muscle_index["TA_r"]] = a
        px = _patch(fr.render(q, act, None, [0, 0]), uv, r=2).astype(int)
        assert (sign * (px[..., 0] - px[..., 2])).max() > 40, f"TA_r at activation {a} is not {'red' if a else 'blue'}"


def test_arrow_ends_at_the_force_tip(renderers, params):
    # the vertical arrow of 800 N reaches 0.8 m: drawn at 0.75 m, not at 0.85 m (above its head)
    fr = renderers["follow"]
    q = vf.standing_qpos(params)
    img = fr.render(q, None, np.array([0, 0, 0, 0, 0, 800.0]), [0, 1])
    plain = fr.render(q, decorations=False)
    hy = params.section("segments")["trunk"]["hip_offset_m"][1]
    below, above = fr.project([(0.06, -hy, 0.75), (0.06, -hy, 0.85)])
    assert _diff(img, plain, below) > BODY_DIFF
    assert _diff(img, plain, above) < SAME_DIFF


def test_sampler_interpolates_and_holds_contacts():
    from flexgait_sim import mjcf

    model = mjcf.build_model(load_model("human_3d"))
    nq = model.nq
    q0, q1 = np.zeros(nq), np.zeros(nq)
    q0[3] = 1.0                                   # identity
    q1[3:7] = -np.array([math.cos(math.pi / 4), 0, 0, math.sin(math.pi / 4)])  # 90 deg about z, sign flipped
    q1[7] = 1.0                                   # first hinge: 0 -> 1 rad
    body = BodyTimeline(t=np.array([0.0, 0.01]), qpos=np.stack([q0, q1]), qvel=np.zeros((2, model.nv)),
                        activation=np.array([[0.0] * 22, [1.0] * 22]), grf=np.array([[0.0] * 6, [100.0] * 6]),
                        contact=np.array([[True, False], [False, True]]), sample_period_s=0.01, layout_id="",
                        model_digest="")
    s = StateSampler(body, model).at(0.0025)
    # a quarter of the way: hinge 0.25 rad, activation 0.25, force 25 N; contacts of the sample
    # at or before t (the first)
    assert s["qpos"][7] == pytest.approx(0.25)
    assert s["activation"][0] == pytest.approx(0.25) and s["grf"][5] == pytest.approx(25.0)
    assert list(s["contact"]) == [True, False]
    # q1 is -q(90 deg): aligned to +q(90 deg), the normalized blend of identity and 90 deg at
    # w = 1/2 is the 45 deg rotation (cos 22.5 deg, 0, 0, sin 22.5 deg)
    mid = StateSampler(body, model).at(0.005)["qpos"][3:7]
    assert mid == pytest.approx([math.cos(math.pi / 8), 0, 0, math.sin(math.pi / 8)], abs=1e-12)
    # outside the recording: the first / last sample
    assert StateSampler(body, model).at(-1.0)["qpos"][7] == 0.0
    assert StateSampler(body, model).at(5.0)["qpos"][7] == 1.0


def test_frame_times():
    # [0, 2) at 30 fps: i / 30 < 2 for i = 0..59 -> 60 frames, the last at 59/30 s
    t = frame_times(0.0, 2.0, 30)
    assert len(t) == 60 and t[-1] == pytest.approx(59 / 30)
    # [0.01, 2.0): i / 30 < 1.99 for i = 0..59 (59/30 = 1.967) -> 60 frames
    assert len(frame_times(0.01, 2.0, 30)) == 60
    # shorter than one frame period still shows its first instant
    assert len(frame_times(0.0, 0.01, 30)) == 1


def test_overlay_text_and_box(params):
    explicit = {"target_cadence_steps_per_min": math.nan, "target_step_length_m": math.nan, "source": "default"}
    target = {"target_cadence_steps_per_min": 110.0, "target_step_length_m": 0.75, "source": "library:x"}
    step = {"cadence_steps_per_min": 104.25, "step_length_m": 0.7123}
    assert overlay_lines(1.234, explicit, None) == ["t =   1.23 s", "command: explicit (default)",
                                                      "last step: none yet"]
    assert overlay_lines(2.0, target, step)[1:] == ["command: 110.0 steps/min, 0.750 m",
                                                    "last step: 104.2 steps/min, 0.712 m"]
    frame = np.full((H, W, 3), 200, np.uint8)
    out = draw_text(frame, overlay_lines(1.0, target, step))
    # the box sits in the top-left corner; the bottom-right quarter of the frame is untouched
    assert (out[H // 2:, W // 2:] == 200).all()
    assert (out[:H // 8, :W // 8] != 200).any()


# ------------------------------------------------------------------------------------ videos
@pytest.fixture(scope="module")
def two_second_bag(tmp_path_factory):
    # body state every 10 ms from t = 0 to 1.99 s: the recording covers [0, 2.0) s
    return vf.record_synthetic(tmp_path_factory.mktemp("bags"), "two_s", duration_s=2.0)


def _count_frames(path):
    import imageio.v2 as iio

    with iio.get_reader(str(path)) as r:
        meta = r.get_meta_data()
        return sum(1 for _ in r), meta


def test_two_second_bag_renders_to_60_frames(two_second_bag, tmp_path, capsys):
    out = tmp_path / "two.mp4"
    assert cli.main(["render", str(two_second_bag), "--out", str(out), "--fps", "30", "--width", "96",
                     "--height", "64", "--fast", "--quiet"]) == 0
    n, meta = _count_frames(out)
    # [0, 2.0) s at 30 fps: 60 frames (frame_times); +-1 for the container's rounding
    assert abs(n - 60) <= 1
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p") and meta["size"] == (96, 64)
    gif = tmp_path / "two.gif"
    assert cli.main(["render", str(two_second_bag), "--out", str(gif), "--fps", "10", "--width", "64",
                     "--height", "48", "--fast", "--quiet", "--from", "0.5", "--to", "1.5"]) == 0
    import imageio.v3 as iio

    # [0.5, 1.5) s at 10 fps: frames at 0.5, 0.6, ..., 1.4 -> 10
    assert iio.imread(gif, index=None).shape == (10, 48, 64, 3)


def test_default_output_is_next_to_the_bag(two_second_bag):
    from flexgait_bringup.visual import render_bag

    out = render_bag(two_second_bag, fps=5, width=64, height=48, quality="fast", t_to=0.4)
    # <bag>/<run-id>.mp4; [0, 0.4) at 5 fps: 2 frames
    assert out == two_second_bag / "two_s.mp4"
    assert _count_frames(out)[0] == 2


@pytest.fixture(scope="module")
def walk_bag(tmp_path_factory):
    return vf.record_walk(tmp_path_factory.mktemp("walk"), duration_s=2.0)


def test_recorded_walk_renders_every_sample_interval(walk_bag, tmp_path):
    run = load_run(walk_bag)
    span = run.body.t_end - run.body.t[0]
    out = tmp_path / "walk.mp4"
    assert cli.main(["render", str(walk_bag), "--out", str(out), "--fps", "20", "--width", "96", "--height", "64",
                     "--fast", "--quiet"]) == 0
    # the recording covers [t0, t_end): ceil(span * 20) frames (the run may fall before 2 s)
    assert abs(_count_frames(out)[0] - math.ceil(span * 20 - 1e-6)) <= 1


def test_the_bags_own_model_is_rendered(tmp_path):
    # a model file with 0.6 m thighs: the replayed shank hangs 0.6 m below the hip, not 0.46 m
    import yaml

    default = load_model("human_3d")
    raw = yaml.safe_load(default.path.read_text())
    raw["segments"]["thigh"]["length_m"] = 0.6
    f = tmp_path / "long_thigh.yaml"
    f.write_text(yaml.safe_dump(raw))
    bag = vf.record_synthetic(tmp_path / "bags", "long", duration_s=0.2, params=load_model(f))
    run = load_run(bag)
    assert run.params.section("segments")["thigh"]["length_m"] == 0.6 and not run.warnings
    fr = FrameRenderer(run.params, 64, 48, quality="fast")
    try:
        assert fr.model.body("shank_l").pos[2] == pytest.approx(-0.6)
    finally:
        fr.close()


def test_bag_without_model_text_warns_and_uses_the_default(tmp_path):
    bag = vf.record_synthetic(tmp_path, "nomodel", duration_s=0.2, with_model=False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = load_run(bag)
    msgs = [str(w.message) for w in caught if issubclass(w.category, VisualWarning)]
    assert msgs and "no model parameter text" in msgs[0] and "default" in msgs[0]
    assert run.params.name == load_model("human_3d").name


# ------------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize("args, expected", [
    (["--from", "5"], "--from 5 s is outside the recording"),
    (["--to", "9"], "--to 9 s is outside the recording"),
    (["--from", "1.5", "--to", "1.0"], "must be later than --from"),
    (["--out", "x.avi"], "format .avi is not supported"),
    (["--width", "97"], "even width and height"),
    (["--fps", "0"], "fps 0.0 is not allowed"),
])
def test_bad_arguments_are_refused(two_second_bag, tmp_path, capsys, args, expected):
    argv = ["render", str(two_second_bag), "--fast", "--quiet", "--width", "64", "--height", "48"]
    if "--out" not in args:
        argv += ["--out", str(tmp_path / "x.mp4")]
    if "--out" in args:
        args = ["--out", str(tmp_path / args[1])]
    assert cli.main(argv + args) == 2
    err = capsys.readouterr().err
    assert expected in err
    if "--from" in args or "--to" in args:
        assert "0.000 s to 2.000 s" in err    # the allowed range is named


def test_bag_without_body_state_is_refused(tmp_path, capsys):
    bag = vf.record_synthetic(tmp_path, "nobody", duration_s=0.5, with_body=False)
    assert cli.main(["render", str(bag), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "no /body_state messages" in err and "/gait/events" in err


def test_missing_gl_library_names_what_to_install(monkeypatch, two_second_bag, capsys):
    monkeypatch.setattr(gl, "_loads", lambda names: False)   # as if libEGL / libOSMesa were absent
    for backend, install in (("egl", "apt-get install libegl1 libgl1-mesa-dri"),
                             ("osmesa", "apt-get install libosmesa6")):
        monkeypatch.setenv("MUJOCO_GL", backend)
        assert cli.main(["render", str(two_second_bag), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert f"MUJOCO_GL={backend}" in err and install in err
    with pytest.raises(GLBackendError, match="needs a display"):
        gl.check_backend({"MUJOCO_GL": ""})            # GLFW without DISPLAY
    with pytest.raises(GLBackendError, match="not a backend MuJoCo knows"):
        gl.check_backend({"MUJOCO_GL": "vulkan"})


def test_context_failure_is_reported_with_the_backend(monkeypatch, params):
    import mujoco

    def fail(*a, **k):
        raise mujoco.FatalError("gladLoadGL error")

    monkeypatch.setattr(mujoco, "Renderer", fail)
    with pytest.raises(GLBackendError, match="could not open an offscreen OpenGL context.*gladLoadGL"):
        FrameRenderer(params, 64, 48)


def test_unknown_camera_is_refused(params):
    with pytest.raises(VisualError, match="not one of follow, side, front"):
        FrameRenderer(params, 64, 48, camera="top")
