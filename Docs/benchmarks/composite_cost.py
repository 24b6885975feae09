"""Composite cost (Docs/PERFORMANCE.md): one fresh process per run: tornado 256^3 (VelocityMagnitude, funnel), 10M points, either as one
image ('single') or cut into two ExtractSubset halves sharing the plane z = 127, grouped
with GroupDatasets ('composite'). Upstream updated first; then the sampler's execution is
timed. Memory: VmRSS before the sampler, VmHWM of the sampler's phase (peak reset through
/proc/self/clear_refs just before), and the process's ru_maxrss."""
import argparse, json, resource, time
p = argparse.ArgumentParser()
p.add_argument('--plugin', required=True)
p.add_argument('--mode', choices=('single', 'composite'), required=True)
p.add_argument('--dimension', type=int, default=256)
p.add_argument('--points', type=int, default=10000000)
p.add_argument('--threads', type=int, default=0)
a = p.parse_args()
from paraview.simple import *  # noqa
LoadPlugin(a.plugin, remote=False, ns=globals())

def status(key):
    for line in open('/proc/self/status'):
        if line.startswith(key + ':'):
            return int(line.split()[1]) * 1024
D = a.dimension
tornado = TornadoSource(Dimensions=[D] * 3)
if a.mode == 'single':
    volume = tornado
else:
    m = (D - 1) // 2
    lower = ExtractSubset(Input=tornado, VOI=[0, D - 1, 0, D - 1, 0, m])
    upper = ExtractSubset(Input=tornado, VOI=[0, D - 1, 0, D - 1, m, D - 1])
    volume = GroupDatasets(Input=[lower, upper])
volume.UpdatePipeline()
funnel = CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0])
sampler = MetropolisPointSampler(Input=volume, Scalars=['POINTS', 'VelocityMagnitude'],
                                 TransferFunction=funnel, NumberOfPoints=a.points,
                                 NumberOfThreads=a.threads)
before = status('VmRSS')
with open('/proc/self/clear_refs', 'w') as f:
    f.write('5')
start = time.perf_counter()
sampler.UpdatePipeline()
seconds = time.perf_counter() - start
out = sampler.GetClientSideObject().GetOutputDataObject(0)
print('RESULT ' + json.dumps(dict(mode=a.mode, seconds=seconds, rss_before=before,
      hwm_sampler=status('VmHWM'), rss_after=status('VmRSS'),
      maxrss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
      points=out.GetNumberOfPoints(), cls=out.GetClassName())))
