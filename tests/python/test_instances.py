"""Several instances in one process stay independent: interleaved in lockstep, and on
separate threads, each ends exactly where it ends alone; each keeps its own messages."""

import gc
import math
import threading

import pytest
from fmpy.fmi1 import FMICallException

from posereg.fmu import Slave
from posereg.master import PAPER_START, Loop, Run, closed_loop, instances
from posereg.paths import REGULATOR

DEG = math.pi / 180
RUNS = [
    Run(regulator={"controller": 1, "theta_goal": 150 * DEG}, plant=PAPER_START),
    Run(regulator={"controller": 2, "theta_goal": 315 * DEG, "l": 0.15, "tau": 25.0},
        plant={**PAPER_START, "d1": -0.05}),
]


def test_interleaved_instances_are_independent():
    alone = [closed_loop(run).rows for run in RUNS]
    loops = [Loop(run, *instances(str(i))) for i, run in enumerate(RUNS)]
    running = True
    while running:
        running = all([loop.advance() for loop in loops])
    together = [loop.finish().rows for loop in loops]
    for loop in loops:
        loop.free()
    assert together == alone
    assert alone[0][-1] != alone[1][-1]


def test_instances_on_threads_are_independent():
    alone = [closed_loop(run).rows for run in RUNS * 2]
    results = [None] * 4

    def work(i):
        results[i] = closed_loop((RUNS * 2)[i], name=f"t{i}").rows

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == alone


def refused(slave, tau):
    """Sets a bad tau on `slave` and returns that the call failed."""
    with pytest.raises(FMICallException):
        slave.set(tau=tau)
    return True


def test_each_instance_keeps_its_own_messages_and_outlives_the_others(capsys):
    """fmpy's logger proxy holds one logger for the process: each kept instance gets the
    messages of its own calls, an instance that keeps nothing still prints them, and one
    created after a kept instance that is gone does not call that one's logger."""
    first, second = (Slave(REGULATOR, name, keep_messages=True) for name in ("first", "second"))
    assert refused(first, -1.0) and refused(second, -2.0)
    assert len(first.messages) == 1 and "tau = -1" in first.messages[0], first.messages
    assert len(second.messages) == 1 and "tau = -2" in second.messages[0], second.messages
    second.fmu.freeInstance()
    del second
    gc.collect()
    printing = Slave(REGULATOR, "printing")
    capsys.readouterr()
    assert refused(printing, -3.0) and refused(first, -4.0)
    assert "tau = -3" in capsys.readouterr().out
    # an instance that refused a call is in the error state, and says so
    assert len(first.messages) == 2 and "in state Error" in first.messages[1], first.messages
    for slave in (first, printing):
        slave.fmu.freeInstance()
