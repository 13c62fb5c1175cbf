// The 3D viewer: the project's GLB models (out/**/*.glb, what `zoopraxis model3d` and
// `zoopraxis synth` write) in three.js (vendored under /static/vendor/three, mapped by the
// page's import map; nothing is fetched from elsewhere), with orbit controls, a ground grid,
// lights, and the model's animation played (synth's skinned GLBs) with play/pause.
// three.js is imported on the first model opened, so the rest of the page never waits on it.
// A model can be made from a snapshot's mask (POST /api/models: model3d or a synth walk), as
// a job with its progress. Conventions: glTF's, right-handed, Y up, metres; the grid lies on y = 0.
import { api, follow } from "./api.js";
import { showProgress } from "./progress.js";

const $ = (id) => document.getElementById(id);

class Viewer {
  constructor() {
    this.canvas = $("model-canvas");
    this.list = $("model-list");
    this.play = $("model-play");
    this.time = $("model-time");
    this.status = $("model-status");
    this.three = null;  // the modules, once imported
    this.model = null;
    this.mixer = null;
    this.duration = 0;
    this.playing = false;
    this.opening = 0;  // the last open asked for: an older one that finishes late is dropped
    this.play.addEventListener("click", () => this.toggle());
    $("model-refresh").addEventListener("click", () => this.refresh());
    this.list.addEventListener("change", () => this.open(this.list.value));
    for (const button of document.querySelectorAll("#model-make button")) {
      button.addEventListener("click", () => this.make(button.dataset.kind));
    }
    let pending = null;  // the page redraws its list of snapshots after every change: look again then
    new MutationObserver(() => {
      clearTimeout(pending);
      pending = setTimeout(() => this.snapshots(), 300);
    }).observe($("pictures"), { childList: true });
  }

  async make(kind) {
    const buttons = document.querySelectorAll("#model-make button");
    const bar = $("model-progress");
    buttons.forEach((b) => { b.disabled = true; });
    try {
      const response = await fetch("/api/models", { method: "POST", headers: { "Content-Type": "application/json" },
        body: JSON.stringify({ kind, snapshot: $("model-snapshot").value, head: $("model-head").value }) });
      const data = await response.json();
      if (!response.ok) throw new Error(data.detail || response.statusText);
      const last = await follow(data.job, (s) => showProgress(bar, this.status, s));
      if (last.state === "failed") throw new Error(last.error);
      this.say(`${last.result.name}: made in ${last.result.seconds.toFixed(1)} s`);
      await this.refresh(last.result.name);
    } catch (e) {
      this.say(`${kind}: ${e.message}`, true);
    } finally {
      bar.hidden = true;
      buttons.forEach((b) => { b.disabled = false; });
    }
  }

  async snapshots() {  // those with a mask, for making a model
    let data;
    try {
      data = await api.project();
    } catch (e) {
      return;
    }
    const keep = $("model-snapshot").value;
    const usable = data.snapshots.filter((s) => s.has_mask);
    $("model-snapshot").replaceChildren(...usable.map((s) => new Option(s.id, s.id, false, s.id === keep)));
    $("model-make").hidden = !usable.length;
  }

  say(text, error = false) {
    this.status.textContent = text;
    this.status.title = text;
    this.status.classList.toggle("error", error);
  }

  async refresh(show = null) {
    this.snapshots();
    let models;
    try {
      const response = await fetch("/api/models");
      const data = await response.json();
      if (!response.ok) throw new Error(data.detail || response.statusText);
      models = data.models;
    } catch (e) {
      this.say(`models: ${e.message}`, true);
      return;
    }
    const keep = this.list.value;
    this.list.replaceChildren(...models.map((m) => {
      const option = document.createElement("option");
      option.value = m.url;
      option.dataset.name = m.name;
      option.textContent = `${m.name.replace(/^out\//, "")} (${m.bytes < 1024 ? `${m.bytes} B` : `${(m.bytes / 1024).toFixed(0)} KiB`})`;
      return option;
    }));
    this.list.disabled = !models.length;
    $("viewer3d").classList.toggle("empty", !models.length);
    if (!models.length) {
      if (this.three) this.clear();
      this.say("No GLB in out/ yet: make one below from a snapshot's mask, or run zoopraxis model3d or synth with --out PROJECT/out/NAME.glb");
      return;
    }
    const wanted = show && models.find((m) => m.name === show);
    const again = wanted || models.find((m) => m.url.split("?")[0] === keep.split("?")[0]);
    this.list.value = (again || models[0]).url;
    if (wanted || !again || again.url !== keep) await this.open(this.list.value);
  }

