// The studio page: pictures and snapshots, the editor, ordering, animation and preview.
import { api, follow } from "./api.js";
import { Editor, colourOf } from "./editor.js";
import { Preview } from "./preview.js";
import { clipToBox } from "./geometry.js";
import { Individuals } from "./individuals.js";
import { MARK_HINTS, Marks } from "./marks.js";
import { PathEditor } from "./order.js";
import { showProgress } from "./progress.js";

const $ = (id) => document.getElementById(id);
const state = { data: null, picture: null, selected: null, newSnapshot: false, busy: false };

const HINTS = {
  box: "Drag a box around one animal: its mask is extracted at once. With a snapshot selected the box replaces its box; press New snapshot to add one.",
  fg: "Paint over the animal where the mask misses it (a click is a dot).",
  bg: "Paint over what is not the animal but is in the mask (a click is a dot).",
  trajectory: "Click points of the selected individual's path; double-click or Finish trajectory to save it.",
  ...MARK_HINTS,
};

function say(text, error = false) {
  const status = $("status");
  status.textContent = text;
  status.title = text;
  status.classList.toggle("error", error);
}

async function act(label, work) {
  if (state.busy) return;
  state.busy = true;
  document.body.classList.add("busy");
  say(`${label}\u2026`);
  try {
    const result = await work();
    return result;
  } catch (e) {
    say(`${label}: ${e.message}`, true);
    return null;
  } finally {
    state.busy = false;
    document.body.classList.remove("busy");
  }
}

const editor = new Editor($("canvas"), {
  box: (box) => act("Extracting", async () => {
    const sel = selected();
    let data;
    if (sel && !state.newSnapshot && sel.image === state.picture) {
      data = await api.editSnapshot(sel.id, { box });
    } else {
      data = await api.addSnapshot({ image: state.picture, box });
      state.selected = data.id;
      state.newSnapshot = false;
    }
    update(data);
    const x = data.extraction;
    say(x ? `${x.id}: mask of ${x.pixels} px in ${x.seconds.toFixed(2)} s` : "Saved");
  }),
  stroke: (kind, points) => act("Extracting", async () => {
    const sel = selected();
    if (!sel || sel.image !== state.picture) throw new Error("select a snapshot of this picture first");
    const inside = sel.box ? clipToBox(points, sel.box) : [points];  // a stroke dragged past the box keeps its part inside
    if (!inside.length) throw new Error(`the ${kind} stroke is outside ${sel.id}'s box`);
    const data = await api.editSnapshot(sel.id, { [kind]: [...sel[kind], ...inside], brush: editor.brush });
    update(data);
    const x = data.extraction;
    say(x ? `${x.id}: mask of ${x.pixels} px in ${x.seconds.toFixed(2)} s` : "Saved");
  }),
  tooSmall: () => say("That box is too small; drag a larger one", true),
  trajectoryChanged: (points) => { $("selected-info").textContent = `trajectory: ${points.length} point(s)`; },
  finishTrajectory: () => finishTrajectory(),
});
const preview = new Preview($("preview-canvas"), $("play"), $("timeline"), $("frame-label"));
const page = { act, say, update: (data) => update(data), state, selected: () => selected() };
const marks = new Marks($("canvas"), $("refinement"), page);
const individuals = new Individuals($("individuals"), page);
const pathEditor = new PathEditor($("path-editor"), { energy: api.orderEnergy, save: api.saveOrder, act, update, say });

function selected() {
  return state.data?.snapshots.find((s) => s.id === state.selected) || null;
}

function update(data) {
  state.data = data;
  const { project } = data;
  if (!state.picture || !project.images.includes(state.picture)) state.picture = project.images[0];
  if (state.selected && !data.snapshots.some((s) => s.id === state.selected)) state.selected = null;
  $("project-name").textContent = data.name;
  $("undo").disabled = !data.history.undo;
  $("redo").disabled = !data.history.redo;
  $("cycle").value = project.cycle;
  for (const key of ["fps", "seconds", "rate"]) $(key).value = project.animation[key];
  const stale = data.snapshots.filter((s) => s.box && !s.excluded && !s.fresh).length;
  $("extract-stale").hidden = !stale;
  $("extract-stale").textContent = `Extract ${stale} changed mask(s)`;
  renderList();
  renderEditor();
  renderOrder();
  renderOutputs();
  marks.render();
  individuals.render(data);
}

