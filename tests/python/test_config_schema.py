"""The configuration's JSON Schema (rcc-executive --print-schema, with config/*.toml's prose:
config/rcc.schema.json) validates every file in config/ and rejects what the executive rejects:
a typo'd key, a wrong type, a value out of range. Config errors name the file and the line; the
executive publishes its effective configuration once on RCC_CONFIG when it starts."""

from __future__ import annotations

import json
import re
import subprocess
import time
import tomllib
from pathlib import Path

import jsonschema
import lcm
import pytest

import rcc
from rcc_supervisor import processes

REPO = Path(__file__).resolve().parents[2]
CONFIG_FILES = sorted((REPO / "config").rglob("*.toml"))


@pytest.fixture(scope="module")
def validator():
    schema = json.loads((REPO / "config" / "rcc.schema.json").read_text())
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


def test_the_printed_schema_is_the_committed_one_without_its_prose():
    printed = json.loads(subprocess.run([processes.find_executive(), "--print-schema"], check=True,
                                        capture_output=True, text=True).stdout)
    committed = json.loads((REPO / "config" / "rcc.schema.json").read_text())

    def shape(node):   # everything but the descriptions and titles
        return {k: shape(v) if isinstance(v, dict) else v for k, v in node.items()
                if k not in ("description", "title")}

    assert shape(printed) == shape(committed)


@pytest.mark.parametrize("path", CONFIG_FILES, ids=[str(p.relative_to(REPO)) for p in CONFIG_FILES])
def test_the_schema_validates_every_file_in_config(validator, path):
    errors = [e.message for e in validator.iter_errors(tomllib.loads(path.read_text()))]
    assert errors == []


def test_the_schema_defaults_are_the_executives(validator):
    listing = subprocess.run([processes.find_executive(), "--print-config"], check=True, capture_output=True,
                             text=True).stdout
    defaults = tomllib.loads(listing)
    schema = validator.schema

    def walk(node, values, prefix):
        for key, sub in node["properties"].items():
            if sub["type"] == "object":
                walk(sub, values[key], f"{prefix}{key}.")
            else:
                assert sub["default"] == pytest.approx(values[key]) if isinstance(values[key], float) \
                    else sub["default"] == values[key], prefix + key

    walk(schema, defaults, "")


def _typo(text: str) -> str:
    return text.replace("kp_cmps_per_lbfin", "kp_cmps_pr_lbfin", 1)


@pytest.mark.parametrize("edit, word", [(_typo, "kp_cmps_pr_lbfin"),
                                        (lambda t: t.replace("max_torque_z_nm = 4.0", 'max_torque_z_nm = "4"'), "4"),
                                        (lambda t: t.replace("kp_cmps_per_lbfin = 0.4", "kp_cmps_per_lbfin = 400"), "400"),
                                        (lambda t: t.replace('leader = "srr"', 'leader = "srr3"'), "srr3")])
def test_the_schema_and_the_executive_reject_a_broken_file_naming_the_file_and_line(validator, tmp_path, edit, word):
    text = (REPO / "config" / "rcc.toml").read_text()
    broken = edit(text)
    assert broken != text
    errors = list(validator.iter_errors(tomllib.loads(broken)))
    assert errors and any(word in e.message for e in errors), [e.message for e in errors]
    path = tmp_path / "broken.toml"
    path.write_text(broken)
    line = next(i for i, (a, b) in enumerate(zip(text.splitlines(), broken.splitlines()), 1) if a != b)
    done = subprocess.run([processes.find_executive(), "--config", str(path), "--print-config"],
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert re.search(rf"{re.escape(str(path))}:{line}: ", done.stderr), done.stderr


@pytest.mark.integration
def test_the_executive_publishes_its_effective_configuration_once_at_start(lcm_url, tmp_path):
    received = []
    lc = lcm.LCM(lcm_url)
    lc.subscribe("RCC_CONFIG", lambda _c, data: received.append(rcc.config_t.decode(data)))
    beats = []
    lc.subscribe("RCC_HEARTBEAT_EXECUTIVE", lambda _c, data: beats.append(data))
    process = processes.start_executive(lcm_url, [str(REPO / "config" / "world.toml")], ["world.seed=11"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    try:
        deadline = time.monotonic() + 30
        while len(beats) < 3 and time.monotonic() < deadline:
            lc.handle_timeout(100)
    finally:
        assert processes.stop_process(process) == 0
    assert len(received) == 1
    message = received[0]
    assert message.files == [str(REPO / "config" / "world.toml")] and message.overrides == ["world.seed=11"]
    expected = subprocess.run([processes.find_executive(), "--config", str(REPO / "config" / "world.toml"),
                               "--set", "world.seed=11", "--print-config"], check=True, capture_output=True,
                              text=True).stdout
    assert message.toml == expected and "world.seed = 11" in message.toml
