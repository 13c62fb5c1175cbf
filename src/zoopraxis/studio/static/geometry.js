// Plane geometry for the page's marks: circles as polygons, point in polygon, a stroke
// clipped to a box. Points are [x, y] pixels of the picture, origin at the centre of the
// top-left pixel, y down (as project.json has them).

// A circle as a polygon of n vertices, each clamped into the picture (width x height), so a
// circle over the picture's edge becomes its part inside (project.json holds polygons).
export function circlePolygon(cx, cy, r, width, height, n = 24) {
  const clamp = (v, hi) => Math.round(Math.min(Math.max(v, -0.5), hi - 0.5) * 100) / 100;
  const out = [];
  for (let k = 0; k < n; k++) {
    const a = (2 * Math.PI * k) / n;
    out.push([clamp(cx + r * Math.cos(a), width), clamp(cy + r * Math.sin(a), height)]);
  }
  return out;
}

// Whether [x, y] lies inside the polygon (even-odd rule).
export function inPolygon([x, y], polygon) {
  let inside = false;
  for (let i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
    const [xi, yi] = polygon[i], [xj, yj] = polygon[j];
    if ((yi > y) !== (yj > y) && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

// A stroke dragged past the edge of a box [x0, y0, x1, y1]: the runs of it inside the box
// (a stroke leaving and coming back is two), each cut where it crosses the edge. The box is
// shrunk to whole pixels, as the extraction rounds it.
export function clipToBox(points, box) {
  const [x0, y0, x1, y1] = [Math.ceil(box[0]), Math.ceil(box[1]), Math.floor(box[2]), Math.floor(box[3])];
  const inside = ([x, y]) => x >= x0 && x <= x1 && y >= y0 && y <= y1;
  const round = ([x, y]) => [Math.round(x * 10) / 10, Math.round(y * 10) / 10];
  // where the segment a -> b crosses the box's edge (Liang-Barsky), as [entry, exit] points
  const cut = (a, b) => {
    let t0 = 0, t1 = 1;
    const d = [b[0] - a[0], b[1] - a[1]];
    for (const [p, q] of [[-d[0], a[0] - x0], [d[0], x1 - a[0]], [-d[1], a[1] - y0], [d[1], y1 - a[1]]]) {
      if (p === 0) { if (q < 0) return null; continue; }
      const t = q / p;
      if (p < 0) t0 = Math.max(t0, t); else t1 = Math.min(t1, t);
      if (t0 > t1) return null;
    }
    const at = (t) => [Math.min(Math.max(a[0] + t * d[0], x0), x1), Math.min(Math.max(a[1] + t * d[1], y0), y1)];
    return [at(t0), at(t1)];
  };
  const runs = [];
  let run = null;
  points.forEach((p, i) => {
    if (i === 0) {
      if (inside(p)) run = [p];
      return;
    }
    const a = points[i - 1];
    if (inside(a) && inside(p)) { run.push(p); return; }
    const c = cut(a, p);
    if (inside(a)) {                     // leaving
      run.push(c[1]);
      runs.push(run);
      run = null;
    } else if (inside(p)) {              // coming in
      run = [c[0], p];
    } else if (c) runs.push([c[0], c[1]]);  // crossing a corner
  });
  if (run) runs.push(run);
  return runs.map((r) => r.map(round));
}
