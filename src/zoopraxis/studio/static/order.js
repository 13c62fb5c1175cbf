// The path override of the ordering screen: the motion path as a row of cut-outs to drag
// into another order, a button to take one off the path, the snapshots off it to add back,
// and the Eq. 2-5 energy of the edited path (POST /api/order/energy) beside the optimiser's,
// live while editing. "Save path" writes it as out/motion.json (PUT /api/order); "Reset"
// puts the optimiser's path back in the row.

const TERMS = ["local", "uniformity", "distinction"];

function el(tag, props = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (key === "dataset") Object.assign(node.dataset, value);
    else if (key in node) node[key] = value;
    else node.setAttribute(key, value);
  }
  node.append(...children);
  return node;
}

const fmt = (v) => (v == null ? "\u2013" : v.toFixed(4));
const signed = (v) => {  // "+0.0123", "-0.0123"; what rounds to zero is "+0.0000"
  const text = Math.abs(v).toFixed(4);
  return (v < 0 && Number(text) !== 0 ? "-" : "+") + text;
};

export class PathEditor {
  // box: the element it fills; calls: { energy(body), save(body), act(label, work), update(data), say(text) }
  constructor(box, calls) {
    this.box = box;
    this.calls = calls;
    this.data = null;
    this.loaded = null;     // the motion.json the draft started from (its order and cycle)
    this.draft = null;      // { order: [...], cycle }
    this.optimised = null;  // { order, cycle, energy } of the last ordering
    this.energy = null;
    this.asked = 0;         // the latest energy request (older answers are ignored)
    this.drag = null;
  }

  // The studio's state changed: start again from motion.json when it is another one.
  show(data) {
    this.data = data;
    const motion = data.motion;
    const usable = new Set(data.snapshots.filter((s) => !s.excluded && s.has_mask).map((s) => s.id));
    const key = motion ? JSON.stringify([motion.order, motion.cycle, !!motion.override]) : null;
    if (key !== this.loaded) {
      this.loaded = key;
      this.draft = motion ? { order: [...motion.order], cycle: motion.cycle } : null;
      this.optimised = motion && !motion.override && motion.energy
        ? { order: [...motion.order], cycle: motion.cycle, energy: motion.energy } : this.optimised;
      this.energy = null;
    }
    this.left = [];
    if (this.draft) {  // a snapshot deleted or excluded since: off the edited path, said
      this.left = this.draft.order.filter((id) => !usable.has(id));
      this.draft.order = this.draft.order.filter((id) => usable.has(id));
    }
    if (this.draft && (this.energy === null || this.left.length)) this.refresh();
    this.render();
  }

  snapshot(id) {
    return this.data.snapshots.find((s) => s.id === id);
  }

  get dirty() {
    const m = this.data?.motion;
    return !!m && (m.cycle !== this.draft.cycle || m.order.join("\n") !== this.draft.order.join("\n"));
  }

  // Ask for the energy of the draft; only the latest answer is shown.
  async refresh() {
    const asked = ++this.asked;
    const body = { order: [...this.draft.order], cycle: this.draft.cycle };
    try {
      const answer = await this.calls.energy(body);
      if (asked !== this.asked) return;
      this.energy = answer.energy;
      this.error = null;
      // the last ordering's path, recorded with the distances: the optimiser's beside a saved override
      if (answer.optimised && this.data.motion?.override) this.optimised = answer.optimised;
    } catch (e) {
      if (asked !== this.asked) return;
      this.energy = null;
      this.error = e.message;
    }
    this.renderEnergy();
  }

  changed() {
    this.renderRow();
    this.renderEnergy();
    this.refresh();
  }

