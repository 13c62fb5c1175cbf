"""Masks and alphas of :func:`zoopraxis.extract.extract` on DAVIS frames, saved by one
version and compared bit for bit by another (issue 19: keeping the box-only state must not
change a single pixel).

Six frames of ``../shared/data/davis`` (a 200x200 box centred on the truth, or the truth's box
padded by 10%), each box only and after 1-3 simulated dots (:func:`zoopraxis.eval.extract.next_click`)
and a drawn background stroke: 27 results. The strokes are saved with the results, so the
compared version gets the same ones::

    PYTHONPATH=<old>/src python benchmarks/extract_reference.py save /tmp/ref.npz
    PYTHONPATH=<new>/src python benchmarks/extract_reference.py compare /tmp/ref.npz [nocache]

``nocache`` empties the box-only cache before every call (every call a miss); without it
the strokes of one frame are cut from one kept state. Exit status 1 when any differs.
"""
import json
import sys
from pathlib import Path

import numpy as np

from zoopraxis.eval.extract import next_click, padded_box
from zoopraxis.extract import extract
from zoopraxis.io import read_mask, read_picture

D = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "davis"
FR = [("bear", "00000"), ("camel", "00040"), ("rhino", "00020"), ("elephant", "00030"), ("goat", "00010"), ("flamingo", "00020")]

def box200(gt):
    from zoopraxis.io import mask_box
    gx0, gy0, gx1, gy1 = mask_box(gt)
    cy, cx = (gy0 + gy1) / 2, (gx0 + gx1) / 2
    h, w = gt.shape
    x0, y0 = min(max(0.0, cx - 100), w - 201.0), min(max(0.0, cy - 100), h - 201.0)
    return (x0, y0, x0 + 199, y0 + 199)

def cases():
    out = []
    for k, (seq, fr) in enumerate(FR):
        rgb = read_picture(D / seq / "frames" / f"{fr}.jpg").rgb
        gt = read_mask(D / seq / "masks" / f"{fr}.png")
        box = padded_box(gt) if k % 2 else box200(gt)
        out.append((f"{seq}/{fr}/boxonly", rgb, box, [], []))
        # clicks simulated against main's results (recorded in the npz so both sides use the same)
        out.append((f"{seq}/{fr}/clicks", rgb, box, None, gt))
    return out

if __name__ == "__main__":
    mode, path = sys.argv[1], sys.argv[2]
    if mode == "save":
        store, meta = {}, {}
        for name, rgb, box, fg, bg in cases():
            if fg is None:  # 1-3 simulated dots, then a drawn stroke
                gt = bg
                fg, bg = [], []
                r = extract(rgb, box)
                nclick = 1 + (len(meta) % 3)
                for j in range(nclick):
                    c = next_click(r.mask, gt)
                    if c is None:
                        break
                    (x, y), kind = c
                    x = min(max(x, box[0]), box[2]); y = min(max(y, box[1]), box[3])
                    (fg if kind == "fg" else bg).append([(float(x), float(y))])
                    r = extract(rgb, box, fg=fg, bg=bg)
                    store[f"{name}:{j}:mask"] = r.mask; store[f"{name}:{j}:alpha"] = r.alpha
                    meta[f"{name}:{j}"] = {"box": list(box), "fg": [list(map(list, l)) for l in fg], "bg": [list(map(list, l)) for l in bg]}
                # a drawn background stroke along the box's top-left corner region
                x0, y0 = box[0] + 3, box[1] + 3
                bg2 = bg + [[(x0, y0), (x0 + 30, y0 + 2), (x0 + 50, y0 + 10)]]
                r = extract(rgb, box, fg=fg, bg=bg2)
                store[f"{name}:drawn:mask"] = r.mask; store[f"{name}:drawn:alpha"] = r.alpha
                meta[f"{name}:drawn"] = {"box": list(box), "fg": [list(map(list, l)) for l in fg], "bg": [list(map(list, l)) for l in bg2]}
            else:
                r = extract(rgb, box)
                store[f"{name}:mask"] = r.mask; store[f"{name}:alpha"] = r.alpha
                meta[name] = {"box": list(box), "fg": [], "bg": []}
            print(name, flush=True)
        store["meta"] = np.array(json.dumps(meta))
        np.savez_compressed(path, **store)
        print(len(meta), "results saved")
    else:
        if len(sys.argv) > 3 and sys.argv[3] == "nocache":
            from zoopraxis.extract._boxcut import CACHE
            CACHE.size = 0  # every state dropped as soon as it is made
        ref = np.load(path)
        meta = json.loads(str(ref["meta"]))
        pics = {}
        bad = 0
        for key, m in meta.items():
            seq, fr = key.split("/")[:2]
            if (seq, fr) not in pics:
                pics[(seq, fr)] = read_picture(D / seq / "frames" / f"{fr}.jpg").rgb
            fg = [[tuple(p) for p in l] for l in m["fg"]]; bg = [[tuple(p) for p in l] for l in m["bg"]]
            r = extract(pics[(seq, fr)], tuple(m["box"]), fg=fg, bg=bg)
            same = np.array_equal(r.mask, ref[key + ":mask"]) and np.array_equal(r.alpha, ref[key + ":alpha"]) \
                and r.alpha.dtype == ref[key + ":alpha"].dtype
            bad += not same
            print(f"{key:40s} {'identical' if same else 'DIFFERENT'} fg={len(fg)} bg={len(bg)}", flush=True)
        print(f"{len(meta) - bad}/{len(meta)} bit-identical")
        sys.exit(1 if bad else 0)
