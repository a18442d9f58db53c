import json, os
# Rows of docs/results.md, "places passed in the opposite direction"; run in the folder of
# opposite_direction_table.sh.
cfgs=['paper','guard','mirror-noguard','mirror']
print("| configuration | scenario | mean error (m) | worst seed (m) | seeds worse than odometry | mean odometry (m) | constraints | opposite-direction | dropped |")
print("|---|---|---|---|---|---|---|---|---|")
for sc in ['supermarket','sparse','warehouse-both-ways']:
  for c in cfgs:
    errs=[];odo=[];worse=0;cons=0;mir=0;drop=0
    for s in range(1,11):
      d=f'out-{c}-{sc}-{s}/metrics.json'
      if not os.path.exists(d): continue
      m=json.load(open(d))
      e=m['estimate']['joint']['mean_m'] if m['estimate']['joint'] else m['estimate']['mean_m']
      errs.append(e); odo.append(m['odometry']['mean_m']); worse+= e>m['odometry']['mean_m']
      cons+=m['constraints']; mir+=m.get('mirrored_constraints',0); drop+=m.get('closures_dropped',0)
    if not errs: continue
    n=len(errs)
    print(f"| {c} | {sc} ({n} seeds) | {sum(errs)/n:.3f} | {max(errs):.3f} | {worse} | {sum(odo)/n:.3f} | {cons/n:.0f} | {mir/n:.0f} | {drop/n:.0f} |")
