// The refinement's marks (paper sections 3.1, 4.1, 4.3, Fig. 5), drawn on a canvas laid over
// the picture editor's: on the reference snapshot the user drags circles (or clicks polygons)
// round the stable outline points and round the appearance regions; on any snapshot draws labelled auxiliary
// contours, one colour a side. Each is saved at once through PUT /api/refine (so undo and
// redo take it back); the panel lists them, each with a delete button.
// Points are [x, y] pixels of the picture, origin at the centre of the top-left pixel, y
// down (as project.json has them).
import { api } from "./api.js";
import { circlePolygon, inPolygon } from "./geometry.js";

export const MARK_HINTS = {
  stable: "Drag a circle out from a stable part of the reference's outline (head, tail), or click a polygon's corners: the points inside fix each pose.",
  appearance: "Drag a circle, or click a polygon's corners (Esc drops it), round a part of the reference whose look every snapshot takes.",
  auxiliary: "Draw a contour along a leg of the selected snapshot, labelled with its side (left / right): matching keeps the sides apart.",
};
const TOOLS = new Set(Object.keys(MARK_HINTS));
export const SIDE_COLOURS = { left: "#2f8cff", right: "#ff8c1a", other: "#e8e8e8" };
const STABLE = "#19e68c", APPEARANCE = "#d65cff", DRAFT = "#ffe14d";

export function sideOf(label) {
  return /left/i.test(label) ? "left" : /right/i.test(label) ? "right" : "other";
}

export class Marks {
  // picture: the editor's canvas; panel: the section the marks are listed in;
  // page: {act, say, update, state, selected} of main.js
  constructor(picture, panel, page) {
    this.picture = picture;
    this.page = page;
    this.tool = null;
    this.draft = null;
    this.outline = { id: null, version: null, points: [] };
    this.canvas = document.createElement("canvas");
    this.canvas.id = "marks-canvas";
    this.canvas.setAttribute("aria-label", "The refinement's marks");
    picture.after(this.canvas);
    this.ctx = this.canvas.getContext("2d");
    new ResizeObserver(() => this.place()).observe(picture);
    this.canvas.addEventListener("pointerdown", (e) => this.down(e));
    this.canvas.addEventListener("pointermove", (e) => this.move(e));
    this.canvas.addEventListener("pointerup", () => this.up());
    this.canvas.addEventListener("dblclick", () => this.closePolygon());
    document.addEventListener("keydown", (e) => {
      if (e.key === "Escape" && this.polygon) { this.polygon = null; this.draw(); }
    });
    document.querySelectorAll("input[name=tool]").forEach((input) =>
      input.addEventListener("change", () => this.use(TOOLS.has(input.value) ? input.value : null)));
    this.buildPanel(panel);
  }

  buildPanel(panel) {
    const el = (tag, props = {}, ...children) => {
      const e = Object.assign(document.createElement(tag), props);
      e.append(...children);
      return e;
    };
    this.info = el("p", { id: "marks-info", className: "hint" });
    this.label = el("input", { id: "aux-label", type: "text", value: "left legs", size: 12 });
    const side = (name) => {
      const input = el("input", { type: "radio", name: "aux-side", value: name, checked: name === "left" });
      input.addEventListener("change", () => { this.label.value = `${name} legs`; this.draw(); });
      const swatch = el("span", { className: "swatch" });
      swatch.style.background = SIDE_COLOURS[name];
      return el("label", {}, input, swatch, ` ${name}`);
    };
    this.list = el("ul", { id: "marks-list" });
    panel.append(el("h2", { textContent: "Refinement marks" }), this.info,
      el("div", { className: "row" }, "Auxiliary side:", side("left"), side("right"), el("label", {}, "label ", this.label)),
      this.list);
  }

  // where the overlay sits: exactly over the picture, at its resolution
  place() {
    const p = this.picture;
    if (this.canvas.width !== p.width || this.canvas.height !== p.height) {
      this.canvas.width = p.width;
      this.canvas.height = p.height;
    }
    Object.assign(this.canvas.style, { left: `${p.offsetLeft}px`, top: `${p.offsetTop}px`, width: p.style.width,
      height: p.style.height });
    this.draw();
  }

  use(tool) {
    this.tool = tool;
    this.draft = null;
    this.polygon = null;  // the corners clicked so far: {tool, id, points}
    this.canvas.classList.toggle("active", !!tool);
    this.draw();
  }

  project() { return this.page.state.data?.project; }

