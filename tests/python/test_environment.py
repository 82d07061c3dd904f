"""The .venv that `cargo xtask setup` builds holds exactly the pinned peers."""

import fmpy
import mujoco


def test_pinned_mujoco():
    assert mujoco.__version__ == "3.17.0"
    assert mujoco.mj_versionString() == "3.17.0"


def test_pinned_fmpy():
    assert fmpy.__version__ == "0.3.32"
