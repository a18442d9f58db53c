import argparse, glob, json, re
# Rows of docs/results.md, "Wrong loop closures"; run in the folder of outlier_table.sh.
# Error: joint mean residual (per robot pooled when the robots are not in one frame); in
# brackets its change against the clean run of the same selection; then wrong closures
# rejected / injected, and the share of the pipeline's own closures dropped.
ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument('--seeds', default='1-10', help='seed range, e.g. 1-5 (only these are averaged)')
ap.add_argument('--selections', default='none,guard,gnc,pcm,sequential')
args = ap.parse_args()
lo, hi = (int(x) for x in args.seeds.split('-'))
runs = {}
for d in glob.glob('out-*/metrics.json'):
  m = re.match(r'out-(none|guard|gnc|pcm|sequential)-(clean|flip|alias|group)-([0-9.]+)-(.+)-(\d+)/', d)
  if not m: continue
  j = json.load(open(d))
  est = j['estimate']
  e = est['joint']['mean_m'] if est.get('joint') else est['mean_m']
  o = j['outliers']
  runs[m.groups()] = (e, o['injected'], o['rejected'], o['real_closures_dropped'], j['constraints'])
sels = [s for s in args.selections.split(',') if any(k[0] == s for k in runs)]
conds = [('clean', '0')] + [(k, f) for k in ['flip', 'alias', 'group'] for f in ['0.1', '0.2', '0.3']]
print('| scenario | outliers | ' + ' | '.join(f'{s}: error (m), wrong rejected, correct dropped' for s in sels) + ' |')
print('|---|---|' + '---|' * len(sels))
for sc in ['supermarket', 'warehouse-both-ways']:
  # Seeds every selection shown has run, so that all columns average the same datasets.
  seeds = sorted(n for n in range(lo, hi + 1)
                 if all((s, 'clean', '0', sc, str(n)) in runs for s in sels))
  for kind, f in conds:
    cells = []
    for s in sels:
      rows = [runs[(s, kind, f, sc, str(n))] for n in seeds if (s, kind, f, sc, str(n)) in runs]
      clean = [runs[(s, 'clean', '0', sc, str(n))] for n in seeds if (s, 'clean', '0', sc, str(n)) in runs]
      if not rows:
        cells.append('-'); continue
      err = sum(r[0] for r in rows) / len(rows)
      inj = sum(r[1] for r in rows); rej = sum(r[2] for r in rows)
      cons = sum(r[4] for r in rows); real = sum(r[3] for r in rows)
      cell = f'{err:.3f}'
      if clean and kind != 'clean':
        c = sum(r[0] for r in clean) / len(clean)
        cell += f' ({100 * (err / c - 1):+.0f} %)'
      cell += f', {rej}/{inj}' if inj else ', -'
      cell += f', {100 * real / cons:.1f} %' if cons else ''
      cells.append(cell)
    label = 'clean' if kind == 'clean' else f'{kind} {int(float(f) * 100)} %'
    print(f'| {sc} ({len(seeds)} seeds) | {label} | ' + ' | '.join(cells) + ' |')
