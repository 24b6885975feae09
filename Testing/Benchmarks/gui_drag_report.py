"""gui_drag.sh's helper (Debian's /usr/bin/python3: numpy, PIL).

  --locate shot.png        print the render view's box (x0 y0 x1 y1) in a screenshot: the
                           bounding box of ParaView 5.11's default background colour
  --report OUT MODEL ...   the table from OUT/MODEL/frames.tsv and drag.txt
"""
import os
import statistics
import sys


def locate(path):
    import numpy as np
    from PIL import Image
    img = np.asarray(Image.open(path).convert('RGB')).astype(int)
    # BlueGrayBackground (0.32, 0.34, 0.43)
    mask = (np.abs(img - np.array([82, 87, 110])).sum(axis=2) <= 6)
    rows = np.where(mask.sum(axis=1) >= 100)[0]
    cols = np.where(mask.sum(axis=0) >= 100)[0]
    if len(rows) == 0 or len(cols) == 0:
        h, w = mask.shape
        print(w // 4, h // 4, 3 * w // 4, 3 * h // 4)
        return
    print(cols[0], rows[0], cols[-1], rows[-1])


def read_frames(path):
    frames, events = [], []
    with open(path) as f:
        header = f.readline().split()
        for line in f:
            if line.startswith('#'):
                name, t = line[1:].split()
                events.append((name, float(t)))
                continue
            v = line.split()
            frames.append(dict(zip(header, [float(x) for x in v])))
    return frames, events


def timer_log(path):
    """Durations of the Start/End pairs in a timerlog.tsv, by event text."""
    spans, open_ = {}, {}
    try:
        lines = open(path).read().splitlines()
    except OSError:
        return spans
    for line in lines:
        _, kind, t, text = line.split('\t', 3)
        if kind == '1':
            open_.setdefault(text, []).append(float(t))
        elif kind == '2' and open_.get(text):
            spans.setdefault(text, []).append(float(t) - open_[text].pop())
    return spans


def report(out, models):
    rows = []
    for model in models:
        d = os.path.join(out, model)
        try:
            frames, events = read_frames(os.path.join(d, 'frames.tsv'))
            down, up = [float(x) for x in open(os.path.join(d, 'drag.txt')).read().split()]
        except (OSError, ValueError) as e:
            rows.append((model, 'no result: %s' % e))
            continue
        drag = [f for f in frames if down <= f['start'] <= up]
        after = [f for f in frames if f['start'] > up]
        # Renders that began before mouseup and ended after it count to the drag.
        fps = len(drag) / (up - down)
        times = [f['end'] - f['start'] for f in drag]
        inter = [f for f in drag if f['desired_update_rate'] > 1.0]
        used = sorted({int(f['points_used']) for f in drag})
        still = [f for f in after if f['desired_update_rate'] <= 1.0]
        last_end = max(f['end'] for f in frames)
        spans = timer_log(os.path.join(d, 'timerlog.tsv'))
        ir, sr = spans.get('Interactive Render', []), spans.get('Still Render', [])
        rows.append(dict(
            tl='%d, %.3f / %.3f; %.3f' % (len(ir), statistics.median(ir) if ir else 0,
                                          max(ir) if ir else 0, sr[-1] if sr else 0),
            model=model, drag_s=up - down, frames=len(drag), fps=fps,
            s_frame=statistics.median(times) if times else float('nan'),
            interval=(drag[-1]['start'] - drag[0]['start']) / (len(drag) - 1)
            if len(drag) > 1 else float('nan'),
            size='%dx%d' % (drag[0]['width'], drag[0]['height']) if drag else '?',
            s_frame_max=max(times) if times else float('nan'),
            interactive=len(inter), lod=sum(int(f['used_lod']) for f in drag),
            used=used, after=len(after),
            still_s=(still[-1]['end'] - still[-1]['start']) if still else float('nan'),
            lag=last_end - up,
            final_used=int(frames[-1]['points_used']),
            acc=int(frames[-1]['accumulations'] - frames[0]['accumulations'])
            if frames[0]['accumulations'] >= 0 else -1,
            inter_events=sum(1 for e in events if e[0] == 'StartInteractionEvent'),
            load=open(os.path.join(d, 'uptime.txt')).read().split('average:')[-1].strip()
            + (' (%s)' % ', '.join(open(os.path.join(d, 'build.txt')).read().split('\n')[:2])
               if os.path.exists(os.path.join(d, 'build.txt')) else '')))
    print_rows(rows)
    models_seen = []
    for r in rows:
        if isinstance(r, dict) and r['model'].rsplit('-r', 1)[0] not in models_seen:
            models_seen.append(r['model'].rsplit('-r', 1)[0])
    if len(models_seen) < len([r for r in rows if isinstance(r, dict)]):
        print()
        print('| model | runs | fps during drag: median (min-max) | s between drag frames: median '
              '| s in Render per drag frame: median | still render s: median (min-max) | lag '
              'after release s: median (min-max) | all drag frames interactive (rate 5) | '
              'LastPointsUsed during drag |')
        print('|' + ' --- |' * 9)
        for m in models_seen:
            rs = [r for r in rows if isinstance(r, dict) and r['model'].rsplit('-r', 1)[0] == m]
            med = lambda k: statistics.median(r[k] for r in rs)
            rng = lambda k: '%.2f (%.2f-%.2f)' % (med(k), min(r[k] for r in rs),
                                                  max(r[k] for r in rs))
            used = sorted({u for r in rs for u in r['used']})
            print('| %s | %d | %s | %.3f | %.3f | %s | %s | %s | %s |' % (
                m, len(rs), rng('fps'), med('interval'), med('s_frame'), rng('still_s'),
                rng('lag'), 'yes' if all(r['interactive'] == r['frames'] for r in rs) else 'NO',
                ', '.join(map(str, used)) if used != [-1] else 'n/a'))


def print_rows(rows):
    print('| model | view | drag frames (fps) | s between drag frames | s in render window '
          'Render (median / max) | drag frames with '
          'DesiredUpdateRate > 1 | LOD frames | LastPointsUsed during drag | renders after '
          'release | still render s | lag after release s | LastPointsUsed after | '
          'accumulations | Timer Log: Interactive Renders, median / max s; last Still Render s '
          '| load (1/5/15 min), build |')
    print('|' + ' --- |' * 15)
    for r in rows:
        if isinstance(r, tuple):
            print('| %s | %s |' % r)
            continue
        print('| %(model)s | %(size)s | %(frames)d in %(drag_s).2f s (%(fps).2f) | '
              '%(interval).3f | %(s_frame).3f / '
              '%(s_frame_max).3f | %(interactive)d of %(frames)d | %(lod)d | ' % r
              + ('%s' % ', '.join(map(str, r['used'])) if r['used'] != [-1] else 'n/a')
              + ' | %(after)d | %(still_s).3f | %(lag).2f | ' % r
              + ('%d' % r['final_used'] if r['final_used'] >= 0 else 'n/a')
              + ' | %s | %s | %s |' % (r['acc'] if r['acc'] >= 0 else 'n/a', r['tl'], r['load']))


if __name__ == '__main__':
    if sys.argv[1] == '--locate':
        locate(sys.argv[2])
    else:
        report(sys.argv[2], sys.argv[3:])
