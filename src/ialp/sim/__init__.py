"""The simulated room: scene files, TIAGo++ in MuJoCo, the head camera and the skills.

Importing this package selects MuJoCo's offscreen OpenGL back end (``MUJOCO_GL=egl`` unless
the environment already names one: ``osmesa`` where EGL is missing) before MuJoCo loads.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

__all__: list[str] = []
