import csv,sys,re
from collections import defaultdict
f=sys.argv[1]
rows=list(csv.DictReader(open(f)))
log=open(f.replace('.csv','.log')).read()
rep_ms={int(m.group(1)):float(m.group(2)) for m in re.finditer(r'task (\d+): reps ([\d.]+) ms',log)}
lm_ms={int(m.group(1)):float(m.group(2)) for m in re.finditer(r'task (\d+): reps [\d.]+ ms; LM ([\d.]+) ms',log)}
scr={int(m.group(1)):float(m.group(2)) for m in re.finditer(r'task (\d+): screening \d+ iterations from every LM end: ([\d.]+) ms',log)}
T=defaultdict(list)
for r in rows: T[int(r['task'])].append(r)
key=sys.argv[2] if len(sys.argv)>2 else 'lm_resid'
print(f, 'rank by', key)
print('M   hits-per-task                      tasks  mean_ms(rep+LM+polish)  polish_evals/task')
for M in [5,10,20,30,40,60,100,400]:
    hits=[];ms=[];ev=[]
    for t,rs in sorted(T.items()):
        bb=float(rs[0]['best_known'])
        order=sorted(range(len(rs)),key=lambda i: float(rs[i][key]))[:M]
        h=sum(1 for i in order if float(rs[i]['polish_b'])<=1.01*bb)
        hits.append(h)
        ms.append(rep_ms[t]+lm_ms[t]+scr.get(t,0)+sum(float(rs[i]['polish_us']) for i in order)/1e3)
        ev.append(sum(int(rs[i]['polish_evals']) for i in order))
    print('%3d %s %2d %7.0f %7.0f'%(M,hits,sum(1 for h in hits if h),sum(ms)/len(ms),sum(ev)/len(ev)))