  // the snapshot the regions go on: where they are marked; else the selected one (it becomes
  // the reference); else the first on the motion path (refine's own choice)
  reference() {
    const data = this.page.state.data;
    if (!data) return null;
    const p = data.project;
    const marked = p.stable_region?.snapshot || p.appearance_regions?.snapshot;
    const id = marked || (this.page.selected()?.has_mask ? this.page.selected().id : data.motion?.order?.[0]);
    const snap = data.snapshots.find((s) => s.id === id) || null;
    return snap && { snap, marked: !!marked };
  }

  async render() {
    const ref = this.reference();
    if (ref?.snap.has_mask && (ref.snap.id !== this.outline.id || ref.snap.mask !== this.outline.version)) {
      this.outline = { id: ref.snap.id, version: ref.snap.mask, points: [] };
      try {
        const { points } = await api.outline(ref.snap.id);
        if (this.outline.id === ref.snap.id) this.outline.points = points;
      } catch (e) {
        this.outline.points = [];
      }
    } else if (!ref?.snap.has_mask) this.outline = { id: null, version: null, points: [] };
    this.place();
    this.renderPanel();
  }

  stableCount(polygons) {
    return this.outline.points.filter((q) => polygons.some((poly) => inPolygon(q, poly))).length;
  }

  renderPanel() {
    const p = this.project();
    if (!p) return;
    const ref = this.reference();
    const stable = p.stable_region?.polygons || [];
    const first = this.page.state.data.motion?.order?.[0];
    this.info.textContent = !ref ? "Select a snapshot with a mask: the regions are marked on the reference."
      : ref.marked ? `Reference: ${ref.snap.id} (the regions are marked on it)`
        + (this.outline.points.length && stable.length ? `; stable: ${this.stableCount(stable)} of ${this.outline.points.length} outline points` : "")
      : `Nothing marked: a circle on ${ref.snap.id} makes it the reference (unmarked, refine takes `
        + (first ? `the first on the motion path, ${first})` : "the first on the motion path, once ordered)");
    this.canvas.dataset.stablePoints = String(this.stableCount(stable));
    this.list.replaceChildren();
    const item = (colour, text, remove) => {
      const li = document.createElement("li");
      const swatch = document.createElement("span");
      swatch.className = "swatch";
      swatch.style.background = colour;
      const button = document.createElement("button");
      button.textContent = "\u00d7";
      button.title = "Delete this mark";
      button.className = "danger";
      button.addEventListener("click", remove);
      li.append(swatch, ` ${text} `, button);
      this.list.append(li);
    };
    for (const [key, colour, name] of [["stable_region", STABLE, "stable"], ["appearance_regions", APPEARANCE, "appearance"]]) {
      const region = p[key];
      (region?.polygons || []).forEach((poly, k) => item(colour, `${name} ${k + 1} on ${region.snapshot}`
        + (key === "stable_region" ? ` (${this.stableCount([poly])} points)` : ""), () => this.removeRegion(key, k)));
    }
    for (const [sid, contours] of Object.entries(p.auxiliary)) {
      contours.forEach((c, k) => item(SIDE_COLOURS[sideOf(c.label)], `${sid}: ${c.label} (${c.xy.length} points)`,
        () => this.save({ auxiliary: { [sid]: contours.filter((_, j) => j !== k) } }, `${sid}: ${c.label} deleted`)));
    }
    if (!this.list.children.length) {
      const li = document.createElement("li");
      li.className = "hint";
      li.textContent = "nothing marked: refine chooses the stable points from the data";
      this.list.append(li);
    }
  }

  save(body, done) {
    return this.page.act("Saving the marks", async () => {
      this.page.update(await api.marks(body));
      this.page.say(done);
    });
  }

  removeRegion(key, k) {
    const region = this.project()[key];
    const polygons = region.polygons.filter((_, j) => j !== k);
    this.save({ [key]: polygons.length ? { snapshot: region.snapshot, polygons } : null },
      `${key === "stable_region" ? "stable" : "appearance"} region ${k + 1} deleted`);
  }

  point(event) {
    const r = this.canvas.getBoundingClientRect();
    const x = (event.clientX - r.left) * (this.canvas.width / r.width) - 0.5;
    const y = (event.clientY - r.top) * (this.canvas.height / r.height) - 0.5;
    const clamp = (v, hi) => Math.round(Math.min(Math.max(v, -0.5), hi - 0.5) * 10) / 10;
    return [clamp(x, this.canvas.width), clamp(y, this.canvas.height)];
  }

