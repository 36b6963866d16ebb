"""The CPU-load probe that chooses whether SUMO gets a child process (`courteous.sim.remote`)."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from courteous.sim.remote import (
    OTHERS_BUSY_MAX,
    CpuProbe,
    CpuSample,
    child_pays,
    measure_others_load,
    read_cpu_sample,
)

STAT = """cpu  500 0 100 1000 10 0 5 20 0 0
cpu0 300 0 60 400 5 0 3 12 0 0
cpu1 200 0 40 600 5 0 2 8 0 0
intr 12345
ctxt 999
"""


def test_a_sample_counts_busy_time_with_steal_and_without_idle_or_iowait() -> None:
    s = read_cpu_sample(STAT, cpus={0, 1})
    assert s is not None
    # cpu0: 300 + 60 + 3 + 12 = 375 busy of 780; cpu1: 200 + 40 + 2 + 8 = 250 of 855
    assert (s.busy_ticks, s.total_ticks) == (375 + 250, 780 + 855)
    one = read_cpu_sample(STAT, cpus={1})
    assert one is not None and (one.busy_ticks, one.total_ticks) == (250, 855)


def test_an_unreadable_stat_gives_no_sample() -> None:
    assert read_cpu_sample("intr 1\n", cpus={0}) is None
    assert read_cpu_sample("cpu0 1 2 x 4\n", cpus={0}) is None
    assert read_cpu_sample(STAT, cpus={7}) is None


def test_the_others_load_is_the_busy_time_less_this_processes_own() -> None:
    a = CpuSample(1000, 5000, 2.0, 10.0)
    # 0.5 s of wall, 80 busy ticks at 100 Hz = 0.8 core-seconds, 0.3 s of them ours
    b = CpuSample(1080, 5100, 2.3, 10.5)
    assert measure_others_load(a, b, hz=100) == pytest.approx(1.0)
    assert measure_others_load(a, CpuSample(1010, 5100, 2.3, 10.5), hz=100) == 0.0   # never < 0
    assert measure_others_load(a, a, hz=100) is None                                  # no window


def test_the_child_is_chosen_only_with_two_free_cores() -> None:
    if os.name != "posix":                  # pragma: no cover - not on this project's OS
        pytest.skip("the child needs POSIX pipes")
    assert not child_pays(1, 0.0)
    assert child_pays(2, None) and child_pays(2, 0.0) and child_pays(2, OTHERS_BUSY_MAX)
    assert not child_pays(2, OTHERS_BUSY_MAX + 0.01) and not child_pays(2, 1.0)
    assert child_pays(8, 6.0) and not child_pays(8, 6.3)


@pytest.mark.skipif(not os.path.exists("/proc/stat"), reason="needs Linux's /proc/stat")
def test_a_spinning_process_beside_this_one_is_measured_and_turns_the_child_down() -> None:
    hog = subprocess.Popen([sys.executable, "-c",
                            "import time\nt = time.time() + 20\nwhile time.time() < t: pass"])
    try:
        time.sleep(0.3)                     # it runs
        probe = CpuProbe().start()
        time.sleep(0.3)                     # this process idle: the hog has a core
        chosen = probe.choose()
    finally:
        hog.kill()
        hog.wait()
    assert probe.others_busy_cores is not None
    assert probe.others_busy_cores >= 0.7         # about one core (plus whatever else runs)
    cores = len(os.sched_getaffinity(0))
    assert chosen is child_pays(cores, probe.others_busy_cores)
    if cores == 2:
        assert not chosen
