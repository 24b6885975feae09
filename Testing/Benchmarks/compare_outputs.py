"""Bit-for-bit digests of everything the sampler and the accumulator output, per case.

For a refactor that must not change any output: every case (grid types, composites, AMR,
a time series; Metropolis, Independent and Automatic; 1 and 2 threads; colours, post-
classification, streamed passes, re-execution after changing only NumberOfPoints or Seed)
runs in a fresh pvpython process per plugin, with LD_LIBRARY_PATH set to the plugin's
folder (as compare_builds.py does), and a SHA-256 is taken of all the outputs hold:
port 0 (points' coordinate bytes, cells, every point / cell / field array's name, type,
components and bytes, strings included, active attributes), port 1 (the density field,
composite structure and block names included) and, for some cases, the accumulator's image
(XRay, Illuminant, AttenuatedIlluminant; one pass and streamed). Each case's digest covers
its parts (port0, port1, image:<model>, ...) and the sampler's NumberOfSetUps, so that a
difference says which part changed; the inputs are digested too (input:<name>), to tell a
changed input from a changed sampler.

    pvpython Testing/Benchmarks/compare_outputs.py --plugin A.so [--plugin B.so] [--out d.json]
    pvpython Testing/Benchmarks/compare_outputs.py --plugin new/MetropolisSampling.so --against d.json

One plugin: prints each case's digest. Two plugins (or one plugin and --against a saved
file, or the same plugin twice for a run-to-run check): a table case | A | B | same, and
the exit status is 1 if any case differs or is missing on one side. --out writes the
digests of the (last) plugin as JSON. --cases REGEX runs only the matching cases. The run
also reports, as "invariants", facts that should hold within one build (outputs that do not
depend on the number of threads, a reused set-up giving what a fresh sampler gives, a
streamed image equal to the one-pass image); they are informational, not compared.
About a minute of CPU per plugin (208 cases; 15 s to 2 min of wall time on a shared
2-core machine).
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument('--plugin', action='append', default=[],
                    help='MetropolisSampling.so of a build (give one or two)')
parser.add_argument('--against', help='digests saved by --out, compared as build A')
parser.add_argument('--out', help='write the digests (of the last plugin) to this JSON file')
parser.add_argument('--cases', help='only the cases whose name matches this regular expression')
parser.add_argument('--verbose', action='store_true', help='print every part\'s digest')
parser.add_argument('--one', help=argparse.SUPPRESS)
args = parser.parse_args()

N = 20000                 # points per sampler run
METHODS = ('Metropolis', 'Independent', 'Automatic')
THREADS = (1, 2)
MODELS = ('XRay', 'Illuminant', 'AttenuatedIlluminant')
CORE = [0.0, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.0, 0.32, 1.0, 0.5, 0.0]   # tornado funnel
RAMP_F = [0.0, 0.0, 0.5, 0.0, 1.5, 1.5, 0.5, 0.0]                       # f of the test grids


from output_digests import combine, digest  # noqa: E402
from output_scenes import (add_cell_field, make_collection, make_explicit_structured,  # noqa: E402
                           make_hexahedra, make_hidden_image, make_image, make_mixed,
                           make_multiblock, make_nonoverlapping_amr, make_partitioned,
                           make_rectilinear, make_structured, make_surface, rotation,
                           write_time_series)


# ---------------------------------------------------------------------------------------
# The cases (child process)

class Cases:
    """The cases of one plugin in this (child) process: the inputs, the helpers every case
    uses, and the groups of cases as methods; results, invariants and timings collected."""

    def __init__(self, plugin, pattern):
        from paraview import simple
        self.simple = simple
        ns = globals()   # LoadPlugin adds the plugin's proxies' functions here
        simple.LoadPlugin(plugin, remote=False, ns=ns)
        self.Tornado, self.Sampler = ns['TornadoSource'], ns['MetropolisPointSampler']
        self.Accumulator = ns['ParticleImageAccumulator']
        self.plugin = plugin
        self.loaded = sorted({line.split()[-1] for line in open('/proc/self/maps')
                              if 'libMetropolisSampling' in line
                              or 'MetropolisSampling.so' in line})
        self.want = re.compile(pattern) if pattern else None
        self.results, self.invariants, self.timings = {}, [], {}
        self.message_counts = {}
        self.scratch = tempfile.mkdtemp(prefix='metropolis_digest_')
        self.funnel = simple.CreatePiecewiseFunction(Points=CORE)
        self.ramp_f = simple.CreatePiecewiseFunction(Points=RAMP_F)
        self.lut = simple.GetColorTransferFunction('VelocityMagnitude')
        self.lut.ApplyPreset('Jet', True)
        self.lut.RescaleTransferFunction(0.2, 0.32)
        self.inputs = self.make_inputs()

    # -- helpers ---------------------------------------------------------------------------
    def selected(self, name):
        return self.want is None or self.want.search(name)

    def record(self, name, parts):
        self.results[name] = dict(digest=combine(parts), parts=parts)

    def invariant(self, text, holds):
        self.invariants.append([text, bool(holds)])

    def producer(self, data):
        tp = self.simple.PVTrivialProducer()
        tp.GetClientSideObject().SetOutput(data)
        return tp

    @staticmethod
    def set_ups(sampler):
        sampler.UpdatePropertyInformation()
        return int(sampler.GetPropertyValue('NumberOfSetUps'))

    def make_inputs(self):
        """name -> (proxy, Scalars, transfer function, extra sampler properties)"""
        simple = self.simple
        funnel = self.funnel
        tornado = self.Tornado(Dimensions=[24, 24, 24])
        inputs = {}
        inputs['tornado'] = (tornado, ['POINTS', 'VelocityMagnitude'], funnel, {})
        inputs['tornado-cells'] = (simple.PointDatatoCellData(Input=tornado),
                                   ['CELLS', 'VelocityMagnitude'], funnel, {})
        inputs['tornado-vector-magnitude'] = (tornado, ['POINTS', 'Velocity'], funnel,
                                              dict(ScalarComponent=-1))
        inputs['tornado-vector-component'] = (
            tornado, ['POINTS', 'Velocity'],
            simple.CreatePiecewiseFunction(Points=[-0.3, 1.0, 0.5, 0.0, 0.0, 0.0, 0.5, 0.0,
                                                   0.3, 1.0, 0.5, 0.0]), dict(ScalarComponent=2))
        inputs['tornado-tetrahedra'] = (
            simple.Tetrahedralize(Input=self.Tornado(Dimensions=[16, 16, 16])),
            ['POINTS', 'VelocityMagnitude'], funnel, {})
        builders = [('image', lambda: make_image((24, 24, 24), origin=(-3.0, 2.0, 1.0),
                                                 spacing=(1.0, 0.8, 1.2))),
                    ('image-oblique', lambda: make_image((24, 24, 24), origin=(5.0, -2.0, 3.0),
                                                         direction=rotation())),
                    ('image-hidden-cells', make_hidden_image),
                    ('image-cell-data', lambda: add_cell_field(make_image((22, 22, 22)))),
                    ('rectilinear', make_rectilinear),
                    ('structured', make_structured),
                    ('explicit-structured', make_explicit_structured),
                    ('ug-hexahedra', make_hexahedra),
                    ('ug-mixed', make_mixed),
                    ('multiblock', make_multiblock),
                    ('partitioned', make_partitioned),
                    ('collection', make_collection),
                    ('amr-nonoverlapping', make_nonoverlapping_amr)]
        for name, build in builders:
            scalars = ['CELLS', 'c'] if name == 'image-cell-data' else ['POINTS', 'f']
            inputs[name] = (self.producer(build()), scalars, self.ramp_f, {})
        identity = simple.CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0])
        inputs['amr-gaussian-pulse'] = (simple.AMRGaussianPulseSource(),
                                        ['CELLS', 'Gaussian-Pulse'], identity,
                                        dict(StepLength=2, JumpInterval=5))
        return inputs

    def catch_messages(self, sampler):
        obj = sampler.GetClientSideObject()
        counts = self.message_counts.setdefault(sampler.GetGlobalID(), {})

        def seen(o, event):
            counts[event] = counts.get(event, 0) + 1
        for event in ('ErrorEvent', 'WarningEvent'):
            obj.AddObserver(event, seen)
        return sampler

    def sampler_for(self, key, **props):
        proxy, scalars, tf, extra = self.inputs[key]
        settings = dict(Input=proxy, Scalars=scalars, NumberOfPoints=N, Seed=7,
                        NumberOfThreads=2)
        if tf is not None:
            settings['TransferFunction'] = tf
        settings.update(extra)
        settings.update(props)
        return self.catch_messages(self.Sampler(**settings))

    @staticmethod
    def outputs(sampler, parts=None, prefix=''):
        parts = {} if parts is None else parts
        obj = sampler.GetClientSideObject()
        parts[prefix + 'port0'] = digest(obj.GetOutputDataObject(0))
        parts[prefix + 'port1'] = digest(obj.GetOutputDataObject(1))
        return parts

    def summary(self, sampler):
        """What the case produced, in words (part of the record, to read)."""
        obj = sampler.GetClientSideObject()
        cloud, field = obj.GetOutputDataObject(0), obj.GetOutputDataObject(1)
        method = cloud.GetFieldData().GetAbstractArray('SamplingMethod') if cloud else None
        messages = self.message_counts.get(sampler.GetGlobalID(), {})
        return (f'{cloud.GetNumberOfPoints() if cloud else None} points, '
                f'{method.GetValue(0) if method else "no method"}, port 1 '
                f'{field.GetClassName() if field else None}, '
                f'{messages.get("ErrorEvent", 0)} errors, '
                f'{messages.get("WarningEvent", 0)} warnings')

    def run(self, name, key, **props):
        if not self.selected(name):
            return None
        start = time.perf_counter()
        sampler = self.sampler_for(key, **props)
        sampler.UpdatePipeline()
        parts = self.outputs(sampler)
        parts['setups'] = self.set_ups(sampler)
        parts['summary'] = self.summary(sampler)
        self.record(name, parts)
        self.simple.Delete(sampler)
        self.timings[name] = time.perf_counter() - start
        return self.results[name]

    # -- the groups of cases ---------------------------------------------------------------
    def digest_inputs(self):
        """Inputs, each digested (a changed input explains a changed output)."""
        for key, (proxy, _, _, _) in self.inputs.items():
            if self.selected('input:' + key):
                proxy.UpdatePipeline()
                self.record('input:' + key, dict(data=digest(proxy.GetClientSideObject()
                                                             .GetOutputDataObject(0))))

    def methods_and_threads(self):
        """Every input x method x threads."""
        for key in self.inputs:
            for method in METHODS:
                got = {t: self.run(f'{key}/{method}/t{t}', key, SamplingMethod=method,
                                   NumberOfThreads=t) for t in THREADS}
                if all(got.values()):
                    self.invariant(f'{key}/{method}: threads 1 and 2 give the same outputs',
                                   got[1]['digest'] == got[2]['digest'])

    def settings(self):
        """Settings, on the tornado (an image: the fast path), tetrahedra and mixed cells."""
        run, lut = self.run, self.lut
        for key in ('tornado', 'tornado-tetrahedra', 'ug-mixed'):
            run(f'{key}/post-classification', key, Classification='PostClassification')
            run(f'{key}/post-classification/Metropolis', key,
                Classification='PostClassification', SamplingMethod='Metropolis')
            run(f'{key}/no-fast-path', key, UseImageFastPath=0, UseTetrahedralFastPath=0,
                SamplingMethod='Metropolis')
        run('tornado/colors', 'tornado', ColorTransferFunction=lut)
        run('tornado/ramp (no transfer function)', 'tornado', TransferFunction=None)
        run('tornado/paper-rules', 'tornado', SamplingMethod='Metropolis', ProposalRules='Paper')
        run('tornado/chains-burnin-step', 'tornado', SamplingMethod='Metropolis',
            NumberOfChains=5, BurnIn=100, StepLength=2.5, JumpInterval=0)
        run('tornado/double-no-vertices', 'tornado', OutputPointsPrecision='Double',
            GenerateVertices=0)
        run('tornado/threads-0', 'tornado', NumberOfThreads=0)
        run('tornado/no-points', 'tornado', NumberOfPoints=0)
        run('tornado/100k-points/Metropolis', 'tornado', NumberOfPoints=100000,
            SamplingMethod='Metropolis')
        run('tornado-tetrahedra/100k-points', 'tornado-tetrahedra', NumberOfPoints=100000)
        run('tornado/odd-points-3-threads', 'tornado', NumberOfPoints=12345, NumberOfThreads=3)
        run('multiblock/post-classification', 'multiblock', Classification='PostClassification')
        run('multiblock/colors', 'multiblock', ColorTransferFunction=lut)
        if self.selected('rejected/surface'):
            self.inputs['surface'] = (self.producer(make_surface()), ['POINTS', 'f'],
                                      self.ramp_f, {})
            run('rejected/surface', 'surface')

    def re_execution(self):
        """Re-execution with only NumberOfPoints or Seed changed (the set-up is reused), and
        a fresh sampler with the final settings."""
        for key in ('tornado', 'tornado-tetrahedra', 'image', 'structured', 'multiblock',
                    'collection', 'amr-gaussian-pulse'):
            name = f'{key}/re-execute'
            if not self.selected(name):
                continue
            start = time.perf_counter()
            for method in ('Metropolis', 'Automatic'):
                self.re_execute(name, key, method)
            self.timings[name] = time.perf_counter() - start

    def re_execute(self, name, key, method):
        sampler = self.sampler_for(key, SamplingMethod=method)
        steps = {}
        sampler.UpdatePipeline()
        steps['first'] = self.outputs(sampler)
        sampler.NumberOfPoints = N + 5000
        sampler.UpdatePipeline()
        steps['points'] = self.outputs(sampler)
        sampler.Seed = 11
        sampler.UpdatePipeline()
        steps['seed'] = self.outputs(sampler)
        count = self.set_ups(sampler)
        for step, parts in steps.items():
            parts['setups-after-all'] = count
            self.record(f'{name}/{method}/{step}', parts)
        self.simple.Delete(sampler)
        fresh = self.sampler_for(key, SamplingMethod=method, NumberOfPoints=N + 5000, Seed=11)
        fresh.UpdatePipeline()
        same = self.outputs(fresh) == {k: v for k, v in steps['seed'].items() if 'port' in k}
        self.invariant(f'{name}/{method}: the reused set-up gives what a fresh sampler gives',
                       same)
        self.invariant(f'{name}/{method}: one set-up for three executions ({count})',
                       count == 1)
        self.simple.Delete(fresh)

    def model_images(self, name, sampler, parts, passes, threads, source, resolution):
        """The three models' images, one pass and streamed, at each accumulator thread count."""
        one_pass = {}
        for model in MODELS:
            for p in passes:
                for t in threads:
                    kw = dict(Input=self.simple.OutputPort(sampler, 0), RenderingModel=model,
                              NumberOfPasses=p, NumberOfThreads=t)
                    if source:
                        kw['Source'] = self.simple.OutputPort(sampler, 1)
                    if resolution:
                        kw['Resolution'] = resolution
                    acc = self.Accumulator(**kw)
                    acc.UpdatePipeline()
                    d = digest(acc.GetClientSideObject().GetOutputDataObject(0))
                    parts[f'image:{model}/passes{p}/t{t}'] = d
                    if p == 1:
                        one_pass.setdefault(model, d)
                    else:
                        self.invariant(f'{name}: {model} in {p} passes = one pass (bits)',
                                       d == one_pass.get(model))
                    self.simple.Delete(acc)
            if len(threads) > 1:
                self.invariant(f'{name}: {model} image independent of the accumulator threads',
                               len({v for k, v in parts.items()
                                    if k.startswith(f'image:{model}/passes1/')}) == 1)

    def other_images(self, sampler, parts, passes, resolution):
        """z_max from the points (no grid), and an oblique view with opacity."""
        OutputPort = self.simple.OutputPort
        acc = self.Accumulator(Input=OutputPort(sampler, 0), RenderingModel=MODELS[2],
                               UseSamplerDensityField=0, NumberOfThreads=2,
                               Resolution=resolution or [0, 0])
        for p in passes:
            acc.NumberOfPasses = p
            acc.UpdatePipeline()
            parts[f'image:AttenuatedIlluminant-from-points/passes{p}'] = digest(
                acc.GetClientSideObject().GetOutputDataObject(0))
        self.simple.Delete(acc)
        acc = self.Accumulator(Input=OutputPort(sampler, 0), RenderingModel='Illuminant',
                               ComputeOpacity=1, ViewDirection=[0.3, -0.5, -0.8],
                               ViewUp=[0, 0, 1], Resolution=[40, 30], NumberOfThreads=2)
        acc.UpdatePipeline()
        parts['image:Illuminant-oblique-opacity'] = digest(
            acc.GetClientSideObject().GetOutputDataObject(0))
        self.simple.Delete(acc)

    def images(self, name, key, passes=(1, 3), threads=(2,), source=False, sampler_props=None,
               extra_models=True, resolution=None):
        """The accumulator: three models, one pass and streamed, with and without Source."""
        if not self.selected(name):
            return
        start = time.perf_counter()
        sampler = self.sampler_for(key, **(sampler_props or {}))
        sampler.UpdatePipeline()
        parts = self.outputs(sampler)
        self.model_images(name, sampler, parts, passes, threads, source, resolution)
        if extra_models:
            self.other_images(sampler, parts, passes, resolution)
        # The sampler's own update after its consumer streamed: the proxy's request keeps
        # the last PASS (the base build gives the last pass's points here, not the whole
        # cloud), so this is recorded, and compared, as it is.
        sampler.UpdatePipeline()
        after = self.outputs(sampler, prefix='after-streaming:')
        self.invariant(f'{name}: the sampler\'s own update after the accumulators gives the '
                       f'whole cloud again', after['after-streaming:port0'] == parts['port0'])
        parts.update(after)
        parts['setups'] = self.set_ups(sampler)
        self.record(name, parts)
        self.simple.Delete(sampler)
        self.timings[name] = time.perf_counter() - start

    def accumulator(self):
        images, lut = self.images, self.lut
        images('accumulator/tornado-colors', 'tornado', threads=(1, 2),
               sampler_props=dict(ColorTransferFunction=lut))
        images('accumulator/tornado-colors/source-port1', 'tornado', passes=(1,), source=True,
               sampler_props=dict(ColorTransferFunction=lut), extra_models=False)
        images('accumulator/tornado-metropolis', 'tornado', passes=(1, 4),
               sampler_props=dict(SamplingMethod='Metropolis'), extra_models=False)
        images('accumulator/image-oblique', 'image-oblique', passes=(1, 2))
        images('accumulator/tornado-tetrahedra', 'tornado-tetrahedra', passes=(1, 3))
        images('accumulator/ug-mixed', 'ug-mixed', passes=(1,), extra_models=False,
               resolution=[40, 36])
        images('accumulator/multiblock', 'multiblock', passes=(1, 2), source=True,
               sampler_props=dict(ColorTransferFunction=lut), resolution=[48, 40])
        images('accumulator/amr-gaussian-pulse', 'amr-gaussian-pulse', passes=(1, 2))

    def time_series(self):
        """A time series (.pvd of .vti): each time step, backwards and back again."""
        if not self.selected('time-series'):
            return
        simple = self.simple
        start = time.perf_counter()
        pvd, times = write_time_series(self.scratch)
        reader = simple.OpenDataFile(pvd)
        tf = simple.CreatePiecewiseFunction(Points=[0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0])
        sampler = self.Sampler(Input=reader, Scalars=['POINTS', 'Blob'], TransferFunction=tf,
                               NumberOfPoints=N, Seed=19, NumberOfThreads=2)
        acc = self.Accumulator(Input=simple.OutputPort(sampler, 0), RenderingModel='XRay',
                               NumberOfThreads=2)
        seen = {}
        for t in times[::-1] + times[:1]:
            sampler.UpdatePipeline(time=t)
            acc.UpdatePipeline(time=t)
            parts = self.outputs(sampler)
            parts['image:XRay'] = digest(acc.GetClientSideObject().GetOutputDataObject(0))
            if t in seen:
                self.invariant(f'time-series: t = {t} again gives the same outputs',
                               seen[t] == parts)
            else:
                seen[t] = parts
                self.record(f'time-series/t={t}', parts)
        simple.Delete(acc)
        simple.Delete(sampler)
        self.timings['time-series'] = time.perf_counter() - start


