#!/usr/bin/env python3
"""SVG plots of the benchmark CSVs, in plain Python 3 (no matplotlib, no numpy).

- Testing/Benchmarks/performance.csv (performance.py): the sampler's throughput, M points
  per second per core, against the number of grid cells, for regular grids and
  tetrahedral meshes: the grid-independence curve (the paper's Fig. 13)
  -> Docs/images/throughput.svg
- Testing/Benchmarks/error_vs_time.csv (columns method, model, parameter,
  points_or_samples, seconds, rms_relative_error): RMS relative error against seconds,
  log-log, one line per method, one plot per rendering model
  -> Docs/images/error_vs_time_<model>.svg (and error_vs_time_tetrahedra.csv ->
  Docs/images/error_vs_time_<model>_tetrahedra.svg; error_vs_time_brain.csv and
  error_vs_time_segmented.csv, MetropolisErrorVsTime --volume brain / segmented, when
  present -> Docs/images/error_vs_time_<model>_brain.svg, _segmented.svg)
- Testing/Benchmarks/volume_mappers.csv (volume_mappers.py): first and next render seconds
  of VTK's volume mappers and of Metropolis sampling, horizontal bars on a log scale
  -> Docs/images/volume_mappers.svg

Each input is checked before it is plotted, and the program exits with status 1 if any
fails: the CSV exists and has rows; it has the columns named above (the error CSVs:
method, model, parameter, points_or_samples, seconds, rms_relative_error; performance:
kind, size, cells, threads, points, total_s, points_per_s, chain_points_per_s_per_core;
volume mappers: what, data, resolution, first_render_s, next_render_s, notes); every value
a plot reads is a finite number (times and rates positive, errors >= 0; a volume mapper's
times may be empty only with a note saying why); the error CSVs hold sampler rows for
each of the three models; and each input gave at least one plot.

    python3 Testing/Benchmarks/plots.py [--root REPO] [--output Docs/images]
        [--performance CSV] [--error CSV] [--error-tetrahedra CSV] [--mappers CSV]
"""
import argparse
import csv
import math
import os
import sys
from xml.sax.saxutils import escape

COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2',
           '#17becf']
MARKERS = ['circle', 'square', 'triangle', 'diamond', 'down']
FONT = 'font-family="DejaVu Sans, Arial, Helvetica, sans-serif"'
SUPERSCRIPT = str.maketrans('-0123456789', '\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079')


def read_csv(path):
    with open(path, newline='') as f:
        return [row for row in csv.DictReader(line for line in f if not line.startswith('#'))]


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def fmt(value):
    """A tick label: plain decimals for 0.001..99999, powers of ten beyond."""
    if value == 0:
        return '0'
    exponent = math.floor(math.log10(abs(value)) + 1e-9)
    if -3 <= exponent <= 3:
        text = f'{value:.{max(0, -exponent)}f}'
        return text
    mantissa = value / 10 ** exponent
    power = '10' + str(exponent).translate(SUPERSCRIPT)
    return power if abs(mantissa - 1) < 1e-9 else f'{mantissa:g}\u00d7{power}'