  render() {
    this.box.replaceChildren();
    if (!this.draft || this.data.motion?.trivial) {
      this.box.hidden = true;
      return;
    }
    this.box.hidden = false;
    const cycle = el("select", { id: "path-cycle", title: "The edited path: an open path (half) or a loop (full)" },
      el("option", { value: "half", textContent: "half" }), el("option", { value: "full", textContent: "full" }));
    cycle.value = this.draft.cycle;
    cycle.addEventListener("change", () => { this.draft.cycle = cycle.value; this.changed(); });
    const save = el("button", { id: "path-save", className: "primary", textContent: "Save path",
      title: "Write this path as out/motion.json (render and animate use it)" });
    save.addEventListener("click", () => this.save());
    const reset = el("button", { id: "path-reset", textContent: "Reset", title: "Back to the optimiser's path" });
    reset.addEventListener("click", () => this.reset());
    this.row = el("ol", { id: "path-row", className: "path-row", "aria-label": "The motion path: drag to reorder" });
    this.off = el("div", { id: "path-off", className: "path-off" });
    this.energyBox = el("div", { id: "path-energy", className: "path-energy", role: "status" });
    this.box.append(
      el("h3", { textContent: "Edit the path" }),
      el("p", { className: "hint", textContent: "Drag a snapshot (or arrow keys) to reorder; \u00d7 (or Delete) takes it off the path; + puts one back." }),
      el("div", { className: "row" }, el("label", {}, "Cycle ", cycle), save, reset),
      this.row, this.off, this.energyBox);
    this.renderRow();
    this.renderEnergy();
  }

  thumb(id) {
    const s = this.snapshot(id);
    const img = el("img", { alt: "", draggable: false });
    if (s?.cutout) img.src = s.cutout;
    return img;
  }

  renderRow() {
    const outliers = new Set(this.data.motion?.outliers || []);
    this.row.replaceChildren(...this.draft.order.map((id, k) => {
      const remove = el("button", { className: "remove", textContent: "\u00d7", title: `Take ${id} off the path` });
      remove.addEventListener("click", () => {
        this.draft.order = this.draft.order.filter((s) => s !== id);
        this.changed();
      });
      const li = el("li", { dataset: { id }, className: outliers.has(id) ? "outlier" : "", title: id },
        this.thumb(id), el("span", { className: "pos", textContent: String(k + 1) }),
        el("span", { className: "id", textContent: id }), remove);
      li.tabIndex = 0;
      li.addEventListener("pointerdown", (e) => this.startDrag(e, li));
      li.addEventListener("keydown", (e) => this.key(e, id));
      return li;
    }));
    const on = new Set(this.draft.order);
    const off = this.data.snapshots.filter((s) => !s.excluded && s.has_mask && !on.has(s.id));
    this.off.replaceChildren(el("span", { className: "hint", textContent: off.length ? "Off the path: " : "Every snapshot is on the path." }),
      ...off.map((s) => {
        const add = el("button", { className: "add" + (outliers.has(s.id) ? " outlier" : ""), dataset: { id: s.id },
          title: `Put ${s.id} back at the end of the path${outliers.has(s.id) ? " (an outlier of the graph)" : ""}` },
          this.thumb(s.id), el("span", { textContent: `+ ${s.id}` }));
        add.addEventListener("click", () => { this.draft.order.push(s.id); this.changed(); });
        return add;
      }));
  }

  renderEnergy() {
    const box = this.energyBox;
    if (!box) return;
    box.replaceChildren();
    const e = this.energy;
    const o = this.optimised?.energy;
    const line = (label, value, cls = "") => el("tr", { className: cls }, el("th", { textContent: label }),
      el("td", { textContent: fmt(value?.yours) }), el("td", { textContent: fmt(value?.optimiser) }),
      el("td", { textContent: value?.yours == null || value?.optimiser == null ? "\u2013"
        : signed(value.yours - value.optimiser) }));
    const table = el("table", { className: "energy" },
      el("thead", {}, el("tr", {}, el("th", { textContent: "Eq. 5" }), el("th", { textContent: "this path" }),
        el("th", { textContent: "optimiser" }), el("th", { textContent: "difference" }))),
      el("tbody", {}, line("total", { yours: e?.total, optimiser: o?.total }, "total"),
        ...TERMS.map((t) => line(t, { yours: e?.[t], optimiser: o?.[t] }))));
    box.append(table);
    const notes = [];
    if (this.error) notes.push(this.error);
    if (this.left?.length) notes.push(`${this.left.join(", ")} no longer take(s) part: off the path`);
    if (this.dirty) notes.push("unsaved");
    else if (this.data.motion?.override) notes.push("saved: your path (render and animate use it)");
    if (notes.length) box.append(el("p", { className: this.error ? "hint error" : "hint", textContent: notes.join("; ") }));
    box.dataset.total = e ? String(e.total) : "";
  }

