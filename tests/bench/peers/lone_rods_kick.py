#!/usr/bin/env python3
"""Reads the dump of lone_rods_kick.lmp (each lone rod's tail and head sphere, unwrapped, at the
start of every recorded plate period) and prints what the kicks did, as rodbead's
`accuracy_study kick` does: per kick, the rod's mean speed along its axis over periods 10-30
after it; the kick "reversed" the rod when that mean is negative (tail first). Also the
transitions: of the kicks that found a rod head first (by the periods 10-30 after the kick
before, or the 30 periods before the first kick), how many left it tail first, and the
reverse.

Rod r takes its kicks SHIFT r steps after rod 0 (lone_rods_kick.lmp), kicks GAP steps apart.

usage: lone_rods_kick.py DUMP [PERIOD_STEPS=5000] [KICKS=30] [TRANSIENT_STEPS=300000] [SHIFT=400]
                         [GAP=150400]   (the defaults: lone_rods_kick.lmp's at dt = 1 us)"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lone_rods_axial import along_axis, read_dump  # noqa: E402

path = sys.argv[1]
per = int(sys.argv[2]) if len(sys.argv) > 2 else 5000
kicks = int(sys.argv[3]) if len(sys.argv) > 3 else 30
transient = int(sys.argv[4]) if len(sys.argv) > 4 else 300000
shift = int(sys.argv[5]) if len(sys.argv) > 5 else 400
gap = int(sys.argv[6]) if len(sys.argv) > 6 else 150400

frames = dict(read_dump(path))
rods = len(next(iter(frames.values()))) // 2
k0 = transient + 30 * per
dt = 1.0 / (200.0 * per)


def period_speeds(start, rod):
    """The rod's mean speed along its axis (mm/s) in each of the 30 periods from step `start`."""
    return [1e3 * along_axis(frames[start + p * per], frames[start + (p + 1) * per], rod) /
            (per * dt) for p in range(30)]


reversed_kicks = ht = th = h_before = t_before = 0
speeds_head, speeds_tail, before_speed = [], [], []
for rod in range(rods):
    start = k0 + rod * shift
    before = period_speeds(start - 30 * per, rod)
    before_speed.append(sum(before) / 30)
    state_tail = sum(before[10:]) < 0
    for n in range(kicks):
        after = period_speeds(start + n * gap, rod)
        late = sum(after[10:]) / 20
        tail = late < 0
        (speeds_tail if tail else speeds_head).append(late)
        reversed_kicks += tail
        if state_tail:
            t_before += 1
            th += not tail
        else:
            h_before += 1
            ht += tail
        state_tail = tail
total = rods * kicks
mean = lambda v: sum(v) / len(v) if v else float('nan')
print("rods %d, kicks per rod %d, gap %d steps; speed before the first kick %.3f mm/s (rod means %s)"
      % (rods, kicks, gap, mean(before_speed), " ".join("%+.1f" % u for u in before_speed)))
print("reversed (tail first over periods 10-30 after the kick): %d of %d = %.1f %%"
      % (reversed_kicks, total, 100.0 * reversed_kicks / total))
print("from head first: %d of %d kicks left the rod tail first (%.1f %%)"
      % (ht, h_before, 100.0 * ht / h_before if h_before else float('nan')))
print("from tail first: %d of %d kicks left the rod head first (%.1f %%)"
      % (th, t_before, 100.0 * th / t_before if t_before else float('nan')))
print("mean speed over periods 10-30 after kicks: head first %.2f mm/s (%d), tail first %.2f mm/s (%d)"
      % (mean(speeds_head), len(speeds_head), mean(speeds_tail), len(speeds_tail)))
