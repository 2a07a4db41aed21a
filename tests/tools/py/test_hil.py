"""Host-in-the-loop: a lockstep S4 run through hostsim and fw_host over LCM shows a stop after
the start-up release, RECOVERY and TRACK after it, and reaches the target; two runs give
identical flight records; the firmware's distance is conservative against the simulator's true
clearance."""

import math
import os

import pytest

from hil import read_log, run_lockstep

from hrc import lcmt_fw_telemetry, lcmt_sim_truth  # noqa: E402  (generated, on sys.path via hil)
from hrc_channels import FW_TELEMETRY, SIM_TRUTH  # noqa: E402
from panda_facts import MODES  # noqa: E402


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("hil")
    first = run_lockstep(tmp)
    runs = [first, run_lockstep(tmp, key_file=os.path.join(first, "cell.key"))]  # the same cell key
    fw = [read_log(os.path.join(d, "fw.lcmlog")) for d in runs]
    bus = [read_log(os.path.join(d, "run.lcmlog")) for d in runs]
    return fw[0], fw[1], bus[0], bus[1]


def test_s4_goes_track_hold_recovery_track_and_reaches_the_target(two_runs):
    log = two_runs[0]
    tel = [lcmt_fw_telemetry.decode(b) for b in log[FW_TELEMETRY]]
    assert len(tel) >= 11000
    seq = [MODES[tel[0].mode]]
    for m in tel[1:]:
        if MODES[m.mode] != seq[-1]:
            seq.append(MODES[m.mode])
    text = " ".join(seq)
    print(text)
    # a stop after the start-up release (INIT -> HOLD -> RECOVERY): with continuous SSM (issue 19)
    # the motion next to the person runs in CAUTION (k < 1), so TRACK may come only at the end
    i = seq.index("HOLD", seq.index("RECOVERY"))
    assert "RECOVERY" in seq[i:] and "TRACK" in seq[seq.index("RECOVERY", i):]
    assert "FAULT" not in seq
    # the target is reached: LSPB progress 1 and the TCP within 5 cm of the goal (0.468, -0.36, 1.3)
    last = tel[-1]
    assert last.s == 1.0
    goal = (0.468, -0.360, 1.300)
    assert math.dist(last.p_W_tcp, goal) <= 0.05


def test_two_lockstep_runs_give_identical_flight_records(two_runs):
    a, b = two_runs[:2]
    assert set(a) == set(b)
    # every input, verdict and output, byte for byte; the recorder's own messages carry the wall
    # clock (and the manifest the command line) and are not compared
    for channel in set(a) - {"RECORD_STATUS", "RUN_MANIFEST"}:
        assert len(a[channel]) == len(b[channel]), channel
        assert a[channel] == b[channel], f"{channel} differs"


def test_the_firmware_distance_is_never_above_the_true_clearance_plus_1mm(two_runs):
    log, bus = two_runs[0], two_runs[2]
    truth = {}
    for raw in bus[SIM_TRUTH]:
        t = lcmt_sim_truth.decode(raw)
        truth[t.utime] = t.min_distance
    checked = 0
    worst = -1e9
    for raw in log[FW_TELEMETRY]:
        m = lcmt_fw_telemetry.decode(raw)
        # the same instant for both: the skeleton the firmware used was captured on this step
        if math.isnan(m.d_raw) or not (m.skeleton_age <= 1e-9) or m.utime not in truth:
            continue
        d_true = truth[m.utime]
        if math.isnan(d_true):
            continue
        worst = max(worst, m.d_raw - d_true)
        checked += 1
    print(f"{checked} ticks compared, max(firmware - true) = {worst:.4f} m")
    assert checked > 100
    assert worst <= 0.001
