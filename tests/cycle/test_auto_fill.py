import numpy as np
from PIL import Image
from scipy import ndimage

from zoopraxis.cycle import decide_cycle, extremal_pair, fill_gaps, find_outliers
from zoopraxis.io import read_masks_folder
from zoopraxis.project.order import order_masks
from zoopraxis.shape import describe_masks, distance_matrix


def _decision(masks):
    d = distance_matrix(list(describe_masks(masks).values()))
    out = find_outliers(d)
    a, b = extremal_pair(d, inliers=~out)
    return decide_cycle(d, a, b, nodes=np.flatnonzero(~out))


def flock_masks(path):
    """The nine dark birds on white: threshold, one mask per component, padded."""
    grey = np.asarray(Image.open(path).convert("L")) < 128
    lab, _ = ndimage.label(grey, np.ones((3, 3)))
    out = {}
    for k, sl in enumerate(ndimage.find_objects(lab)):
        m = lab[sl] == k + 1
        if m.sum() >= 200:
            out[f"bird{k:02d}"] = np.pad(m, 5)
    return out


def test_auto_half_on_wing_flaps(data_dir):
    eagle = _decision(read_masks_folder(data_dir / "muybridge" / "eagle_flight"))
    assert eagle.cycle == "half"
    birds = flock_masks(data_dir / "groups" / "flock_of_birds_illustration.jpg")
    assert len(birds) == 9
    flock = _decision(birds)
    assert flock.cycle == "half" and flock.confidence > 0.75


def test_auto_full_on_gallop(data_dir):
    gallop = _decision(read_masks_folder(data_dir / "muybridge" / "horse_gallop"))
    assert gallop.cycle == "full" and gallop.confidence > 0.9


def test_flock_half_path_runs_between_the_extremes(data_dir):
    birds = flock_masks(data_dir / "groups" / "flock_of_birds_illustration.jpg")
    r = order_masks(birds, seed=0)
    assert r.cycle == "half"
    assert (r.order[0], r.order[-1]) in (r.extremes, r.extremes[::-1])
    assert len(r.order) >= 6


def test_fill_puts_back_only_missing_states():
    t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    x = np.column_stack([np.cos(t), np.sin(t)])
    x = np.vstack([x, x[3] + 0.01])  # node 12 duplicates node 3
    d = np.linalg.norm(x[:, None] - x[None], axis=2)
    # misses 4, 5, 6: 5 is two steps from the path and goes back between 3 and 7; 4 and 6
    # are then one step from it (a state the path already shows), and 12 duplicates 3
    path = [0, 1, 2, 3, 7, 8, 9, 10, 11]
    assert fill_gaps(d, path, range(13), closed=True) == [0, 1, 2, 3, 5, 7, 8, 9, 10, 11]
    assert fill_gaps(d, [0, 1, 2, 6, 7], range(8), closed=False) == [0, 1, 2, 4, 6, 7]
    assert fill_gaps(d, list(range(12)), range(13), closed=True) == list(range(12))