def run_cases(plugin, pattern):
    cases = Cases(plugin, pattern)
    cases.digest_inputs()
    cases.methods_and_threads()
    cases.settings()
    cases.re_execution()
    cases.accumulator()
    cases.time_series()
    shutil.rmtree(cases.scratch, ignore_errors=True)
    return dict(plugin=plugin, loaded=cases.loaded, cases=cases.results,
                invariants=cases.invariants, timings=cases.timings)


# ---------------------------------------------------------------------------------------
# Driver (parent process)

if args.one:
    start = time.perf_counter()
    out = run_cases(args.one, args.cases)
    out['seconds'] = time.perf_counter() - start
    print('RESULT ' + json.dumps(out))
    sys.exit(0)


def run_plugin(plugin):
    plugin = os.path.abspath(plugin)
    if not os.path.isfile(plugin):
        sys.exit(f'no plugin {plugin}')
    folder = os.path.dirname(plugin)
    env = dict(os.environ, LD_LIBRARY_PATH=folder)
    pvpython = shutil.which('pvpython') or 'pvpython'
    command = [pvpython, os.path.abspath(__file__), '--one', plugin]
    if args.cases:
        command += ['--cases', args.cases]
    start = time.perf_counter()
    out = subprocess.run(command, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    line = [x for x in out.stdout.splitlines() if x.startswith('RESULT ')]
    if out.returncode != 0 or not line:
        sys.exit(f'{plugin} failed (exit {out.returncode}):\n{out.stdout[-3000:]}\n'
                 f'{out.stderr[-3000:]}')
    result = json.loads(line[0][7:])
    result['wall_seconds'] = wall
    stray = [p for p in result['loaded'] if 'libMetropolisSampling' in p and
             os.path.dirname(p) != folder]
    print(f'{plugin}: {len(result["cases"])} cases in {wall:.1f} s (pvpython included)')
    for path in result['loaded']:
        print(f'  loaded {path}')
    if stray:
        print(f'  WARNING: libraries loaded from outside {folder}: {stray}')
    broken = [text for text, holds in result['invariants'] if not holds]
    print(f'  invariants: {len(result["invariants"]) - len(broken)} of '
          f'{len(result["invariants"])} hold')
    for text in broken:
        print(f'    does not hold: {text}')
    slow = sorted(result['timings'].items(), key=lambda kv: -kv[1])[:3]
    print('  slowest: ' + ', '.join(f'{k} {v:.1f} s' for k, v in slow))
    return result


runs = []
if args.against:
    with open(args.against) as f:
        saved = json.load(f)
    saved.setdefault('plugin', args.against)
    runs.append(saved)
if not args.plugin:
    sys.exit('give --plugin (one or two)')
if len(args.plugin) + len(runs) > 2:
    sys.exit('compare two builds at most (two --plugin, or one --plugin and --against)')
for plugin in args.plugin:
    runs.append(run_plugin(plugin))

if args.out:
    with open(args.out, 'w') as f:
        json.dump(runs[-1], f, indent=1, sort_keys=True)
    print(f'digests written to {args.out}')

if len(runs) == 1:
    for name, case in runs[0]['cases'].items():
        print(f'{case["digest"][:16]}  {name}')
        if args.verbose:
            for part, value in case['parts'].items():
                print(f'    {part}: {value}')
    sys.exit(0)

a, b = runs[0]['cases'], runs[1]['cases']
if args.cases:
    pattern = re.compile(args.cases)
    a = {k: v for k, v in a.items() if pattern.search(k)}
names = list(a) + [k for k in b if k not in a]
width = max(len(n) for n in names)
print(f'\nA = {runs[0]["plugin"]}\nB = {runs[1]["plugin"]}')
print(f'{"case":<{width}} | A                | B                | same')
differ = 0
for name in names:
    da, db = a.get(name), b.get(name)
    same = da is not None and db is not None and da['digest'] == db['digest']
    differ += not same
    print(f'{name:<{width}} | {da["digest"][:16] if da else "(missing)       "} | '
          f'{db["digest"][:16] if db else "(missing)       "} | {"yes" if same else "NO"}')
    if da and db and not same:
        for part in sorted(set(da['parts']) | set(db['parts'])):
            if da['parts'].get(part) != db['parts'].get(part):
                print(f'{"":<{width}}     differs: {part}: {str(da["parts"].get(part))[:16]} '
                      f'vs {str(db["parts"].get(part))[:16]}')
print(f'{len(names) - differ} of {len(names)} cases the same'
      + ('' if not differ else f'; {differ} DIFFER'))
sys.exit(1 if differ else 0)
