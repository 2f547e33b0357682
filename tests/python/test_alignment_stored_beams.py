"""The storage alignment among parallel stored beams (alignment/machine.py): a view of the beam
behind the planned one is set aside, whether a rover fits it beside its partner's nearer view or
after its own near beam left the bottom of its view. Team and views as in
test_alignment_rules.py."""

from __future__ import annotations

import pytest

from rcc_supervisor.alignment import AlignmentMachine, AlignmentTarget, Drive, IndependentDrive, State
from rcc_supervisor.alignment.geometry import ROVERS
from test_alignment_rules import PARAMS, TARGET, TEAM, seen


def test_a_rover_that_fits_the_next_stored_beam_is_set_aside_and_the_nearer_view_leads():
    # The storage's beams lie 0.4 m apart: SRR's range error +0.45 m against SRR2K's +0.05 m means
    # SRR fitted the farther beam; a team turn by Eq. 3 from that would yaw the team ~15°.
    storage = AlignmentTarget("storage", standoff_m=0.1, same_beam_range_m=0.2)
    views = {"srr": seen("srr", 0.6 + 0.45, 0.0), "srr2k": seen("srr2k", 0.7 + 0.05, 0.15)}
    d = AlignmentMachine(PARAMS, TEAM, storage).decide(views, "srr")
    assert d.state is State.COARSE
    assert not d.views["srr"].sees and "another beam" in d.views["srr"].reason
    assert d.actions == (Drive(pytest.approx(0.05)),)  # from SRR2K's own range (no crab, no turn needed)
    # within the limit both views count (FINE), and a single-beam target never sets one aside
    close = {"srr": seen("srr", 0.6 + 0.15, 0.0), "srr2k": seen("srr2k", 0.7 + 0.05, 0.15)}
    assert AlignmentMachine(PARAMS, TEAM, storage).decide(close, "srr").state is State.FINE
    assert AlignmentMachine(PARAMS, TEAM, TARGET).decide(views, "srr").state is State.FINE


def test_a_view_that_jumps_a_beam_spacing_past_the_drive_is_the_next_beam_and_the_team_backs_into_view():
    # Free rovers 4 and 3.5 cm short of their grasp ranges drive them; the next view shows each a
    # beam 0.4 m farther (the near one left the bottom of the view): driving on to it would grip
    # the next stored beam. Both are set aside and the team backs a search step to see again.
    storage = AlignmentTarget("storage", standoff_m=0.1, same_beam_range_m=0.2, free_rovers=True)
    m = AlignmentMachine(PARAMS, TEAM, storage)
    first = m.decide({"srr": seen("srr", 0.6 + 0.04, 0.0), "srr2k": seen("srr2k", 0.7 + 0.035, 0.15)}, "srr")
    assert first.actions == (IndependentDrive(pytest.approx(0.04), pytest.approx(0.035)),)
    jumped = {"srr": seen("srr", 0.6 + 0.401, 0.0), "srr2k": seen("srr2k", 0.7 + 0.399, 0.15)}
    d = m.decide(jumped, "srr")
    assert d.state is State.SEARCH and d.actions == (Drive(-0.05),)
    assert all(not d.views[r].sees and "left the bottom of the view" in d.views[r].reason for r in ROVERS)
    # backed 5 cm, the near beam is seen again 5 cm off and is driven to
    again = m.decide({"srr": seen("srr", 0.6 + 0.05, 0.0), "srr2k": seen("srr2k", 0.7 + 0.05, 0.15)}, "srr")
    assert again.actions == (IndependentDrive(pytest.approx(0.05), pytest.approx(0.05)),)
    # seen where the drive predicts (4 mm short of the grasp), nothing is set aside
    assert m.decide({"srr": seen("srr", 0.6 + 0.004, 0.0), "srr2k": seen("srr2k", 0.7 - 0.002, 0.15)}, "srr").aligned


def test_a_farther_beam_seen_by_one_rover_alone_is_set_aside_and_the_other_leads():
    storage = AlignmentTarget("storage", standoff_m=0.1, same_beam_range_m=0.2, free_rovers=True)
    m = AlignmentMachine(PARAMS, TEAM, storage)
    m.decide({"srr": seen("srr", 0.6 + 0.04, 0.0), "srr2k": seen("srr2k", 0.7 + 0.035, 0.15)}, "srr")
    d = m.decide({"srr": seen("srr", 0.6 + 0.40, 0.0), "srr2k": seen("srr2k", 0.7 + 0.004, 0.15)}, "srr")
    assert d.state is State.COARSE and not d.views["srr"].sees and d.views["srr2k"].sees
