"""Where a tag map's error is: each tag's error against tags.csv, broken down by how it was read.

Usage: python3 scripts/tag_tail_breakdown.py DATASET TAGS_CSV [DATASET TAGS_CSV ...] [--estimated]
The tags are compared as written (map-tags along --ground-truth, or a SLAM map whose frame was
aligned: pass --align ESTIMATED_CSV once per pair to apply the rigid alignment of that
trajectory to ground truth). The read geometry (distances, sides, places) is taken along the
true trajectory, since it describes what the reader physically saw. Categories (a tag may be in
several):
  few reads        fewer than 10 detecting inquiries
  one place        all detecting inquiries within 1 m of each other (one robot, one instant)
  one robot        detected by one robot only, in one pass (detections within 30 s)
  one side         the bearings from the tag to its detecting poses span less than 90 degrees
  long range       the nearest detecting pose is more than 2 m from the true tag
  reflection range the nearest detecting pose is more than 4 m away (the simulator's direct
                   path reaches ~6 m on boresight but ~1-2 m off it; beyond 4 m most reads of
                   a rack-side tag are its 1/d^2 reflection term)
  multimodal       the posterior has more than one mode (modes column)
  weak             read by less than a quarter of the inquiries within 1.5 m of it (a gain proxy)
  unplaced         state column says unplaced
"""
import csv, json, math, sys
from collections import defaultdict


def read_rows(path):
  with open(path) as f:
    return [r for r in csv.DictReader(line for line in f if not line.startswith('#'))]


def align_fn(dataset, estimated):
  """Rigid 2-D alignment (Umeyama without scale) of estimated poses to ground truth at stamps."""
  gt = defaultdict(list)
  for r in read_rows(dataset + '/ground_truth.csv'):
    gt[r['robot']].append((float(r['t']), float(r['x']), float(r['y'])))
  src, dst = [], []
  for r in read_rows(estimated):
    g = gt.get(r['robot'])
    if not g: continue
    t = float(r['t'])
    # nearest ground-truth sample
    lo, hi = 0, len(g) - 1
    while lo < hi:
      mid = (lo + hi) // 2
      if g[mid][0] < t: lo = mid + 1
      else: hi = mid
    src.append((float(r['x']), float(r['y'])))
    dst.append((g[lo][1], g[lo][2]))
  n = len(src)
  ms = [sum(p[i] for p in src) / n for i in (0, 1)]
  md = [sum(p[i] for p in dst) / n for i in (0, 1)]
  sxx = sxy = 0.0
  for (a, b), (c, d) in zip(src, dst):
    a -= ms[0]; b -= ms[1]; c -= md[0]; d -= md[1]
    sxx += a * c + b * d
    sxy += a * d - b * c
  th = math.atan2(sxy, sxx)
  ct, st = math.cos(th), math.sin(th)
  tx = md[0] - (ct * ms[0] - st * ms[1])
  ty = md[1] - (st * ms[0] + ct * ms[1])
  return lambda x, y: (ct * x - st * y + tx, st * x + ct * y + ty)


def analyse(dataset, tags_csv, align=None):
  truth = {r['epc'].upper(): (float(r['x']), float(r['y'])) for r in read_rows(dataset + '/tags.csv')}
  gt = defaultdict(list)
  for r in read_rows(dataset + '/ground_truth.csv'):
    gt[r['robot']].append((float(r['t']), float(r['x']), float(r['y'])))
  def pose_at(robot, t):
    g = gt[robot]
    lo, hi = 0, len(g) - 1
    while lo < hi:
      mid = (lo + hi) // 2
      if g[mid][0] < t: lo = mid + 1
      else: hi = mid
    return g[lo][1], g[lo][2]
  inquiries = []  # (robot, t, x, y, set of epcs)
  with open(dataset + '/rfid.jsonl') as f:
    for line in f:
      line = line.strip()
      if not line or line.startswith('#'): continue
      q = json.loads(line)
      epcs = set()
      for counts in q['reads'].values():
        epcs.update(e.upper() for e, c in counts.items() if c > 0)
      x, y = pose_at(q['robot'], q['t'])
      inquiries.append((q['robot'], q['t'], x, y, epcs))
  # A coarse spatial hash of inquiry positions for the "weak" proxy.
  cells = defaultdict(list)
  for i, (_, _, x, y, _) in enumerate(inquiries):
    cells[(int(math.floor(x / 1.5)), int(math.floor(y / 1.5)))].append(i)
  seen = defaultdict(list)
  for i, q in enumerate(inquiries):
    for e in q[4]: seen[e].append(i)
  out = []
  for r in read_rows(tags_csv):
    epc = r['epc'].upper()
    if epc not in truth: continue
    tx, ty = truth[epc]
    x, y = float(r['x']), float(r['y'])
    if align: x, y = align(x, y)
    err = math.hypot(x - tx, y - ty)
    det = seen.get(epc, [])
    if not det: continue
    dists = [math.hypot(inquiries[i][2] - tx, inquiries[i][3] - ty) for i in det]
    xs = [inquiries[i][2] for i in det]; ys = [inquiries[i][3] for i in det]
    spread = max(math.hypot(xs[i] - xs[j], ys[i] - ys[j]) for i in (0, len(xs) - 1)
                 for j in range(len(xs))) if len(xs) > 1 else 0.0
    robots = {inquiries[i][0] for i in det}
    ts = sorted(inquiries[i][1] for i in det)
    one_pass = len(robots) == 1 and ts[-1] - ts[0] <= 30.0
    bearings = sorted(math.atan2(inquiries[i][3] - ty, inquiries[i][2] - tx) for i in det)
    gaps = [bearings[k + 1] - bearings[k] for k in range(len(bearings) - 1)]
    gaps.append(bearings[0] + 2 * math.pi - bearings[-1])
    span = 2 * math.pi - max(gaps)
    near = 0
    cx, cy = int(math.floor(tx / 1.5)), int(math.floor(ty / 1.5))
    for dx in (-1, 0, 1):
      for dy in (-1, 0, 1):
        for i in cells.get((cx + dx, cy + dy), []):
          near += math.hypot(inquiries[i][2] - tx, inquiries[i][3] - ty) <= 1.5
    near_det = sum(d <= 1.5 for d in dists)
    cov = (float(r['cov_xx']), float(r['cov_xy']), float(r['cov_yy']))
    tr, det2 = cov[0] + cov[2], cov[0] * cov[2] - cov[1] ** 2
    lmax = tr / 2 + math.sqrt(max(0.0, tr * tr / 4 - det2))
    out.append({
        'err': err,
        'few reads': len(det) < 10,
        'one place': spread <= 1.0,
        'one robot, one pass': one_pass,
        'one side': span < math.pi / 2,
        'long range': min(dists) > 2.0,
        'reflection range': min(dists) > 4.0,
        'multimodal': int(r.get('modes', '1') or 1) > 1,
        'weak': near > 0 and near_det < 0.25 * near,
        'unplaced': r.get('state', 'present') == 'unplaced',
        'r95': math.sqrt(5.991 * lmax),
        'inside': (lambda ex, ey: (cov[2] * ex * ex - 2 * cov[1] * ex * ey + cov[0] * ey * ey) /
                   max(det2, 1e-12) <= 5.991)(x - tx, y - ty),
    })
  return out


