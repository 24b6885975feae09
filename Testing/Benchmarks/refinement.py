"""What refinement costs and buys: the Metropolis Image's EmissionAbsorption picture of N
points at W x H in one still render (RefinementSteps 1) against K steps (each a still
render of N / K more points, the picture their running mean), side by side in one run.

    xvfb-run -a pvpython Testing/Benchmarks/refinement.py --plugin build/.../MetropolisSampling.so \\
        [--points 10000000] [--steps 4] [--size 1024 768]

Prints the seconds of each render, the first step's share of the one-step time, and the
K steps' total against it (waiting for the first picture, and for the whole one).
"""
import argparse
import time

from paraview.simple import *  # noqa: F401,F403
import paraview.simple

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', required=True)
parser.add_argument('--points', type=int, default=10000000)
parser.add_argument('--steps', type=int, default=4)
parser.add_argument('--size', type=int, nargs=2, default=[1024, 768])
parser.add_argument('--dimension', type=int, default=128)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
paraview.simple._DisableFirstRenderCameraReset()

tornado = TornadoSource(Dimensions=[args.dimension] * 3)
opacity = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0,
                                          0.32, 0.3, 0.5, 0.0])
sampler = MetropolisPointSampler(Input=tornado, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=opacity, TransferFunctionMode='Opacity',
                                 ScalarOpacityUnitDistance=4.0, NumberOfPoints=args.points,
                                 SamplingMethod='Independent')
sampler.UpdatePipeline()
view = CreateRenderView()
view.ViewSize = args.size
display = Show(sampler, view)
display.SetRepresentationType('Metropolis Image')
display.ImageRenderingModel = 'EmissionAbsorption'
ResetCamera(view)
Render(view)  # warm: the first render sets up the view and delivers the points


def timed_render():
    start = time.perf_counter()
    Render(view)
    return time.perf_counter() - start


camera = GetActiveCamera()
results = {}
for steps in (1, args.steps):
    display.RefinementSteps = steps
    best = None
    for repeat in range(3):
        camera.Azimuth(1)  # a new view: the picture starts again
        times = [timed_render() for _ in range(steps)]
        best = times if best is None or sum(times) < sum(best) else best
    results[steps] = best
one = results[1][0]
steps = results[args.steps]
print(f'{args.points} points, {args.size[0]} x {args.size[1]}, best of 3 (seconds):')
print(f'  one step:  {one:.3f}')
print(f'  {args.steps} steps: ' + ', '.join(f'{t:.3f}' for t in steps)
      + f' (first {steps[0] / one:.2f} of one step, all {sum(steps) / one:.2f})')
