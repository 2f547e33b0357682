"""`rcc run` waits for lcm-logger to have written every motion result before it stops the
logger (commands/run.py, wait_until_logged): junk on the results' channel, as a flood leaves in
the log, is passed over, and a result is found after it; a result that never came is reported
missing."""

from __future__ import annotations

import lcm
import rcc

from rcc_supervisor.commands.run import wait_until_logged

SESSION = 5


def result(seq: int, session: int = SESSION) -> bytes:
    message = rcc.motion_result_t()
    message.session_id = session
    message.seq = seq
    return message.encode()


def write_log(path, events) -> None:
    log = lcm.EventLog(str(path), "w", overwrite=True)
    for utime, (channel, data) in enumerate(events, start=1):
        log.write_event(utime, channel, data)
    log.close()


def test_junk_on_the_results_channel_does_not_hide_the_results_after_it(tmp_path):
    path = tmp_path / "rcc.lcmlog"
    write_log(path, [("RCC_MOTION_RESULT", b"\x00junk that is no motion_result_t"),
                     ("RCC_MOTION_RESULT", result(1)),
                     ("RCC_MOTION_RESULT", b"\xff" * 40),
                     ("RCC_MOTION_RESULT", result(2, session=SESSION + 1)),
                     ("RCC_MOTION_RESULT", result(3))])
    assert wait_until_logged(path, SESSION, {1, 3}, timeout_s=5.0) == set()


def test_a_result_another_session_sent_or_none_sent_is_missing(tmp_path):
    path = tmp_path / "rcc.lcmlog"
    write_log(path, [("RCC_MOTION_RESULT", result(1)), ("RCC_MOTION_RESULT", result(2, session=SESSION + 1))])
    assert wait_until_logged(path, SESSION, {1, 2, 4}, timeout_s=0.5) == {2, 4}


def test_a_result_written_while_it_waits_is_found_even_after_a_partly_written_event(tmp_path):
    import threading
    import time

    path, whole = tmp_path / "rcc.lcmlog", tmp_path / "whole.lcmlog"
    write_log(path, [("RCC_WRENCH_SRR", b"telemetry"), ("RCC_MOTION_RESULT", result(1))])
    write_log(whole, [("RCC_MOTION_RESULT", result(2))])
    second = whole.read_bytes()
    with open(path, "ab") as log:
        log.write(second[:len(second) // 2])  # the logger mid-write

    def finish_writing():
        time.sleep(0.5)  # after a pass or two have met the half event
        with open(path, "ab") as log:
            log.write(second[len(second) // 2:])

    writer = threading.Thread(target=finish_writing)
    writer.start()
    try:
        assert wait_until_logged(path, SESSION, {1, 2}, timeout_s=5.0) == set()
    finally:
        writer.join()
