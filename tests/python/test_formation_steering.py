"""The formation steering through the real executive over LCM (docs/steering.md): a carried drive
and a team turn under both laws, on the same world, and the law chosen per command.

A drive whose rovers steer ~1° apart (world.kinematic_error.steering_offset_sigma_rad, seeded)
loads the beam along itself and twists the leader's wrist under the paper's law, which corrects speed only; the steering holds
that load. A team turn runs open loop under the paper's law; the steering keeps the formation
through it. A team crab's sideways slip yaws the chassis under the paper's law; under the steering
each rover holds its gyro heading."""

from __future__ import annotations

import math

import pytest

import rcc
from rcc_supervisor.executive_link import ExecutiveLink
from rcc_supervisor.experiments import formation_trials as ft

Cmd = rcc.command_t
Ack = rcc.command_ack_t
Result = rcc.motion_result_t

pytestmark = pytest.mark.integration


def both_laws(lcm_url, motion: str, world_seed: int) -> dict[str, dict]:
    with ExecutiveLink(lcm_url) as link:
        link.start_heartbeat()
        return {law: ft.run_trial(link, ft.FormationCondition(law, motion), world_seed) for law in ("paper", "steering")}


def test_a_drive_with_the_rovers_steered_apart_keeps_its_spacing_only_when_steered(executives, lcm_url, monkeypatch):
    executives.start(lcm_url, ["world.kinematic_error.steering_offset_sigma_rad=0.02"])
    monkeypatch.setattr(ft, "DRIVE_DISTANCE_M", 1.0)
    runs = both_laws(lcm_url, "drive", world_seed=5)
    paper, steered = runs["paper"], runs["steering"]
    assert paper["done"] and steered["done"], (paper["reason"], steered["reason"])
    paper_fy, steered_fy = max(paper["peak_force_y_n"]), max(steered["peak_force_y_n"])
    assert paper_fy > 8.0, "the rovers' steering offsets must load the beam under the paper's law"
    assert steered_fy < 0.5 * paper_fy, (steered_fy, paper_fy)
    # the leader's wrist, which the paper's law never sees, twisted by the follower's heading
    assert steered["peak_torque_z_nm"][0] < 0.5 * paper["peak_torque_z_nm"][0]
    # the spacing along the beam (lateral in the team frame), from SIM_TRUTH
    assert abs(steered["gripper_error_m"][1]) < 0.5 * abs(paper["gripper_error_m"][1])


def test_a_team_turn_with_the_beam_held_keeps_its_formation_only_when_steered(executives, lcm_url):
    executives.start(lcm_url)
    runs = both_laws(lcm_url, "turn+90", world_seed=6)  # a world whose open-loop turn trips
    paper, steered = runs["paper"], runs["steering"]
    assert not paper["done"] and paper["safety_stop"], "open loop, this turn trips the leader's T_Z stop"
    assert steered["done"], steered["reason"]
    assert max(steered["peak_torque_z_nm"]) < 2.0
    error_mm = 1000 * (steered["gripper_error_m"][0] ** 2 + steered["gripper_error_m"][1] ** 2) ** 0.5
    assert error_mm < 5.0


def test_a_team_crab_holds_both_chassis_headings_only_when_steered(executives, lcm_url):
    executives.start(lcm_url)
    runs = both_laws(lcm_url, "crab+40", world_seed=1598141140)  # formation seed 5151's 5th world
    paper, steered = runs["paper"], runs["steering"]
    assert paper["done"] and steered["done"], (paper["reason"], steered["reason"])
    paper_yaw = max(abs(y) for y in paper["gyro_yaw_change_rad"])
    steered_yaw = max(abs(y) for y in steered["gyro_yaw_change_rad"])
    assert paper_yaw > math.radians(0.4), "open loop, the crab's slip must yaw a chassis here"
    assert steered_yaw < math.radians(0.1), math.degrees(steered_yaw)
    # both chassis yawing alike twist both wrists: holding the headings relieves them
    assert max(steered["peak_torque_z_nm"]) < 0.5 * max(paper["peak_torque_z_nm"])


def test_a_formation_law_outside_the_table_is_refused_by_name(link):
    exchange = link.request(Cmd.KIND_DRIVE, distance_m=0.1, formation_law=7)
    assert not exchange.ack.accepted
    assert exchange.ack.reason_code == Ack.REASON_OUT_OF_RANGE
    assert "formation_law = 7" in exchange.ack.reason and "2 (steering)" in exchange.ack.reason


def test_a_kind_that_does_not_move_refuses_a_formation_law(link):
    exchange = link.request(Cmd.KIND_SET_ROLES, leader="srr", formation_law=Cmd.FORMATION_PAPER)
    assert not exchange.ack.accepted
    assert "formation_law is set, but a set_roles does not use it" in exchange.ack.reason