class Axis:
    """Maps data to pixels, linear or log 10, and gives its ticks."""

    def __init__(self, values, log, start, end, include_zero=False):
        values = [v for v in values if v is not None and (v > 0 or not log)]
        if not values:
            values = [1.0]
        self.log = log
        lo, hi = min(values), max(values)
        if log:
            self.lo = math.floor(math.log10(lo) + 1e-9)
            self.hi = math.ceil(math.log10(hi) - 1e-9)
            if self.hi <= self.lo:
                self.hi = self.lo + 1
        else:
            if include_zero:
                lo = min(0.0, lo)
            if hi == lo:
                hi = lo + 1
            step = self.nice_step((hi - lo) / 5)
            self.lo = math.floor(lo / step + 1e-9) * step
            self.hi = math.ceil(hi / step - 1e-9) * step
            self.step = step
        self.start, self.end = start, end

    @staticmethod
    def nice_step(raw):
        power = 10 ** math.floor(math.log10(raw))
        for m in (1, 2, 2.5, 5, 10):
            if raw <= m * power:
                return m * power
        return 10 * power

    def __call__(self, value):
        v = math.log10(value) if self.log else value
        return self.start + (v - self.lo) / (self.hi - self.lo) * (self.end - self.start)

    def ticks(self):
        """(value, label or None for a minor tick)."""
        if not self.log:
            n = int(round((self.hi - self.lo) / self.step))
            return [(self.lo + i * self.step, fmt(round(self.lo + i * self.step, 10)))
                    for i in range(n + 1)]
        decades = self.hi - self.lo
        out = []
        for e in range(self.lo, self.hi + 1):
            out.append((10.0 ** e, fmt(10.0 ** e)))
            if e < self.hi:
                for m in range(2, 10):
                    label = fmt(m * 10.0 ** e) if decades <= 1 and m in (2, 5) else None
                    out.append((m * 10.0 ** e, label))
        return out


class Svg:
    def __init__(self, width, height):
        self.width, self.height = width, height
        self.items = []

    def add(self, text):
        self.items.append(text)

    def text(self, x, y, content, size=12, anchor='middle', rotate=None, weight='normal',
             colour='#000'):
        transform = f' transform="rotate({rotate} {x:.1f} {y:.1f})"' if rotate else ''
        self.add(f'<text x="{x:.1f}" y="{y:.1f}" font-size="{size}" text-anchor="{anchor}" '
                 f'font-weight="{weight}" fill="{colour}" {FONT}{transform}>{escape(content)}</text>')

    def line(self, x1, y1, x2, y2, colour='#000', width=1.0, dash=None):
        extra = f' stroke-dasharray="{dash}"' if dash else ''
        self.add(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" '
                 f'stroke="{colour}" stroke-width="{width}"{extra}/>')

    def marker(self, kind, x, y, colour, r=4.0):
        style = f'fill="{colour}" stroke="#000" stroke-width="0.6"'
        if kind == 'circle':
            self.add(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{r}" {style}/>')
        elif kind == 'square':
            self.add(f'<rect x="{x - r:.1f}" y="{y - r:.1f}" width="{2 * r}" height="{2 * r}" {style}/>')
        else:
            shape = {'triangle': [(0, -1.2), (1.1, 0.8), (-1.1, 0.8)],
                     'down': [(0, 1.2), (1.1, -0.8), (-1.1, -0.8)],
                     'diamond': [(0, -1.3), (1.1, 0), (0, 1.3), (-1.1, 0)]}[kind]
            points = ' '.join(f'{x + r * dx:.1f},{y + r * dy:.1f}' for dx, dy in shape)
            self.add(f'<polygon points="{points}" {style}/>')

    def write(self, path):
        os.makedirs(os.path.dirname(path) or '.', exist_ok=True)
        with open(path, 'w', encoding='utf-8') as f:
            f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
            f.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.width}" '
                    f'height="{self.height}" viewBox="0 0 {self.width} {self.height}">\n')
            f.write(f'<rect width="{self.width}" height="{self.height}" fill="#fff"/>\n')
            f.write('\n'.join(self.items))
            f.write('\n</svg>\n')
        print(f'wrote {path}')


def frame(svg, xaxis, yaxis, left, top, right, bottom, xlabel, ylabel, title):
    """Grid, ticks, labels and title of a plot area."""
    svg.text((left + right) / 2, top - 16, title, size=15, weight='bold')
    for value, label in xaxis.ticks():
        x = xaxis(value)
        svg.line(x, top, x, bottom, '#ddd' if label else '#f0f0f0')
        svg.line(x, bottom, x, bottom + (6 if label else 3))
        if label:
            svg.text(x, bottom + 20, label, size=11)
    for value, label in yaxis.ticks():
        y = yaxis(value)
        svg.line(left, y, right, y, '#ddd' if label else '#f0f0f0')
        svg.line(left - (6 if label else 3), y, left, y)
        if label:
            svg.text(left - 9, y + 4, label, size=11, anchor='end')
    svg.add(f'<rect x="{left}" y="{top}" width="{right - left}" height="{bottom - top}" '
            f'fill="none" stroke="#000"/>')
    svg.text((left + right) / 2, bottom + 42, xlabel, size=13)
    svg.text(left - 58, (top + bottom) / 2, ylabel, size=13, rotate=-90)


