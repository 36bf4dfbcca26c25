import re,sys
log=open(sys.argv[1]).read()
br=[];hits=[];tot=[];lm=[];pol=[];rep=[];ev=[];lmit=[];ik=[]
for m in re.finditer(r'task (\d+): reps ([\d.]+) ms; LM ([\d.]+) ms \((\d+) residual, (\d+) derivative, (\d+) IK evals\); polish (\d+) searches ([\d.]+) ms (\d+) B evals, hits (\d+), best/bk ([\d.inf]+).*total ([\d.]+) ms',log):
    rep.append(float(m.group(2)));lm.append(float(m.group(3)));pol.append(float(m.group(8)));hits.append(int(m.group(10)));br.append(float(m.group(11)));tot.append(float(m.group(12)));ev.append(int(m.group(9)));lmit.append(int(m.group(4)));ik.append(int(m.group(6)))
n=len(hits)
import statistics
print('median %.4f worst %.4f'%(statistics.median(br),max(br)),end='; ')
print('%s: hits %s tasks %d/%d; mean core-ms/task: reps %.0f LM %.0f polish %.0f total %.0f (max %.0f); per task: LM residual evals %d, IK evals %d, polish B evals %d'%(sys.argv[1],hits,sum(1 for h in hits if h),n,sum(rep)/n,sum(lm)/n,sum(pol)/n,sum(tot)/n,max(tot),sum(lmit)/n,sum(ik)/n,sum(ev)/n))
