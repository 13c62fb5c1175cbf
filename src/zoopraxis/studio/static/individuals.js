// Each individual's own motion settings in the animation panel (animation.individuals.<id>
// of project.json): its cycle rate (cycles per second; blank: the animation's), speed along
// its trajectory, size at the path's end, and where on its path it starts (offset, pixels).
// Each change is saved at once through PUT /api/snapshots/<id>/motion.
import { api } from "./api.js";

const FIELDS = [
  { key: "rate", head: "cycles/s", title: "Motion cycles per second; blank: the animation's", step: 0.25, min: 0, blank: true },
  { key: "speed", head: "px/s", title: "Pixels per second along its trajectory", step: 10, min: 0, value: 0 },
  { key: "scale_end", head: "scale at end", title: "Its size at the path's end against its start", step: 0.1, min: 0.1, value: 1 },
  { key: "offset", head: "offset px", title: "Where on its path it stands at the start (pixels along the path)", step: 10, value: 0 },
];

export class Individuals {
  // table: the element the table goes in; page: {act, say, update} of main.js
  constructor(table, page) {
    this.table = table;
    this.page = page;
  }

  render(data) {
    const rows = data.snapshots.filter((s) => !s.excluded);
    this.table.replaceChildren();
    if (!rows.length) return;
    const head = document.createElement("tr");
    for (const [text, title] of [["animal", ""], ...FIELDS.map((f) => [f.head, f.title])]) {
      const th = document.createElement("th");
      th.textContent = text;
      th.title = title;
      head.append(th);
    }
    this.table.append(head);
    const individuals = data.project.animation.individuals;
    for (const s of rows) {
      const motion = individuals[s.id] || {};
      const tr = document.createElement("tr");
      tr.dataset.id = s.id;
      const name = document.createElement("td");
      name.textContent = s.id;
      name.title = s.id;
      tr.append(name);
      for (const f of FIELDS) {
        const input = Object.assign(document.createElement("input"), { type: "number", step: f.step, title: f.title });
        if (f.min !== undefined) input.min = f.min;
        input.name = f.key;
        const v = motion[f.key];
        input.value = v === null || v === undefined ? (f.blank ? "" : f.value) : v;
        if (f.blank) {
          input.placeholder = String(data.project.animation.rate);
          input.title = `${f.title} (${data.project.animation.rate})`;
        }
        input.addEventListener("change", () => this.save(s.id, f, input));
        const td = document.createElement("td");
        td.append(input);
        tr.append(td);
      }
      this.table.append(tr);
    }
  }

  save(id, field, input) {
    const text = input.value.trim();
    const value = text === "" && field.blank ? null : Number(text);
    if (value !== null && !Number.isFinite(value)) {
      this.page.say(`${id}: ${field.key}: expected a number, got '${text}'`, true);
      return;
    }
    this.page.act("Saving", async () => {
      this.page.update(await api.editMotion(id, { [field.key]: value }));
      this.page.say(`${id}: ${field.key} ${value === null ? "from the animation" : value} saved`);
    });
  }
}
