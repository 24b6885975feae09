"""What each chain knob costs and buys, on the default scene.

The tornado (D^3, default transfer function), N points; for each setting: seconds
(sampling only, all cores), acceptance rate and the batch-means effective sample size.
The TV distance to the exact block masses (as in rules_bias.py) shows accuracy.

    pvpython Testing/Benchmarks/knobs.py --plugin build/.../MetropolisSampling.so
"""
from tornado_blocks import Scene, parse

args = parse(128, 16, 2000000, __doc__.splitlines()[0])
scene = Scene(args.dimension, args.block)

print(f'tornado {args.dimension}^3, {args.points} points')
print('setting                 | seconds | acceptance | ESS     | TV')
settings = [('defaults', {})]
settings += [(f'StepLength {v}', {'StepLength': v}) for v in (1.0, 2.5, 10.0, 20.0)]
settings += [(f'JumpInterval {v}', {'JumpInterval': v}) for v in (0, 5, 100)]
settings += [(f'NumberOfChains {v}', {'NumberOfChains': v}) for v in (2, 64, 256)]
for name, props in settings:
    x, fd, seconds = scene.sample(NumberOfPoints=args.points, **props)
    print(f'{name:23} | {seconds:7.2f} | {fd["AcceptanceRate"][0]:10.3f} | '
          f'{fd["EffectiveSampleSize"][0]:7.0f} | {scene.tv_distance(x):.4f}')
