import csv,sys
from collections import defaultdict
rows=list(csv.DictReader(open(sys.argv[1])))
T=defaultdict(list)
for r in rows: T[int(r['task'])].append(r)
for t,rs in sorted(T.items()):
    bb=float(rs[0]['best_known']); kn=float(rs[0]['kcd_norm'])
    for key in ['lm_resid','b_lm']:
        order=sorted(range(len(rs)),key=lambda i: float(rs[i][key]))
        ranks=[order.index(i)+1 for i in range(len(rs)) if float(rs[i]['polish_b'])<=1.01*bb]
        print(t,key,'hit ranks',sorted(ranks))
    pol=min(float(r['polish_b']) for r in rs); pl=min(float(r['plain_b']) for r in rs) if rs[0]['plain_b']!='nan' else float('nan')
    print(t,'best/bk polish-from-LM %.4f plain %.4f ; bk/kcd %.4f; min lm_resid %.3g; min b_lm/bk %.3f'%(pol/bb,pl/bb,bb/kn,min(float(r['lm_resid']) for r in rs),min(float(r['b_lm']) for r in rs)/bb))