  down(event) {
    const { state, say } = this.page;
    if (!this.tool || !state.data) return;
    if (this.tool === "auxiliary") {
      const sel = this.page.selected();
      if (!sel || sel.image !== state.picture) { say("Select the snapshot the contour is drawn on first", true); return; }
      this.draft = { tool: "auxiliary", id: sel.id, points: [this.point(event)] };
    } else {
      const ref = this.reference();
      if (!ref || !ref.snap.has_mask) { say("Select a snapshot with a mask: the regions are marked on the reference", true); return; }
      if (ref.snap.image !== state.picture) {
        say(`The regions are marked on ${ref.snap.id} (picture ${ref.snap.image}): open it, or delete them first`, true);
        return;
      }
      this.draft = { tool: this.tool, id: ref.snap.id, centre: this.point(event), radius: 0 };
    }
    this.canvas.setPointerCapture(event.pointerId);
    this.draw();
  }

  move(event) {
    const d = this.draft;
    if (!d) return;
    const p = this.point(event);
    if (d.tool === "auxiliary") {
      const last = d.points[d.points.length - 1];
      if (Math.hypot(p[0] - last[0], p[1] - last[1]) >= 2) d.points.push(p);
    } else d.radius = Math.hypot(p[0] - d.centre[0], p[1] - d.centre[1]);
    this.draw();
  }

  up() {
    const d = this.draft;
    this.draft = null;
    if (!d) return;
    const p = this.project();
    if (d.tool === "auxiliary") {
      const label = this.label.value.trim();
      if (d.points.length < 2) { this.page.say("Drag along the leg: a contour needs at least 2 points", true); this.draw(); return; }
      if (!label || label === "outline") { this.page.say("Give the contour a label (e.g. left legs)", true); this.draw(); return; }
      const contours = [...(p.auxiliary[d.id] || []), { label, xy: d.points }];
      this.save({ auxiliary: { [d.id]: contours } }, `${d.id}: auxiliary contour '${label}' saved`);
      return;
    }
    if (d.radius < 3) { this.corner(d); return; }  // a click: a polygon's corner
    if (this.polygon) { this.page.say("Finish the polygon first (click its first corner), or press Esc", true); this.draw(); return; }
    this.saveRegion(d.tool, d.id, circlePolygon(d.centre[0], d.centre[1], d.radius, this.canvas.width, this.canvas.height));
  }

  corner(d) {
    const scale = this.canvas.width / (this.canvas.getBoundingClientRect().width || this.canvas.width);
    const poly = this.polygon?.tool === d.tool ? this.polygon : (this.polygon = { tool: d.tool, id: d.id, points: [] });
    const [first, last] = [poly.points[0], poly.points[poly.points.length - 1]];
    const near = (q) => q && Math.hypot(q[0] - d.centre[0], q[1] - d.centre[1]) < 8 * scale;
    if (poly.points.length >= 3 && near(first)) this.closePolygon();
    else if (!near(last)) poly.points.push(d.centre);
    this.draw();
  }

  closePolygon() {
    const poly = this.polygon;
    if (!poly || poly.points.length < 3) return;
    this.polygon = null;
    this.saveRegion(poly.tool, poly.id, poly.points);
  }

  saveRegion(tool, id, poly) {
    const p = this.project();
    const d = { tool, id };
    const key = d.tool === "stable" ? "stable_region" : "appearance_regions";
    const polygons = [...(p[key]?.snapshot === d.id ? p[key].polygons : []), poly];
    const inside = this.stableCount([poly]);
    this.save({ [key]: { snapshot: d.id, polygons } }, d.tool === "stable"
      ? `${d.id}: stable region saved (${inside} outline point(s) in it)` : `${d.id}: appearance region saved`);
  }

