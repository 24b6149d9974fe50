# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Key frames of a run as one PNG strip, rendered offscreen by MuJoCo from the simulator's truth.

The frames show the true configuration (waist pose of ``sim/ground_truth`` and the encoders,
a :class:`~footstep_planner.sim.truth_judge.TruthSeries`), drawn with the URDF's visual
boxes on a model built only for drawing (no physics). Offscreen rendering needs an OpenGL
without a display: ``MUJOCO_GL=egl`` (the default set here when ``MUJOCO_GL`` is unset) or
``osmesa``. MuJoCo reads the variable when it is first imported, so :func:`prefer_offscreen`
must run before that. When rendering cannot work, :func:`write_strip` says why in its report
(``status`` ``'unavailable'``) and never raises.
"""
from __future__ import annotations

import os
from pathlib import Path

import hrp3l_description as hrp
import numpy as np

#: frames after the push (s); plus one before it and the last sample
KEY_OFFSETS_S = (0.1, 0.3, 0.6, 1.0, 2.0)
SIZE_PX = (320, 240)   # width, height of one frame


def prefer_offscreen() -> str:
    """Set ``MUJOCO_GL`` to ``egl`` unless the environment chose one; return the value used."""
    return os.environ.setdefault('MUJOCO_GL', 'egl')


def key_indices(t, push_at_s: float) -> list:
    """Return the sample indices of the key frames: before the push, after it, the last."""
    t = np.asarray(t, dtype=float)
    wanted = [push_at_s - 0.2] + [push_at_s + d for d in KEY_OFFSETS_S]
    out = sorted({int(np.argmin(np.abs(t - w))) for w in wanted if t[0] <= w <= t[-1]}
                 | {t.size - 1})
    return out


def render_model():
    """Return a MuJoCo model of the URDF's visual boxes, a free waist, a floor and a light."""
    import mujoco
    text = hrp.urdf_path().read_text()
    head = '<robot name="hrp3l_jsk">'
    spec = mujoco.MjSpec.from_string(text.replace(
        head, head + '<mujoco><compiler fusestatic="false" discardvisual="false"/></mujoco>', 1))
    spec.body(hrp.BASE_LINK).add_freejoint().name = 'root'
    floor = spec.worldbody.add_geom()
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [5.0, 5.0, 0.1]
    floor.rgba = [0.75, 0.8, 0.85, 1.0]
    light = spec.worldbody.add_light()
    light.pos = [0.0, -2.0, 3.0]     # on the camera's side (-y)
    light.dir = [0.0, 0.5, -1.0]
    return spec.compile()


def _render(series, indices) -> list:
    """Render the frames of ``indices`` (list of (H, W, 3) uint8 images)."""
    from footstep_planner.bridge.drivers.mujoco.model import joint_qpos_addresses
    import mujoco
    model = render_model()
    data = mujoco.MjData(model)
    joints = joint_qpos_addresses(model)
    renderer = mujoco.Renderer(model, SIZE_PX[1], SIZE_PX[0])
    camera = mujoco.MjvCamera()
    # from the robot's right (-y): forward (+x) is to the right of the image (checked
    # with a marker at +x)
    camera.distance, camera.azimuth, camera.elevation = 2.6, 90.0, -12.0
    images = []
    try:
        for k in indices:
            x, y, z, w = series.quat_xyzw[k]
            data.qpos[0:3] = series.position[k]
            data.qpos[3:7] = (w, x, y, z)
            data.qpos[joints] = series.joints[k]
            mujoco.mj_forward(model, data)
            camera.lookat[:] = (series.position[k][0], series.position[k][1], 0.45)
            renderer.update_scene(data, camera)
            images.append(renderer.render().copy())
    finally:
        renderer.close()
    return images


def write_strip(series, path, push_at_s: float) -> dict:
    """
    Render the key frames of ``series`` into one PNG at ``path``.

    Args:
        series: the run's :class:`~footstep_planner.sim.truth_judge.TruthSeries`.
        path: the PNG to write (its directory is made).
        push_at_s: the push's time (s, the series' clock).

    Returns:
        ``{'status': 'written', 'path', 'times_after_push_s', 'mujoco_gl'}``, or ``{'status':
        'unavailable', 'message', 'mujoco_gl'}`` when offscreen rendering failed (why).

    """
    gl = os.environ.get('MUJOCO_GL', '(unset: MuJoCo tries glfw, which needs a display)')
    if len(series) == 0:
        return {'status': 'unavailable', 'message': 'no ground truth to draw', 'mujoco_gl': gl}
    indices = key_indices(series.t, push_at_s)
    try:
        images = _render(series, indices)
    except Exception as exc:  # any GL failure: no context, no library, no device
        return {'status': 'unavailable', 'mujoco_gl': gl,
                'message': f'offscreen rendering failed with MUJOCO_GL={gl}: '
                           f'{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ""}'
                           ' (try MUJOCO_GL=egl or MUJOCO_GL=osmesa)'}
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(images), figsize=(2.2 * len(images), 2.0))
    for ax, k, img in zip(np.atleast_1d(axes), indices, images):
        ax.imshow(img)
        ax.set_title(f't = {series.t[k] - push_at_s:+.2f} s', fontsize=8)
        ax.axis('off')
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return {'status': 'written', 'path': str(path), 'mujoco_gl': gl,
            'times_after_push_s': [round(series.t[k] - push_at_s, 3) for k in indices]}