def legend(svg, entries, x, y):
    """entries: (label, colour, marker, dash)."""
    width = 22 + 7.2 * max(len(e[0]) for e in entries)
    svg.add(f'<rect x="{x - 6}" y="{y - 14}" width="{width + 12}" height="{18 * len(entries) + 8}" '
            f'fill="#fff" fill-opacity="0.9" stroke="#999"/>')
    for i, (label, colour, marker, dash) in enumerate(entries):
        yy = y + 18 * i
        svg.line(x, yy - 4, x + 18, yy - 4, colour, 1.8, dash)
        if marker:
            svg.marker(marker, x + 9, yy - 4, colour, 3.5)
        svg.text(x + 24, yy, label, size=11, anchor='start')


def line_plot(path, series, title, xlabel, ylabel, xlog, ylog, vlines=(), note=None,
              legend_at='right'):
    """series: (label, [(x, y)]); vlines: (label, x)."""
    width, height = 760, 480
    left, top, right, bottom = 90, 50, width - 30, height - 70
    xs = [x for _, pts in series for x, _ in pts] + [x for _, x in vlines]
    ys = [y for _, pts in series for _, y in pts]
    xaxis = Axis(xs, xlog, left, right)
    yaxis = Axis(ys, ylog, bottom, top, include_zero=not ylog)
    svg = Svg(width, height)
    frame(svg, xaxis, yaxis, left, top, right, bottom, xlabel, ylabel, title)
    entries = []
    for i, (label, pts) in enumerate(series):
        colour, marker = COLOURS[i % len(COLOURS)], MARKERS[i % len(MARKERS)]
        pts = sorted(p for p in pts if (p[0] > 0 or not xlog) and (p[1] > 0 or not ylog))
        if not pts:
            continue
        coords = ' '.join(f'{xaxis(x):.1f},{yaxis(y):.1f}' for x, y in pts)
        if len(pts) > 1:
            svg.add(f'<polyline points="{coords}" fill="none" stroke="{colour}" stroke-width="1.8"/>')
        for x, y in pts:
            svg.marker(marker, xaxis(x), yaxis(y), colour)
        entries.append((label, colour, marker, None))
    for j, (label, x) in enumerate(vlines):
        colour = '#555'
        svg.line(xaxis(x), top, xaxis(x), bottom, colour, 1.4, '6,4')
        entries.append((label, colour, None, '6,4'))
    if entries:
        longest = 22 + 7.2 * max(len(e[0]) for e in entries)
        lx = right - longest - 16 if legend_at == 'right' else left + 14
        legend(svg, entries, lx, top + 22)
    if note:
        svg.text(left, height - 8, note, size=10, anchor='start', colour='#555')
    svg.write(path)