def main():
  args = sys.argv[1:]
  pairs = []
  i = 0
  while i < len(args):
    ds, tags = args[i], args[i + 1]
    i += 2
    align = None
    if i < len(args) and args[i] == '--align':
      align = align_fn(ds, args[i + 1])
      i += 2
    pairs.append((ds, tags, align))
  tags = []
  for ds, t, al in pairs: tags += analyse(ds, t, al)
  n = len(tags)
  errs = sorted(t['err'] for t in tags)
  total = sum(errs)
  p90 = errs[min(n - 1, int(0.9 * n))]
  mean = total / n
  print(f'{n} tags: mean {mean:.3f} m, median {errs[n // 2]:.3f} m, p90 {p90:.3f} m, '
        f'inside 95 % ellipse {100.0 * sum(t["inside"] for t in tags) / n:.1f} %, '
        f'mean 95 % radius {sum(t["r95"] for t in tags) / n:.3f} m')
  tail1 = [t for t in tags if t['err'] > 1.0]
  tailp = [t for t in tags if t['err'] > p90]
  print(f'tail: {len(tail1)} tags with error > 1 m ({100.0 * len(tail1) / n:.1f} %, '
        f'{100.0 * sum(t["err"] for t in tail1) / total:.0f} % of the summed error); '
        f'{len(tailp)} above p90')
  print()
  print('| cause | tags | mean error (m) | share of tags > 1 m | share of tags > p90 | '
        'error > 1 m among them | inside 95 % | adds to the mean (m) |')
  print('|---|---|---|---|---|---|---|---|')
  for k in ['few reads', 'one place', 'one robot, one pass', 'one side', 'long range',
            'reflection range', 'multimodal', 'weak', 'unplaced']:
    sel = [t for t in tags if t[k]]
    if not sel:
      print(f'| {k} | 0 | – | 0 % | 0 % | – | – | 0 |')
      continue
    e = sum(t['err'] for t in sel)
    print(f'| {k} | {len(sel)} | {e / len(sel):.2f} | '
          f'{100.0 * sum(t[k] for t in tail1) / max(1, len(tail1)):.0f} % | '
          f'{100.0 * sum(t[k] for t in tailp) / max(1, len(tailp)):.0f} % | '
          f'{100.0 * sum(t["err"] > 1.0 for t in sel) / len(sel):.0f} % | '
          f'{100.0 * sum(t["inside"] for t in sel) / len(sel):.0f} % | {e / n:.3f} |')
  rest = [t for t in tags if not any(t[k] for k in ['few reads', 'one place', 'long range',
                                                    'multimodal', 'weak'])]
  if rest:
    print(f'| none of few reads, one place, long range, multimodal, weak | {len(rest)} | '
          f'{sum(t["err"] for t in rest) / len(rest):.2f} | '
          f'{100.0 * sum(t in rest for t in tail1) / max(1, len(tail1)):.0f} % | | '
          f'{100.0 * sum(t["err"] > 1.0 for t in rest) / len(rest):.0f} % | '
          f'{100.0 * sum(t["inside"] for t in rest) / len(rest):.0f} % | '
          f'{sum(t["err"] for t in rest) / n:.3f} |')


if __name__ == '__main__':
  main()
