#!/usr/bin/python3
"""Within-piece spread of each run of a bench_lookahead out=DIR, per keypoint group, paired against the first run.

Usage: streamed-columns.py DIR RUN[,RUN...]  (RUN: a file-name part, e.g. lookahead15,refined,one-shot)
numpy only; a reading aid, not part of Ictus.
"""
import numpy as np, glob, sys, os

groups={'head':[0,1,2,3,4],'shoulders':[5,6],'elbows':[7,8],'left wrist':[9],'right wrist':[10],'hips':[11,12]}
d=sys.argv[1]; cols=sys.argv[2].split(',')
names=sorted(set(os.path.basename(f).split('.')[0] for f in glob.glob(d+'/*.npy')))
stats={c:[] for c in cols}
for n in names:
    for c in cols:
        m=np.load('%s/%s.%s.npy'%(d,n,c)).reshape(-1,13,2)
        stats[c].append([[m[:,j,k].std(0).mean() for k in (0,1)] for g,j in groups.items()])
for c in cols: stats[c]=np.array(stats[c])
print('%d pieces'%len(names))
print('%-12s'%'group'+''.join('%22s'%c for c in cols)+''.join('%26s'%(c+' - '+cols[0]) for c in cols[1:]))
for gi,g in enumerate(groups):
    row='%-12s'%g
    for c in cols: row+='%22s'%('%.3f / %.3f'%tuple(stats[c][:,gi].mean(0)))
    for c in cols[1:]:
        dd=stats[c][:,gi,1]-stats[cols[0]][:,gi,1]
        row+='%26s'%('y %+.3f +- %.3f'%(dd.mean(),dd.std(ddof=1)/np.sqrt(len(dd))))
    print(row)
