import numpy as np

from zoopraxis.extract._cuts import keep_animal
from zoopraxis.extract._strokes import claim_clicks, edge_cost, stroke_mask, touching


def _two_regions():
    img = np.zeros((80, 100, 3))
    img[:, 50:] = 180.0
    return img


def test_a_click_claims_its_region_up_to_the_edge():
    img = _two_regions()
    cost = edge_cost(img, 3.0)
    base = np.ones((80, 100), bool)  # the box-only result took everything
    claim = claim_clicks(cost, base, [(75.0, 40.0)], False, 2.0, 0.8)
    assert claim[40, 60:90].all()          # the flat right half around the click
    assert not claim[:, :49].any()         # never across the edge
    # a click agreeing with the base claims its brush disc only
    small = claim_clicks(cost, ~base, [(75.0, 40.0)], False, 2.0, 0.8)
    assert small.sum() == stroke_mask((80, 100), [[(75.0, 40.0)]], 2.0).sum()


def test_claim_reach_is_bounded_by_the_base_boundary():
    img = np.zeros((80, 100, 3))
    cost = edge_cost(img, 3.0)  # flat: geodesic = grid distance
    base = np.zeros((80, 100), bool)
    base[20:60, 20:80] = True               # 20 px from the click to the boundary
    claim = claim_clicks(cost, base, [(50.0, 40.0)], False, 2.0, 0.8)
    rows = np.flatnonzero(claim[:, 50])
    assert 14 <= 40 - rows[0] <= 16.5 and claim[base].sum() == claim.sum()


def test_holes_with_a_background_stroke_stay_open():
    fg = np.zeros((40, 40), bool)
    fg[5:35, 5:35] = True
    fg[10:15, 10:15] = False                 # a hole the user marked
    fg[25:28, 25:28] = False                 # a hole nobody marked
    bg = np.zeros_like(fg)
    bg[12, 12] = True
    out = keep_animal(fg, np.zeros_like(fg), bg)
    assert not out[10:15, 10:15].any() and out[25:28, 25:28].all()


def test_a_claim_walks_only_through_the_clicks_colours():
    # a thin light leg (3 px) on a dark ground whose edges do not stop the walk (a flat
    # cost: geodesic = grid distance), far from the box-only result
    img = np.full((80, 100, 3), 40.0)
    img[10:70, 49:52] = 200.0
    cost = np.ones((80, 100))
    base = np.zeros((80, 100), bool)
    base[:5] = True                          # the body, 35 px above the click: reach 28
    free = claim_clicks(cost, base, [(50.0, 40.0)], True, 1.0, 0.8)
    leg = claim_clicks(cost, base, [(50.0, 40.0)], True, 1.0, 0.8, img=img, tol=25.0)
    assert free[40, 60:75].all()             # without a colour limit it floods the ground
    assert leg[15:65, 49:52].all() and not leg[:, :49].any() and not leg[:, 52:].any()


def test_click_cuts_move_the_boundary_only_the_clicks_way():
    from zoopraxis.extract._extract import click_cuts

    rng = np.random.default_rng(0)
    img = np.clip(rng.normal(60.0, 4.0, (80, 100, 3)), 0, 255)
    img[20:60, 20:50] = np.clip(rng.normal(200.0, 4.0, (40, 30, 3)), 0, 255)  # the animal
    img[30:50, 60:90] = np.clip(rng.normal(200.0, 4.0, (20, 30, 3)), 0, 255)  # a second blob
    truth = np.zeros((80, 100), bool)
    truth[20:60, 20:50] = True
    box_only = truth.copy()
    box_only[20:60, 35:50] = False           # half the animal missed
    none = np.zeros_like(truth)
    clicked = np.zeros_like(truth)
    clicked[38:43, 40:45] = True
    out = click_cuts(img, box_only, box_only, [((42.0, 40.0), True)], clicked, none,
                     smoothness=10.0, components=(2, 2))
    assert out[truth].mean() > 0.97 and not out[~truth].any()  # the missed half, nothing else
    # a background click never adds foreground, even where the window's models would
    wrong = box_only | (np.abs(np.arange(100) - 75)[None] < 3)  # a strip of ground taken
    out = click_cuts(img, wrong, box_only, [((75.0, 70.0), False)], none, clicked,
                     smoothness=10.0, components=(2, 2))
    assert not (out & ~wrong).any() and not out[65:75, 72:78].any()


def test_only_the_changes_a_stroke_touches_are_kept():
    """The strokes' re-cut changed the box-only result in three places: the piece the click
    is in stays, the piece beside a claim stays, the far piece goes."""
    change = np.zeros((60, 90), bool)
    change[10:30, 10:30] = True   # around the click
    change[40:50, 12:20] = True   # beside the claim
    change[20:40, 60:80] = True   # far from every stroke: the colour models drifting
    seeds = np.zeros_like(change)
    seeds[18:22, 18:22] = True    # the click's brush
    seeds[50:54, 14:18] = True    # another click's claim, beside its piece (touching, not in it)
    kept = touching(change, seeds)
    assert kept[10:30, 10:30].all() and kept[40:50, 12:20].all()
    assert not kept[20:40, 60:80].any()
    assert not kept[~change].any()
    assert not touching(np.zeros_like(change), seeds).any()