  // Dragging: the thumbnail follows the pointer through the row; the energy is asked for
  // at each new place.
  startDrag(e, li) {
    if (e.button !== 0 || e.target.closest("button")) return;
    e.preventDefault();
    this.drag = { id: li.dataset.id, pointer: e.pointerId };
    li.classList.add("dragging");
    this.row.setPointerCapture(e.pointerId);
    const move = (ev) => this.moveDrag(ev);
    const end = () => {
      this.row.removeEventListener("pointermove", move);
      this.row.removeEventListener("pointerup", end);
      this.row.removeEventListener("pointercancel", end);
      this.drag = null;
      this.renderRow();
    };
    this.row.addEventListener("pointermove", move);
    this.row.addEventListener("pointerup", end);
    this.row.addEventListener("pointercancel", end);
  }

  // The keyboard: arrow keys move the focused snapshot, Delete takes it off the path.
  key(e, id) {
    const from = this.draft.order.indexOf(id);
    const step = { ArrowLeft: -1, ArrowUp: -1, ArrowRight: 1, ArrowDown: 1 }[e.key];
    if (step && from + step >= 0 && from + step < this.draft.order.length) {
      e.preventDefault();
      const order = [...this.draft.order];
      [order[from], order[from + step]] = [order[from + step], order[from]];
      this.draft.order = order;
      this.changed();
      this.row.children[from + step].focus();
    } else if (e.key === "Delete" || e.key === "Backspace") {
      e.preventDefault();
      this.draft.order = this.draft.order.filter((s) => s !== id);
      this.changed();
    }
  }

  moveDrag(e) {
    if (!this.drag) return;
    const items = [...this.row.children];
    let best = -1, bestDistance = Infinity;
    items.forEach((item, k) => {
      const r = item.getBoundingClientRect();
      const d = Math.hypot(e.clientX - (r.left + r.width / 2), e.clientY - (r.top + r.height / 2));
      if (d < bestDistance) { best = k; bestDistance = d; }
    });
    const from = this.draft.order.indexOf(this.drag.id);
    if (best < 0 || best === from) return;
    const order = this.draft.order.filter((s) => s !== this.drag.id);
    order.splice(best, 0, this.drag.id);
    this.draft.order = order;
    const node = items[from];
    this.row.insertBefore(node, best > from ? items[best].nextSibling : items[best]);
    [...this.row.children].forEach((item, k) => { item.querySelector(".pos").textContent = String(k + 1); });
    this.renderEnergy();
    this.refresh();
  }

  reset() {
    const o = this.optimised;
    if (!o) {
      this.calls.say("No optimiser's path recorded: run the ordering", true);
      return;
    }
    this.draft = { order: [...o.order], cycle: o.cycle };
    this.render();
    this.refresh();
    this.calls.say("The optimiser's path (save it to use it)");
  }

  save() {
    return this.calls.act("Saving the path", async () => {
      const data = await this.calls.save({ order: [...this.draft.order], cycle: this.draft.cycle });
      this.calls.update(data);
      this.calls.say(`Saved a ${data.motion.cycle} path of ${data.motion.order.length} snapshot(s): energy ${data.energy.total.toFixed(4)}`);
    });
  }
}