def bar_chart(path, groups, bars, title, xlabel, note=None):
    """groups: (label, [value per bar kind]); bars: names of the bar kinds. Log x."""
    bar_h, gap = 11, 9
    label_w = 8 + 6.6 * max(len(g[0]) for g in groups)
    left = int(max(150, label_w))
    width = left + 560
    group_h = bar_h * len(bars) + gap
    top = 40 + 16 * len(bars) + 12
    bottom = top + group_h * len(groups)
    height = bottom + 80
    right = width - 60
    values = [v for _, vs in groups for v in vs if v]
    xaxis = Axis(values, True, left, right)
    svg = Svg(width, height)
    svg.text(width / 2, 24, title, size=15, weight='bold')
    for value, label in xaxis.ticks():
        x = xaxis(value)
        svg.line(x, top, x, bottom, '#ddd' if label else '#f3f3f3')
        svg.line(x, bottom, x, bottom + (6 if label else 3))
        if label:
            svg.text(x, bottom + 20, label, size=11)
    base = xaxis(10.0 ** xaxis.lo)
    for i, (label, vs) in enumerate(groups):
        y0 = top + gap / 2 + i * group_h
        svg.text(left - 8, y0 + bar_h * len(bars) / 2 + 4, label, size=11, anchor='end')
        for k, v in enumerate(vs):
            y = y0 + k * bar_h
            if not v:
                svg.text(left + 4, y + bar_h - 2, 'n/a', size=9, anchor='start', colour='#777')
                continue
            svg.add(f'<rect x="{base:.1f}" y="{y:.1f}" width="{xaxis(v) - base:.1f}" '
                    f'height="{bar_h - 1}" fill="{COLOURS[k % len(COLOURS)]}"/>')
            svg.text(xaxis(v) + 4, y + bar_h - 2, f'{v:.3g}', size=9, anchor='start')
    svg.add(f'<rect x="{left}" y="{top}" width="{right - left}" height="{bottom - top}" '
            f'fill="none" stroke="#000"/>')
    svg.text((left + right) / 2, bottom + 42, xlabel, size=13)
    for k, name in enumerate(bars):
        y = 40 + 16 * k
        svg.add(f'<rect x="{left}" y="{y}" width="14" height="10" fill="{COLOURS[k % len(COLOURS)]}"/>')
        svg.text(left + 20, y + 9, name, size=11, anchor='start')
    if note:
        svg.text(10, height - 10, note, size=10, anchor='start', colour='#555')
    svg.write(path)


# ---------------------------------------------------------------- the inputs' checks
ERROR_COLUMNS = ['method', 'model', 'parameter', 'points_or_samples', 'seconds', 'rms_relative_error']
COLUMNS = {
    'performance': ['kind', 'size', 'cells', 'threads', 'points', 'total_s', 'points_per_s',
                    'chain_points_per_s_per_core'],
    'error': ERROR_COLUMNS,
    'error_tetrahedra': ERROR_COLUMNS,
    'error_brain': ERROR_COLUMNS,
    'error_segmented': ERROR_COLUMNS,
    'mappers': ['what', 'data', 'resolution', 'first_render_s', 'next_render_s', 'notes'],
}


def problems_of(kind, rows):
    """What is wrong with an input's rows (an empty list: nothing)."""
    missing = [c for c in COLUMNS[kind] if c not in (rows[0] if rows else {})]
    if missing:
        return [f'missing columns {missing}']
    out = []

    def finite(row, key, positive=False, allow_empty=False):
        value = number(row.get(key))
        if value is None and allow_empty and not (row.get(key) or '').strip():
            return
        if value is None or not math.isfinite(value) or (value <= 0 if positive else value < 0):
            out.append(f'row {rows.index(row) + 2}: {key} = {row.get(key)!r} is not a finite '
                       f'{"positive" if positive else "non-negative"} number')

    if kind == 'performance':
        sampled = [r for r in rows if r['kind'] in ('regular', 'tetrahedra')]
        if not sampled:
            out.append('no regular or tetrahedra rows')
        for r in sampled:
            for key in ('cells', 'threads', 'points', 'total_s', 'points_per_s', 'chain_points_per_s_per_core'):
                finite(r, key, positive=True)
    elif kind.startswith('error'):
        for r in rows:
            finite(r, 'points_or_samples', positive=True)
            finite(r, 'seconds')
            finite(r, 'rms_relative_error')
        for model in MODELS:
            if not any(r['model'] == model and r['method'] not in ('ExactReference', 'RayIntegration')
                       for r in rows):
                out.append(f'no sampler rows for {model}')
    elif kind == 'mappers':
        for r in rows:
            empty = not (r['first_render_s'] or '').strip() and not (r['next_render_s'] or '').strip()
            if empty and not (r['notes'] or '').strip():
                out.append(f'row {rows.index(r) + 2}: {r["what"]} has no times and no note why')
            finite(r, 'first_render_s', positive=True, allow_empty=True)
            finite(r, 'next_render_s', positive=True, allow_empty=True)
    return out


