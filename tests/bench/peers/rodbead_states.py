#!/usr/bin/env python3
"""Writes a LAMMPS include file that starts lone_rods.lmp's rods (-var layout FILE) in the states
of chosen rods of a rodbead trajectory: each rod's height, velocity, axis and angular velocity at
one frame, placed at the centres of lone_rods.lmp's grid cells (the rods never meet there).

rodbead's base is at z = a0 (1 + cos(2 pi f t)), LAMMPS's wiggled one at a0 (1 + sin(2 pi f t)),
both measured from the base's lowest point: a rodbead frame at t = 3/4 of a period (mod 1/f) is
LAMMPS's t = 0. The frame must be at that phase; the script checks.

usage: rodbead_states.py TRAJECTORY.h5 OUT.lmp [--frame K] [--tail-first | --head-first] [--rods N]
                         [--grid 4 --cell 20e-3]
  --frame K      the frame (default: the last); the sense of motion is read from frames K-1 -> K
  --tail-first   choose rods whose centre moved tail first between the two frames (default)
  --head-first   the others
Rods are taken in order of their distance to the nearest other rod, largest first. Needs h5dump."""
import math
import os
import re
import subprocess
import sys

args = sys.argv[1:]
if len(args) < 2:
    sys.exit(__doc__)
path, out = args[0], args[1]
opts = dict(frame=-1, sense='tail', rods=16, grid=4, cell=20e-3)
i = 2
while i < len(args):
    if args[i] == '--tail-first':
        opts['sense'] = 'tail'
    elif args[i] == '--head-first':
        opts['sense'] = 'head'
    else:
        key = args[i].lstrip('-')
        opts[key] = type(opts[key])(args[i + 1])
        i += 1
    i += 1


def read(ds):
    text = subprocess.run(['h5dump', '-y', '-w', '0', '-m', '%.17g', '-d', ds, path],
                          capture_output=True, text=True, check=True).stdout
    body = text.split('DATA {', 1)[1].split('}', 1)[0]
    return [float(x) for x in re.findall(r'[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?', body)]


times = read('/particles/rods/position/time')
frames = len(times)
n = len(read('/particles/rods/id'))
box = read('/particles/rods/box/edges/value')[:3]
f1 = opts['frame'] % frames
f0 = f1 - 1
freq = 200.0
phase = (times[f1] * freq) % 1.0
if abs(phase - 0.75) > 1e-6:
    sys.exit('rodbead_states.py: frame %d is at phase %.6f of the plate period, not 0.75' % (f1, phase))


def field(name):
    v = read('/particles/rods/%s/value' % name)
    return lambda f, r: v[3 * (f * n + r):3 * (f * n + r) + 3]


pos, vel, axis, omega, image = (field(x) for x in
                                ('position', 'velocity', 'orientation', 'angular_velocity', 'image'))


def unwrapped(f, r):
    return [pos(f, r)[k] + image(f, r)[k] * box[k] for k in range(3)]


def nearest(r):
    best = 1e300
    for q in range(n):
        if q != r:
            d = [pos(f1, r)[k] - pos(f1, q)[k] for k in range(2)]
            d = [x - box[k] * round(x / box[k]) for k, x in enumerate(d)]
            best = min(best, math.hypot(*d))
    return best


chosen = []
for r in range(n):
    a, b, u = unwrapped(f0, r), unwrapped(f1, r), axis(f1, r)
    h = math.hypot(u[0], u[1])
    speed = ((b[0] - a[0]) * u[0] + (b[1] - a[1]) * u[1]) / h / (times[f1] - times[f0])
    if (speed < 0) == (opts['sense'] == 'tail'):
        chosen.append((nearest(r), r, speed))
chosen.sort(reverse=True)
chosen = chosen[:min(opts['rods'], opts['grid'] ** 2)]
# mm from the union's centre of mass to the mean sphere centre: minus rod_body.lmp's rb_off (m)
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'rod_body.lmp')) as body:
    com_to_centre = -1e3 * next(float(line.split()[3]) for line in body
                                if line.startswith('variable rb_off '))
lines = ['# rodbead_states.py %s, frame %d (t = %.6f s), %s-first rods: %s' % (
    path, f1, times[f1], opts['sense'], ' '.join('%d (%+.2f mm/s, nearest %.1f mm)' % (r, s, d)
                                                 for d, r, s in chosen)),
         'print "%d" file ${rb_file} screen no' % len(chosen)]
for m, (_, r, _) in enumerate(chosen):
    z, v, a, w = pos(f1, r)[2], vel(f1, r), axis(f1, r), omega(f1, r)
    h = math.hypot(a[0], a[1])
    p = (-a[1] / h, a[0] / h, 0.0)  # horizontal perpendicular to the axis
    k = (0.0, -a[2], a[1])          # x -> a: rotation about x cross a by acos(a_x)
    kn = math.hypot(*k)
    angle = math.degrees(math.acos(max(-1.0, min(1.0, a[0]))))
    centre = [com_to_centre * a[0], com_to_centre * a[1], z + com_to_centre * a[2]]
    gx, gy = m // opts['grid'], m % opts['grid']
    values = dict(rb_x=(gx + 0.5) * opts['cell'] + 1e-3 * centre[0],
                  rb_y=(gy + 0.5) * opts['cell'] + 1e-3 * centre[1], rb_z=1e-3 * centre[2],
                  rb_angle=angle, rb_kx=k[0] / kn, rb_ky=k[1] / kn, rb_kz=k[2] / kn,
                  rb_mol=m + 1, rb_seed=1000 + m, rb_vx=1e-3 * v[0], rb_vy=1e-3 * v[1],
                  rb_vz=1e-3 * v[2], rb_wtilt=w[0] * p[0] + w[1] * p[1], rb_wz=w[2],
                  rb_wroll=w[0] * a[0] + w[1] * a[1] + w[2] * a[2])
    lines += ['variable        %s equal %.17g' % kv for kv in values.items()]
    lines.append('include         ${peers}/rod_body.lmp')
open(out, 'w').write('\n'.join(lines) + '\n')
print('%s: %d rods from frame %d (t = %.6f s)' % (out, len(chosen), f1, times[f1]))
