"""The build's regrasp (construction/build_run.py): a beam the vision check found unseated is lifted
again and the team, holding it, backs off to phase 1's start at the same wall. Holding a beam, the
team makes no motion of one rover alone (the executive refuses those: they would shear the beam)
and looks for nothing but the structure. A recording client stands in for the executive."""

from __future__ import annotations

from types import SimpleNamespace

import rcc

from rcc_supervisor.construction.build_run import Build

Cmd = rcc.command_t


class RecordingClient:
    """The TeamClient calls the regrasp makes, recorded; every motion done."""

    def __init__(self):
        self.calls: list[tuple] = []
        self.carrying = False

    def observe(self, target):
        self.calls.append(("observe", target))
        view = SimpleNamespace(sees=True, height_z_m=0.40)
        return {"srr": view, "srr2k": view}, {}

    def _done(self, *call):
        self.calls.append(call)
        return SimpleNamespace(status=0, reason="")

    def arm(self, what, reach_m, height_m, rover=""):
        return self._done("arm", what)

    def execute(self, kind, what, **fields):
        return self._done("execute", kind)

    def motion(self, kind, what, **fields):
        return self._done("motion", kind)

    def act(self, action, *args):
        return self._done("act", type(action).__name__)

    def capture_references(self):
        self.calls.append(("capture_references",))
        return "references captured"


def test_a_regrasped_beam_is_held_back_to_phase_1_with_no_rover_moving_alone():
    client = RecordingClient()
    mission = SimpleNamespace(_begin=lambda name: None, _end=lambda: None,
                              team=SimpleNamespace(rovers={"srr": SimpleNamespace(grasp_height_m=0.30),
                                                          "srr2k": SimpleNamespace(grasp_height_m=0.30)}))
    build = Build.__new__(Build)   # only what _regrasp reads
    build.mission, build.client, build.progress = mission, client, lambda text: None
    build.cfg = {"mission": {"place_extension_m": 0.10, "lift_clear_m": 0.05},
                 "alignment": {"phase1_standoff_m": 1.40}}
    build._regrasp()
    assert client.carrying
    assert [c for c in client.calls if c[0] == "observe"] == [("observe", "structure")], \
        "holding the beam at the wall it looks for the structure only"
    alone = [c for c in client.calls if c[0] == "act" and c[1].startswith("Independent")]
    assert not alone, f"a rover moved alone while both hold the beam: {alone}"
    motions = [c[1] for c in client.calls if c[0] in ("motion", "execute")]
    assert motions == [Cmd.KIND_GRIP, Cmd.KIND_DRIVE], "grip, then the back-off drive to phase 1"