# ---------------------------------------------------------------- the three CSVs
def throughput(rows, out):
    series = {}
    for row in rows:
        if row.get('kind') not in ('regular', 'tetrahedra'):
            continue
        cells, rate = number(row.get('cells')), number(row.get('chain_points_per_s_per_core'))
        threads = int(number(row.get('threads')) or 1)
        if cells and rate:
            name = 'regular grids' if row['kind'] == 'regular' else 'tetrahedral meshes'
            label = f'{name}, {threads} thread{"s" if threads > 1 else ""}'
            series.setdefault(label, []).append((cells, rate / 1e6))
    if not series:
        print('performance.csv: no regular/tetrahedra rows; skipped')
        return 0
    order = sorted(series, key=lambda s: (not s.startswith('regular'), s))
    line_plot(os.path.join(out, 'throughput.svg'), [(s, series[s]) for s in order],
              'Metropolis sampling throughput against grid size',
              'grid cells (log scale)', 'chain throughput (M points / s / core)',
              xlog=True, ylog=False,
              note='tornado, VelocityMagnitude funnel; (N - 1000) points / (t_N - t_set-up), '
                   'per core (performance.py)')
    return 1


METHODS = ['Metropolis-Exact', 'Metropolis-Paper', 'Independent', 'RayIntegration']
MODELS = ['XRay', 'Illuminant', 'AttenuatedIlluminant']


def error_vs_time(rows, out, suffix='', scene='tornado 256^3', source='error_vs_time.csv'):
    missing = {'method', 'model', 'seconds', 'rms_relative_error'} - set(rows[0] if rows else {})
    if missing:
        print(f'error_vs_time.csv: missing columns {sorted(missing)}; skipped')
        return 0
    written = 0
    models = [m for m in MODELS if any(r['model'] == m for r in rows)]
    models += sorted({r['model'] for r in rows} - set(models))
    for model in models:
        data = [r for r in rows if r['model'] == model]
        methods = [m for m in METHODS if any(r['method'] == m for r in data)]
        methods += sorted({r['method'] for r in data} - set(methods) - {'ExactReference'})
        series, vlines = [], []
        for method in methods:
            pts = [(number(r['seconds']), number(r['rms_relative_error'])) for r in data
                   if r['method'] == method]
            series.append((method, [(x, y) for x, y in pts if x and y and x > 0 and y > 0]))
        for r in data:
            if r['method'] == 'ExactReference':
                s, e = number(r['seconds']), number(r['rms_relative_error'])
                if s and s > 0 and e and e > 0:
                    series.append(('ExactReference', [(s, e)]))
                elif s and s > 0:
                    vlines.append((f'exact reference ({s:.3g} s)', s))
        if not any(pts for _, pts in series):
            print(f'error_vs_time.csv: no positive points for {model}; skipped')
            continue
        line_plot(os.path.join(out, f'error_vs_time_{model.lower()}{suffix}.svg'), series,
                  f'Error against time: {model}, {scene}', 'time (s, log scale)',
                  'RMS relative error (log scale)', xlog=True, ylog=True, vlines=vlines,
                  note=f'{scene}; RMS relative error of the image against the exact '
                       f'reference ({source})')
        written += 1
    return written


def error_vs_time_tetrahedra(rows, out):
    return error_vs_time(rows, out, '_tetrahedra', 'tornado 64^3 as 1.25M tetrahedra',
                  'error_vs_time_tetrahedra.csv')


