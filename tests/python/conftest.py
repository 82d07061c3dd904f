"""Loads target/release/libslipwalk_mujoco.so (the slipwalk.walker plugin) once, before any
test compiles a scene that attaches it (`cargo xtask test` builds it first)."""

import os
from pathlib import Path

import mujoco

ROOT = Path(__file__).resolve().parents[2]
PLUGIN = Path(os.environ.get("SLIPWALK_MUJOCO_PLUGIN", ROOT / "target/release/libslipwalk_mujoco.so"))

if not PLUGIN.is_file():
    raise RuntimeError(f"{PLUGIN} is missing: cargo build --release -p slipwalk-mujoco")
mujoco.mj_loadPluginLibrary(str(PLUGIN))