  draw() {
    const ctx = this.ctx, data = this.page.state.data;
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    if (!data) return;
    const scale = this.canvas.width / (this.canvas.getBoundingClientRect().width || this.canvas.width);
    const lw = Math.max(1.5, 2 * scale);
    const at = (q) => [q[0] + 0.5, q[1] + 0.5];
    const p = data.project, picture = this.page.state.picture;
    const onHere = (sid) => data.snapshots.find((s) => s.id === sid)?.image === picture;
    const path = (points, closed) => {
      ctx.beginPath();
      points.map(at).forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
      if (closed) ctx.closePath();
    };
    const regions = [];
    for (const [key, colour] of [["appearance_regions", APPEARANCE], ["stable_region", STABLE]]) {
      if (!p[key] || !onHere(p[key].snapshot)) continue;
      p[key].polygons.forEach((poly) => {
        path(poly, true);
        ctx.fillStyle = colour + "33";
        ctx.fill();
        ctx.strokeStyle = colour;
        ctx.lineWidth = lw;
        ctx.setLineDash(key === "appearance_regions" ? [6 * scale, 4 * scale] : []);
        ctx.stroke();
        ctx.setLineDash([]);
      });
      if (key === "stable_region") regions.push(...p[key].polygons);
    }
    if (this.polygon && onHere(this.polygon.id)) {  // the polygon being clicked
      const colour = this.polygon.tool === "stable" ? STABLE : APPEARANCE;
      path(this.polygon.points, false);
      ctx.strokeStyle = DRAFT;
      ctx.lineWidth = lw;
      ctx.stroke();
      this.polygon.points.forEach((q, k) => {
        ctx.beginPath();
        ctx.arc(...at(q), (k ? 3 : 5) * scale, 0, 2 * Math.PI);
        ctx.fillStyle = k ? DRAFT : colour;
        ctx.fill();
      });
    }
    const d = this.draft;
    const circle = d && d.tool !== "auxiliary" && d.radius > 0
      ? circlePolygon(d.centre[0], d.centre[1], d.radius, this.canvas.width, this.canvas.height, 48) : null;
    if (circle) {
      path(circle, true);
      ctx.strokeStyle = DRAFT;
      ctx.lineWidth = lw;
      ctx.setLineDash([5 * scale, 3 * scale]);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    // the reference's outline points: those in a stable region green, those in the one being drawn yellow
    const drafting = circle && d.tool === "stable" ? circle
      : this.polygon?.tool === "stable" && this.polygon.points.length >= 3 ? this.polygon.points : null;
    const showOutline = this.outline.points.length && onHere(this.outline.id) && (this.tool || regions.length);
    if (showOutline) {
      for (const q of this.outline.points) {
        const [x, y] = at(q);
        const drafted = drafting && inPolygon(q, drafting);
        const stable = regions.some((poly) => inPolygon(q, poly));
        ctx.beginPath();
        ctx.arc(x, y, (drafted || stable ? 3.2 : 1.8) * scale, 0, 2 * Math.PI);
        ctx.fillStyle = drafted ? DRAFT : stable ? STABLE : "rgba(255,255,255,.75)";
        ctx.fill();
        if (drafted || stable) { ctx.strokeStyle = "#000"; ctx.lineWidth = 0.8 * scale; ctx.stroke(); }
      }
      if (circle && d.tool === "stable") {
        const n = this.stableCount([circle]);
        const [cx, cy] = at(d.centre);
        this.text(`${n} point(s)`, cx - 24 * scale, cy - d.radius - 22 * scale, DRAFT, scale);  // above the circle
      }
    }
    const contours = Object.entries(p.auxiliary).filter(([sid]) => onHere(sid));
    if (d?.tool === "auxiliary") contours.push([d.id, [{ label: this.label.value, xy: d.points }]]);
    for (const [sid, items] of contours) {
      for (const c of items) {
        if (c.xy.length < 1) continue;
        const colour = SIDE_COLOURS[sideOf(c.label)];
        path(c.xy, false);
        ctx.strokeStyle = "rgba(0,0,0,.6)";
        ctx.lineWidth = lw * 2.6;
        ctx.lineCap = ctx.lineJoin = "round";
        ctx.stroke();
        ctx.strokeStyle = colour;
        ctx.lineWidth = lw * 1.4;
        ctx.stroke();
        const [x, y] = at(c.xy[0]);
        this.text(`${sid}: ${c.label}`, x + 6 * scale, y - 10 * scale, colour, scale);
      }
    }
  }

  text(words, x, y, colour, scale) {
    const ctx = this.ctx;
    const size = Math.round(12 * scale);
    ctx.font = `${size}px system-ui, sans-serif`;
    ctx.textBaseline = "top";
    const width = ctx.measureText(words).width;
    x = Math.min(Math.max(x, 3 * scale), this.canvas.width - width - 3 * scale);  // kept on the picture
    y = Math.min(Math.max(y, 2 * scale), this.canvas.height - size - 2 * scale);
    ctx.fillStyle = "rgba(0,0,0,.65)";
    ctx.fillRect(x - 3 * scale, y - 2 * scale, width + 6 * scale, size + 4 * scale);
    ctx.fillStyle = colour;
    ctx.fillText(words, x, y);
  }
}