def error_vs_time_brain(rows, out):
    return error_vs_time(rows, out, '_brain', 'brain MRI 197 x 233 x 189',
                         'error_vs_time_brain.csv')


def error_vs_time_segmented(rows, out):
    return error_vs_time(rows, out, '_segmented', 'MRI labels (a thin shell) 197 x 233 x 189',
                         'error_vs_time_segmented.csv')


def volume_mappers(rows, out):
    groups = []
    for row in rows:
        first, nxt = number(row.get('first_render_s')), number(row.get('next_render_s'))
        if first is None and nxt is None:
            print(f"volume_mappers.csv: {row.get('what')} has no times ({row.get('notes')}); left out")
            continue
        data = row.get('data', '')
        short = 'tets' if 'tetra' in data else 'grid'
        what = row.get('what', '').replace('Metropolis sampling + ', 'ours: ')
        dims = data.split()[1] if len(data.split()) > 1 else ''
        groups.append((f'{what} ({short} {dims})', [first, nxt]))
    if not groups:
        print('volume_mappers.csv: no rows with times; skipped')
        return 0
    resolution = rows[0].get('resolution', '')
    bar_chart(os.path.join(out, 'volume_mappers.svg'), groups,
              ['first render (incl. set-up; ours: sampling + image)',
               'next render (camera moved; ours: re-projection)'],
              f'VTK volume mappers and Metropolis sampling, {resolution} image',
              'seconds (log scale, best of 3)',
              note='OpenGL mappers ran on Mesa llvmpipe (software) under Xvfb; see '
                   'volume_mappers.csv and volume_mappers_machine.txt')
    return 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--root', default=os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))), help='the repository root')
    parser.add_argument('--output', default=None, help='folder for the SVGs (Docs/images)')
    parser.add_argument('--performance', default=None, help='performance.csv')
    parser.add_argument('--error', default=None, help='error_vs_time.csv')
    parser.add_argument('--error-tetrahedra', default=None, help='error_vs_time_tetrahedra.csv')
    parser.add_argument('--mappers', default=None, help='volume_mappers.csv')
    parser.add_argument('--error-brain', default=None,
                        help='error_vs_time_brain.csv (MetropolisErrorVsTime --volume brain)')
    parser.add_argument('--error-segmented', default=None,
                        help='error_vs_time_segmented.csv (--volume segmented)')
    args = parser.parse_args()
    bench = os.path.join(args.root, 'Testing', 'Benchmarks')
    out = args.output or os.path.join(args.root, 'Docs', 'images')
    jobs = [('performance', args.performance or os.path.join(bench, 'performance.csv'), throughput),
            ('error', args.error or os.path.join(bench, 'error_vs_time.csv'), error_vs_time),
            ('error_tetrahedra', args.error_tetrahedra or os.path.join(bench, 'error_vs_time_tetrahedra.csv'),
             error_vs_time_tetrahedra),
            ('mappers', args.mappers or os.path.join(bench, 'volume_mappers.csv'), volume_mappers)]
    # The real volumes need ../shared/data to measure: plotted when their CSV is given or
    # is in Testing/Benchmarks.
    for kind, name, plot in (('error_brain', 'error_vs_time_brain.csv', error_vs_time_brain),
                             ('error_segmented', 'error_vs_time_segmented.csv',
                              error_vs_time_segmented)):
        given = getattr(args, kind)
        if given or os.path.exists(os.path.join(bench, name)):
            jobs.append((kind, given or os.path.join(bench, name), plot))
    failures = []
    for kind, path, plot in jobs:
        if not os.path.exists(path):
            failures.append(f'{path}: not found')
            continue
        rows = read_csv(path)
        problems = problems_of(kind, rows) if rows else ['no rows']
        if problems:
            failures += [f'{path}: {p}' for p in problems]
            continue
        if plot(rows, out) < 1:
            failures.append(f'{path}: gave no plot')
    if failures:
        print('FAILED:\n  ' + '\n  '.join(failures))
        return 1
    print('All inputs present and well-formed.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
