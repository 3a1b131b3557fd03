"""Rerun recordings of episodes and experiments that a user opens offline.

Nothing here imports MuJoCo: recordings are written from plain numpy traces
(:class:`fkmujoco.state.EpisodeTrace`) so they can be produced and tested
without a simulator. Submodules are imported lazily by their callers, which
keeps ``import fkmujoco`` free of the rerun start-up cost.
"""