function renderList() {
  const nav = $("pictures");
  nav.replaceChildren();
  const title = document.createElement("h2");
  title.textContent = "Pictures";
  nav.append(title);
  for (const image of state.data.images) {
    const h = document.createElement("h3");
    h.textContent = image.name;
    h.classList.toggle("current", image.name === state.picture);
    h.addEventListener("click", () => { state.picture = image.name; state.selected = null; update(state.data); });
    nav.append(h);
    const list = document.createElement("ul");
    state.data.snapshots.filter((s) => s.image === image.name).forEach((s, k) => {
      const li = document.createElement("li");
      li.dataset.id = s.id;
      if (state.data.project.animation.individuals[s.id]?.trajectory) {
        li.style.borderLeft = `4px solid ${colourOf(k)}`;  // its trajectory's colour on the picture
        li.title = "its trajectory is drawn in this colour";
      }
      li.classList.toggle("selected", s.id === state.selected);
      const thumb = document.createElement("img");
      thumb.alt = "";
      if (s.cutout) thumb.src = s.cutout;
      const id = document.createElement("span");
      id.className = "id";
      id.textContent = s.id;
      const chip = document.createElement("span");
      chip.className = "chip " + (s.excluded ? "off" : s.has_mask ? (s.fresh ? "ok" : "stale") : "");
      chip.textContent = s.excluded ? "excluded" : s.has_mask ? (s.fresh ? "mask" : "stale") : "no mask";
      li.append(thumb, id, chip);
      li.addEventListener("click", () => {
        state.picture = s.image;
        state.selected = s.id;
        state.newSnapshot = false;
        editor.clearPath();
        update(state.data);
      });
      list.append(li);
    });
    if (!list.children.length) {
      const li = document.createElement("li");
      li.textContent = "no snapshots yet: drag a box";
      li.className = "hint";
      list.append(li);
    }
    nav.append(list);
  }
}

function renderEditor() {
  const image = state.data.images.find((i) => i.name === state.picture);
  const sel = selected();
  editor.snapshots = state.data.snapshots.filter((s) => s.image === state.picture);
  editor.selected = state.selected;
  const individuals = state.data.project.animation.individuals;
  editor.trajectories = {};
  for (const s of editor.snapshots) {
    const t = individuals[s.id]?.trajectory;
    if (t) editor.trajectories[s.id] = t;
  }
  $("excluded").checked = !!sel?.excluded;
  for (const id of ["excluded", "clear-strokes", "delete-snapshot", "finish-trajectory", "clear-trajectory"]) {
    $(id).disabled = !sel;
  }
  $("new-snapshot").classList.toggle("primary", state.newSnapshot || !sel);
  const motion = sel ? individuals[sel.id] : null;
  if (motion?.speed) $("speed").value = motion.speed;
  $("scale-end").value = motion?.scale_end ?? 1;
  $("anchor").checked = !!motion?.anchor;
  for (const id of ["scale-end", "anchor"]) $(id).disabled = !sel;
  $("selected-info").textContent = sel
    ? `${sel.id}: box ${sel.box ? sel.box.map((v) => Math.round(v)).join(", ") : "none"}; ${sel.fg.length} fg, ${sel.bg.length} bg stroke(s)`
      + (motion?.trajectory ? `; trajectory of ${motion.trajectory.length} points at ${motion.speed} px/s` : "")
    : "no snapshot selected";
  editor.draw();
  if (image) editor.show(image.url, image.width, image.height).then(() => editor.draw());
  editor.setOverlay(sel?.overlay || null);
}

function renderOrder() {
  const motion = state.data.motion;
  const box = $("order-result");
  box.replaceChildren();
  pathEditor.show(state.data);
  const graph = state.data.files["graph.png"];
  $("graph").hidden = !graph;
  $("graph-link").hidden = !graph;
  if (graph) {
    $("graph").src = graph;
    $("graph-link").href = graph;
  }
  if (!motion) {
    box.textContent = "Not ordered yet.";
    return;
  }
  const head = document.createElement("p");
  const e = motion.energy;
  head.textContent = `${motion.cycle} cycle of ${motion.order.length} snapshot(s)`
    + (e ? `; energy ${e.total.toFixed(4)} (local ${e.local.toFixed(3)}, uniformity ${e.uniformity.toFixed(3)}, distinction ${e.distinction.toFixed(3)})` : "")
    + (motion.trivial ? " (two snapshots: the only motion there is)" : "")
    + (motion.override ? " (your path)" : "");
  const list = document.createElement("ol");
  for (const id of motion.order) {
    const li = document.createElement("li");
    li.textContent = id;
    list.append(li);
  }
  box.append(head, list);
  if (motion.outliers?.length) {
    const out = document.createElement("p");
    out.className = "outlier";
    out.textContent = `outliers: ${motion.outliers.join(", ")}`;
    box.append(out);
  }
}

function renderOutputs() {
  const list = $("downloads");
  list.replaceChildren();
  for (const [name, url] of Object.entries(state.data.files)) {
    if (!name.startsWith("animation.")) continue;
    const li = document.createElement("li");
    const a = document.createElement("a");
    a.href = url;
    a.textContent = name;
    a.download = name;
    li.append(a);
    list.append(li);
  }
}

async function finishTrajectory() {
  const sel = selected();
  if (!sel || editor.path.length < 2) {
    say("Click at least two points of a trajectory for the selected snapshot", true);
    return;
  }
  await act("Saving the trajectory", async () => {
    const data = await api.editMotion(sel.id, { trajectory: editor.path, speed: Number($("speed").value) || 0,
      scale_end: Number($("scale-end").value) || 1, anchor: $("anchor").checked });
    editor.clearPath();
    update(data);
    say(`${sel.id}: trajectory saved`);
  });
}