  async setup() {
    if (this.three) return this.three;
    const THREE = await import("three");
    const { GLTFLoader } = await import("three/addons/loaders/GLTFLoader.js");
    const { OrbitControls } = await import("three/addons/controls/OrbitControls.js");
    const renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x1d2127);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(3, 5, 4);
    scene.add(sun);
    const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
    const controls = new OrbitControls(camera, this.canvas);
    controls.enableDamping = true;
    this.three = { THREE, GLTFLoader, renderer, scene, camera, controls, clock: new THREE.Clock(), grid: null };
    new ResizeObserver(() => this.resize()).observe(this.canvas);
    this.resize();
    renderer.setAnimationLoop(() => this.frame());
    return this.three;
  }

  resize() {
    if (!this.three) return;
    const { renderer, camera } = this.three;
    const width = this.canvas.clientWidth || 300, height = this.canvas.clientHeight || 240;
    renderer.setSize(width, height, false);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
  }

  frame() {
    const { renderer, scene, camera, controls, clock } = this.three;
    const dt = clock.getDelta();
    if (this.mixer && this.playing) this.mixer.update(dt);
    if (this.mixer) {
      const t = this.duration ? this.mixer.time % this.duration : this.mixer.time;
      this.canvas.dataset.time = this.mixer.time.toFixed(3);
      this.time.textContent = `${t.toFixed(2)} / ${this.duration.toFixed(2)} s`;
    }
    controls.update();
    renderer.render(scene, camera);
  }

  toggle() {
    if (!this.mixer) return;
    this.playing = !this.playing;
    this.play.textContent = this.playing ? "\u275A\u275A Pause" : "\u25B6 Play";
  }

  clear() {
    const { scene } = this.three;
    if (this.model) {
      scene.remove(this.model);
      this.model.traverse((o) => {
        o.geometry?.dispose();
        for (const m of [].concat(o.material || [])) m.dispose();
      });
    }
    this.model = this.mixer = null;
    this.duration = 0;
    this.playing = false;
    this.play.disabled = true;
    this.play.textContent = "\u25B6 Play";
    this.time.textContent = "";
    delete this.canvas.dataset.time;
  }

  async open(url) {
    const name = this.list.selectedOptions[0]?.dataset.name || url;
    const ticket = ++this.opening;
    this.canvas.dataset.state = "opening";
    this.say(`Opening ${name}\u2026`);
    let gltf;
    try {
      const { GLTFLoader } = await this.setup();
      gltf = await new GLTFLoader().loadAsync(url);
    } catch (e) {
      if (ticket !== this.opening) return;
      if (this.three) this.clear();
      this.canvas.dataset.state = "error";
      this.say(`${name}: cannot open it (${String(e.message || e).split("\n")[0]})`, true);
      return;
    }
    if (ticket !== this.opening) return;
    this.show(gltf, name);
  }

  show(gltf, name) {
    const { THREE, scene, camera, controls } = this.three;
    this.clear();
    this.model = gltf.scene;
    scene.add(this.model);
    const clips = gltf.animations || [];
    if (clips.length) {
      this.mixer = new THREE.AnimationMixer(this.model);
      for (const clip of clips) this.mixer.clipAction(clip).play();
      this.mixer.update(0);  // the first frame's pose, framed below
    }
    this.model.updateMatrixWorld(true);
    const box = new THREE.Box3().setFromObject(this.model, true);  // skinned vertices as posed
    const size = box.getSize(new THREE.Vector3()), centre = box.getCenter(new THREE.Vector3());
    const span = Math.max(size.x, size.y, size.z, 1e-3);
    if (this.three.grid) {
      scene.remove(this.three.grid);
      this.three.grid.dispose();
    }
    const step = 10 ** Math.floor(Math.log10(span / 2));  // a round cell size: 0.1, 1, 10 m
    const cells = Math.max(4, Math.ceil((span * 2) / step));
    this.three.grid = new THREE.GridHelper(cells * step, cells, 0x8a8f98, 0x474c55);
    this.three.grid.position.set(centre.x, 0, centre.z);  // the ground, y = 0
    scene.add(this.three.grid);
    controls.target.copy(centre);
    camera.position.copy(centre).add(new THREE.Vector3(0.6, 0.45, 1.0).normalize().multiplyScalar(span * 1.7));
    camera.near = span / 100;
    camera.far = span * 100;
    camera.updateProjectionMatrix();
    controls.update();
    if (clips.length) {
      this.duration = Math.max(...clips.map((c) => c.duration));
      this.play.disabled = false;
      this.playing = false;
      this.toggle();  // playing
    } else {
      this.time.textContent = "no animation";
    }
    this.canvas.dataset.state = "shown";
    this.canvas.dataset.model = name;
    const m = (v) => v.toFixed(2);
    this.say(`${name}: ${m(size.x)} x ${m(size.y)} x ${m(size.z)} m` + (clips.length ? `, ${clips.length} animation(s) of ${this.duration.toFixed(2)} s` : ", still"));
  }
}

if ($("viewer3d")) new Viewer().refresh();
