"""Measure how far the Paper and Exact proposal rules are from the exact distribution.

The tornado (default transfer function) on a D^3 grid: the exact mass of each block of
B^3 voxels against the fraction of points that fall in it, for N points. Reports the
total-variation distance 0.5 sum |observed - exact|, the same distance expected for exact
independent draws of the same N (the noise floor, from the multinomial:
E[TV] ~ sum sqrt(p (1-p) / (2 pi N))), the share of points sitting exactly on grid
vertices, acceptance, ESS and seconds.

    pvpython Testing/Benchmarks/rules_bias.py --plugin build/.../MetropolisSampling.so
"""
import math

import numpy as np

from tornado_blocks import Scene, parse

args = parse(64, 8, 2000000, __doc__.splitlines()[0])
N = args.points
scene = Scene(args.dimension, args.block)
floor = sum(math.sqrt(p * (1 - p) / (2 * math.pi * N)) for p in scene.exact.ravel())

print(f'tornado {args.dimension}^3, blocks of {args.block}^3 voxels '
      f'({scene.blocks ** 3} blocks), {N} points')
print(f'noise floor of exact independent draws: TV ~ {floor:.4f}')
print('rules  | TV distance | on vertices | acceptance | ESS      | seconds')
for rules in ['Exact', 'Paper']:
    x, fd, seconds = scene.sample(NumberOfPoints=N, ProposalRules=rules,
                                  OutputPointsPrecision='Double')
    on_vertex = np.mean((x == np.floor(x)).all(axis=1))
    print(f'{rules:6} | {scene.tv_distance(x):11.4f} | {on_vertex:11.4f} | '
          f'{fd["AcceptanceRate"][0]:10.3f} | {fd["EffectiveSampleSize"][0]:8.0f} | '
          f'{seconds:.2f}')
