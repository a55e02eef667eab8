#!/usr/bin/env python3
"""Speed along the axis of the lone rods of lone_rods.lmp, from its dump of each rod's tail
(id % 13 == 1) and head (id % 13 == 0) sphere, unwrapped.

usage: lone_rods_axial.py DUMP [BLOCK_S=1.0] [FRAME_S=0.05] [TRANSIENT_S=2.0]

Prints, per block of BLOCK_S seconds, each rod's mean speed along its axis (mm/s, head first
positive: the displacement of the rod's centre between frames, projected on the mean of the two
frames' horizontal axes) and the share of rods tail first; then the mean over rods and blocks
after TRANSIENT_S, with the standard error over rods (each rod's mean over those blocks)."""
import math
import sys


def read_dump(path):
    """The frames of a LAMMPS dump of `id mol xu yu ...`: a list of (step, {id: (xu, yu)})."""
    frames = []
    with open(path) as f:
        lines = f.read().split('\n')
    i = 0
    while i < len(lines):
        if lines[i].startswith('ITEM: TIMESTEP'):
            n = int(lines[i + 3])
            atoms = {int(a[0]): (float(a[2]), float(a[3]))
                     for a in (line.split() for line in lines[i + 9:i + 9 + n])}
            frames.append((int(lines[i + 1]), atoms))
            i += 9 + n
        else:
            i += 1
    return frames


def centre_and_axis(frame, rod):
    tail, head = frame[13 * rod + 1], frame[13 * rod + 13]
    ax, ay = head[0] - tail[0], head[1] - tail[1]
    norm = math.hypot(ax, ay)
    return ((tail[0] + head[0]) / 2, (tail[1] + head[1]) / 2), (ax / norm, ay / norm)


def along_axis(frame0, frame1, rod):
    """The rod centre's displacement (m) between two frames along the mean of their axes."""
    c0, a0 = centre_and_axis(frame0, rod)
    c1, a1 = centre_and_axis(frame1, rod)
    return ((c1[0] - c0[0]) * (a0[0] + a1[0]) + (c1[1] - c0[1]) * (a0[1] + a1[1])) / 2


def main():
    path = sys.argv[1]
    block = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
    frame_s = float(sys.argv[3]) if len(sys.argv) > 3 else 0.05
    transient = float(sys.argv[4]) if len(sys.argv) > 4 else 2.0
    frames = [atoms for _, atoms in read_dump(path)]
    rods = len(frames[0]) // 2
    per = int(round(block / frame_s))
    late = [[] for _ in range(rods)]
    for first in range(0, len(frames) - per, per):
        speeds = []
        for rod in range(rods):
            total = sum(along_axis(frames[k], frames[k + 1], rod) for k in range(first, first + per))
            speeds.append(1e3 * total / (per * frame_s))
            if first * frame_s >= transient - 1e-9:
                late[rod].append(speeds[-1])
        tail_first = sum(1 for v in speeds if v < 0) / rods
        print("%7.3f s  tail first %3.0f %%  mean %+6.2f mm/s  rods: %s" %
              (first * frame_s, 100 * tail_first, sum(speeds) / rods,
               " ".join("%+5.1f" % v for v in speeds)))
    means = [sum(v) / len(v) for v in late if v]
    if means:
        mean = sum(means) / len(means)
        sd = math.sqrt(sum((m - mean) ** 2 for m in means) / (len(means) - 1))
        blocks = [v for r in late for v in r]
        print("after %g s: %.3f +- %.3f mm/s (s.e. over %d rods; s.d. of rod means %.3f, of %g s "
              "blocks %.3f); blocks tail first %d of %d" %
              (transient, mean, sd / math.sqrt(len(means)), len(means), sd, block,
               math.sqrt(sum((b - mean) ** 2 for b in blocks) / (len(blocks) - 1)),
               sum(1 for b in blocks if b < 0), len(blocks)))


if __name__ == '__main__':
    main()
