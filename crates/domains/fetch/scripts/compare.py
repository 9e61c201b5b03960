"""Compare the reference's runs (reference_rae.sh output) with ours (examples/figures output):
python3 compare.py REF.txt OURS.txt [WORST]: success ratio and efficiency, paired by problem, 95 % intervals."""
import sys, collections, math
ref = collections.defaultdict(list)
for line in open(sys.argv[1]):
    parts = line.split(None, 2)
    if len(parts) < 3: continue
    p, rest = parts[0], parts[2].strip().strip('|').strip()
    if rest == 'TIMEOUT': ref[p].append(None); continue
    stacks = [('v2 ' + s).split() for s in rest.replace('|', ' ').split('v2') if s.strip()]
    ref[p].append([(int(s[1]), float(s[6])) for s in stacks])
ours = {}
for line in open(sys.argv[2]):
    n, roots, sr, eff = line.split(); ours[n] = (int(roots), float(sr), float(eff))
em = set('problem%d' % i for i in list(range(25, 49)) + list(range(108, 124)))
rows = []
timeouts = 0
for p, runs in ref.items():
    ok = [r for r in runs if r]
    timeouts += len(runs) - len(ok)
    if not ok or p not in ours: continue
    sr = sum(sum(x[0] for x in r) for r in ok) / sum(len(r) for r in ok)
    eff = sum(sum(x[1] for x in r) / len(r) for r in ok) / len(ok)
    rows.append((p, p in em, sr, eff, ours[p][1], ours[p][2]))
def ci(xs):
    n = len(xs); m = sum(xs) / n
    v = sum((x - m) ** 2 for x in xs) / (n - 1) if n > 1 else 0
    return m, 1.96 * math.sqrt(v / n)
print('reference timeouts (runs without output):', timeouts)
for name, sel in [('all', lambda r: True), ('fetch only', lambda r: not r[1]), ('with emergency', lambda r: r[1])]:
    rs = [r for r in rows if sel(r)]
    a = ci([r[2] for r in rs]); b = ci([r[4] for r in rs]); c = ci([r[3] for r in rs]); d = ci([r[5] for r in rs])
    dsr = ci([r[4] - r[2] for r in rs]); deff = ci([r[5] - r[3] for r in rs])
    print(f'{name:15s} n={len(rs):3d} SR ref {a[0]:.3f} ours {b[0]:.3f} (diff {dsr[0]:+.3f} ± {dsr[1]:.3f}) | eff ref {c[0]:.4f} ours {d[0]:.4f} (diff {deff[0]:+.4f} ± {deff[1]:.4f})')
if len(sys.argv) > 3:
    for r in sorted(rows, key=lambda r: -abs(r[4] - r[2]))[:int(sys.argv[3])]:
        print('  %-11s em=%d SR ref %.2f eff ref %.4f | SR ours %.2f eff ours %.4f' % r)
