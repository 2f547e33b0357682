"""`rcc run` waits for lcm-logger to have written every motion result before it stops the
logger (log_wait.py): junk on the results' channel, as a flood leaves in the log, is passed over,
and a result is found after it; a result that never came is reported missing. With the real
lcm-logger: once the supervisor's mark is in the log, a result the logger never received is
known lost at once, not waited for; a result published before the mark is found."""

from __future__ import annotations


import lcm
import rcc

from logger_ready import wait_until_logging
from rcc_supervisor import _channels as channels
from rcc_supervisor import auth, processes
from rcc_supervisor.log_wait import LogMark, wait_until_logged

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
    assert wait_until_logged(path, SESSION, {1, 3}, timeout_s=5.0).missing == set()


def test_a_result_another_session_sent_or_none_sent_is_missing(tmp_path):
    path = tmp_path / "rcc.lcmlog"
    write_log(path, [("RCC_MOTION_RESULT", result(1)), ("RCC_MOTION_RESULT", result(2, session=SESSION + 1))])
    assert wait_until_logged(path, SESSION, {1, 2, 4}, timeout_s=0.5).missing == {2, 4}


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
        assert wait_until_logged(path, SESSION, {1, 2}, timeout_s=5.0).missing == set()
    finally:
        writer.join()


def logged_run(tmp_path, lcm_url, before_mark):
    """A real lcm-logger on lcm_url; `before_mark(lc)` publishes, then the wait with a mark."""
    path = tmp_path / "rcc.lcmlog"
    logger = processes.start_logger(lcm_url, path)
    try:
        lc = lcm.LCM(lcm_url)
        wait_until_logging(path, "PROBE", poke=lambda: lc.publish("PROBE", b"probe"))
        before_mark(lc)
        mark = LogMark(lcm_url, SESSION, KEY, utime=0, first_count=7)
        return wait_until_logged(path, SESSION, {1, 2}, mark, timeout_s=20.0)
    finally:
        logger.send_signal(2)
        logger.wait(timeout=10)


KEY = bytes(range(32))


def test_once_the_mark_is_logged_a_result_the_logger_never_got_is_lost_not_awaited(tmp_path, lcm_url):
    logged = logged_run(tmp_path, lcm_url, lambda lc: lc.publish(channels.RCC_MOTION_RESULT, result(1)))
    assert logged.missing == {2}
    assert logged.mark_logged, "it waited out its timeout for a result that was never sent"


def test_a_heartbeat_of_another_session_or_with_a_wrong_mac_is_no_mark(tmp_path, lcm_url):
    mark = LogMark(lcm_url, SESSION, KEY, utime=0, first_count=7)
    beat = rcc.heartbeat_t()
    beat.sender, beat.session_id, beat.count = "rcc-supervisor", SESSION, 9
    assert mark.is_mark(auth.sign(beat, KEY))
    assert not mark.is_mark(auth.sign(beat, bytes(32)))
    beat.session_id = SESSION + 1
    assert not mark.is_mark(auth.sign(beat, KEY))
    beat.session_id, beat.count = SESSION, 6  # a heartbeat of the mission itself, before the marks
    assert not mark.is_mark(auth.sign(beat, KEY))
    assert not mark.is_mark(b"\x00junk")