async function render(formats) {
  const settings = { fps: Number($("fps").value), seconds: Number($("seconds").value), rate: Number($("rate").value) };
  const changed = Object.entries(settings).some(([k, v]) => state.data.project.animation[k] !== v);
  await act("Rendering", async () => {
    if (changed) update(await api.settings({ animation: settings }));
    const { job } = await api.render({ formats });
    const bar = $("progress");
    bar.hidden = false;
    bar.value = 0;
    const last = await follow(job, (s) => showProgress(bar, $("progress-text"), s));
    bar.hidden = true;
    if (last.state === "failed") throw new Error(last.error);
    $("progress-text").textContent = `rendered in ${last.result.seconds.toFixed(1)} s (ran: ${last.result.ran.join(", ")})`;
    update(await api.project());
    if (formats.includes("png")) {
      $("preview").hidden = false;
      await preview.load(state.data.frames, state.data.project.animation.fps);
      preview.start();
    }
    say(`Rendered ${formats.join(", ")}`);
  });
}

// wiring --------------------------------------------------------------------------------
document.querySelectorAll("input[name=tool]").forEach((input) =>
  input.addEventListener("change", () => {
    editor.tool = input.value;
    $("hint").textContent = HINTS[input.value];
    if (input.value !== "trajectory") editor.clearPath();
  }));
$("hint").textContent = HINTS.box;
$("brush").addEventListener("change", () => { editor.brush = Number($("brush").value) || 4; });
$("new-snapshot").addEventListener("click", () => {
  state.newSnapshot = true;
  state.selected = null;
  document.querySelector("input[value=box]").click();
  update(state.data);
  say("Drag a box around the new animal");
});
$("excluded").addEventListener("change", () => act("Saving", async () => {
  update(await api.editSnapshot(state.selected, { excluded: $("excluded").checked }));
  say("Saved");
}));
$("clear-strokes").addEventListener("click", () => act("Extracting", async () => {
  update(await api.editSnapshot(state.selected, { fg: [], bg: [] }));
  say("Strokes cleared");
}));
$("delete-snapshot").addEventListener("click", () => act("Deleting", async () => {
  const id = state.selected;
  update(await api.deleteSnapshot(id));
  say(`${id} deleted (undo brings it back)`);
}));
$("finish-trajectory").addEventListener("click", finishTrajectory);
for (const [id, key, value] of [["speed", "speed", (e) => Number(e.value) || 0], ["scale-end", "scale_end", (e) => Number(e.value) || 1],
  ["anchor", "anchor", (e) => e.checked]]) {
  $(id).addEventListener("change", () => {
    const sel = selected();
    if (!sel || !state.data.project.animation.individuals[sel.id]) return;  // sent with the trajectory
    act("Saving", async () => {
      update(await api.editMotion(sel.id, { [key]: value($(id)) }));
      say(`${sel.id}: ${key} saved`);
    });
  });
}
$("clear-trajectory").addEventListener("click", () => act("Saving", async () => {
  editor.clearPath();
  update(await api.editMotion(state.selected, { trajectory: null }));
  say("In place");
}));
$("cycle").addEventListener("change", () => act("Saving", async () => {
  update(await api.settings({ cycle: $("cycle").value }));
  say(`cycle: ${$("cycle").value}`);
}));
$("run-order").addEventListener("click", () => act("Ordering", async () => {
  const result = await api.order();
  update(await api.project());
  say(`Ordered ${result.order.length} snapshot(s) in ${result.seconds.toFixed(2)} s`);
}));
$("extract-stale").addEventListener("click", () => act("Extracting", async () => {
  const data = await api.extract();
  update(data);
  say(`Extracted ${data.done.join(", ") || "nothing"} in ${data.seconds.toFixed(2)} s`);
}));
$("propose").addEventListener("click", () => act("Proposing boxes", async () => {
  const data = await api.propose();
  update(data);
  const left = data.rejected.length ? `, ${data.rejected.length} left out (GrabCut found nothing)` : "";
  say(`${data.added.length} proposal(s) added${left}: delete or exclude the wrong ones`);
}));
$("preview-button").addEventListener("click", () => render(["gif", "png"]));
document.querySelectorAll(".export button").forEach((b) => b.addEventListener("click", () => render([b.dataset.format])));
$("undo").addEventListener("click", () => act("Undo", async () => { update(await api.undo()); say("Undone"); }));
$("redo").addEventListener("click", () => act("Redo", async () => { update(await api.redo()); say("Redone"); }));
document.addEventListener("keydown", (e) => {
  if (!(e.ctrlKey || e.metaKey) || e.key.toLowerCase() !== "z" || e.target.tagName === "INPUT") return;
  e.preventDefault();
  $(e.shiftKey ? "redo" : "undo").click();
});
window.addEventListener("resize", () => editor.fit());

act("Loading", async () => {
  update(await api.project());
  if (state.data.frames.length) {
    $("preview").hidden = false;
    await preview.load(state.data.frames, state.data.project.animation.fps);
  }
  say(`Opened ${state.data.name}: ${state.data.images.length} picture(s), ${state.data.snapshots.length} snapshot(s)`);
});

export { state };
