// The picture editor: a canvas over one picture, where the user drags a box, paints
// foreground / background strokes (a click is a dot) and clicks a trajectory.
// Coordinates sent to the server are (x, y) pixels of the picture, origin at the centre
// of the top-left pixel, y down (as project.json has them).

const COLOURS = ["#ff8c00", "#00b4d8", "#ffd60a", "#9b5de5", "#06d6a0", "#f15bb5", "#8ac926", "#ff595e"];

export function colourOf(index) {
  return COLOURS[index % COLOURS.length];
}

export class Editor {
  constructor(canvas, handlers) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.handlers = handlers;  // {box(box), stroke(kind, points), trajectoryChanged(points)}
    this.tool = "box";
    this.brush = 4;
    this.picture = null;       // HTMLImageElement
    this.overlay = null;       // the selected snapshot's mask overlay
    this.snapshots = [];       // of this picture
    this.selected = null;      // its id
    this.trajectories = {};    // {id: [[x, y], ...]}
    this.draft = null;         // what is being drawn
    this.path = [];            // the trajectory being clicked
    canvas.addEventListener("pointerdown", (e) => this.down(e));
    canvas.addEventListener("pointermove", (e) => this.move(e));
    canvas.addEventListener("pointerup", (e) => this.up(e));
    canvas.addEventListener("dblclick", () => this.handlers.finishTrajectory());
  }

  async show(url, width, height) {
    if (this.url === url) return;
    this.url = url;
    const image = new Image();
    image.src = url;
    await image.decode();
    this.picture = image;
    this.canvas.width = width || image.naturalWidth;
    this.canvas.height = height || image.naturalHeight;
    this.fit();
  }

  // shown as large as the stage allows (small pictures scaled up), at most 72% of the window's height
  fit() {
    const stage = this.canvas.parentElement;
    const w = this.canvas.width, h = this.canvas.height;
    const scale = Math.min(stage.clientWidth / w, (window.innerHeight * 0.72) / h);
    this.canvas.style.width = `${Math.floor(w * scale)}px`;
    this.canvas.style.height = `${Math.floor(h * scale)}px`;
    this.draw();
  }

  async setOverlay(url) {
    if (this.overlayUrl === url) return;
    this.overlayUrl = url;
    if (!url) {
      this.overlay = null;
      delete this.canvas.dataset.overlay;
      this.draw();
      return;
    }
    const image = new Image();
    image.src = url;
    try {
      await image.decode();
      if (this.overlayUrl === url) {
        this.overlay = image;
        this.canvas.dataset.overlay = url;  // what the page shows, for its tests
      }
    } catch (e) {
      this.overlay = null;
    }
    this.draw();
  }

  // canvas pixel -> picture (x, y): the canvas has the picture's size, shown scaled
  point(event) {
    const r = this.canvas.getBoundingClientRect();
    const x = (event.clientX - r.left) * (this.canvas.width / r.width) - 0.5;
    const y = (event.clientY - r.top) * (this.canvas.height / r.height) - 0.5;
    const clamp = (v, hi) => Math.round(Math.min(Math.max(v, -0.5), hi - 0.5) * 10) / 10;
    return [clamp(x, this.canvas.width), clamp(y, this.canvas.height)];
  }

  down(event) {
    if (!this.picture) return;
    this.canvas.setPointerCapture(event.pointerId);
    const p = this.point(event);
    if (this.tool === "trajectory") {
      this.path.push(p);
      this.handlers.trajectoryChanged(this.path);
      this.draw();
      return;
    }
    this.draft = { tool: this.tool, points: [p] };
    this.draw();
  }

  move(event) {
    if (!this.draft) return;
    const p = this.point(event);
    if (this.draft.tool === "box") this.draft.points[1] = p;
    else {
      const last = this.draft.points[this.draft.points.length - 1];
      if (Math.hypot(p[0] - last[0], p[1] - last[1]) >= 2) this.draft.points.push(p);
    }
    this.draw();
  }

  up(event) {
    const draft = this.draft;
    this.draft = null;
    if (!draft) return;
    if (draft.tool === "box") {
      const [a, b] = [draft.points[0], draft.points[1] || draft.points[0]];
      const box = [Math.min(a[0], b[0]), Math.min(a[1], b[1]), Math.max(a[0], b[0]), Math.max(a[1], b[1])];
      if (box[2] - box[0] >= 4 && box[3] - box[1] >= 4) this.handlers.box(box);
      else this.handlers.tooSmall();
    } else {
      this.handlers.stroke(draft.tool, draft.points);
    }
    this.draw();
  }

  clearPath() {
    this.path = [];
    this.draw();
  }

  draw() {
    const ctx = this.ctx;
    const scale = this.canvas.width / (this.canvas.getBoundingClientRect().width || this.canvas.width);
    const lw = Math.max(1.5, 2 * scale);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    if (!this.picture) return;
    ctx.drawImage(this.picture, 0, 0, this.canvas.width, this.canvas.height);
    if (this.overlay) ctx.drawImage(this.overlay, 0, 0, this.canvas.width, this.canvas.height);
    const at = (p) => [p[0] + 0.5, p[1] + 0.5];
    this.snapshots.forEach((s) => {
      if (!s.box) return;
      const [x0, y0] = at([s.box[0], s.box[1]]);
      const [x1, y1] = at([s.box[2], s.box[3]]);
      const mine = s.id === this.selected;
      ctx.setLineDash(s.excluded ? [6 * scale, 4 * scale] : []);
      ctx.lineWidth = mine ? lw * 1.6 : lw;
      ctx.strokeStyle = mine ? "#ff28a0" : s.excluded ? "rgba(255,255,255,.55)" : "rgba(255,255,255,.9)";
      ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
      ctx.setLineDash([]);
      const size = Math.round(13 * scale);
      ctx.font = `${size}px system-ui, sans-serif`;
      const ty = y0 - size - 6 * scale > 0 ? y0 - size - 6 * scale : y0 + 2 * scale;  // above the box, or inside
      ctx.fillStyle = "rgba(0,0,0,.6)";
      ctx.fillRect(x0, ty, ctx.measureText(s.id).width + 8 * scale, size + 6 * scale);
      ctx.fillStyle = mine ? "#ff7cc8" : "#ffffff";
      ctx.textBaseline = "top";
      ctx.fillText(s.id, x0 + 4 * scale, ty + 3 * scale);
      if (mine) {
        for (const [kind, colour] of [["fg", "#12e070"], ["bg", "#ff3b3b"]]) {
          for (const line of s[kind]) this.polyline(line.map(at), colour, Math.max(2, s.brush * 2), true);
        }
      }
    });
    this.snapshots.forEach((s, k) => {  // each individual's colour is its place in the picture's list
      const points = this.trajectories[s.id];
      if (points && points.length > 1) this.polyline(points.map(at), colourOf(k), lw * 1.5, false, true);
    });
    if (this.path.length) this.polyline(this.path.map(at), "#ffffff", lw * 1.5, false, true);
    if (this.draft) {
      const pts = this.draft.points.map(at);
      if (this.draft.tool === "box" && pts.length > 1) {
        ctx.strokeStyle = "#ff28a0";
        ctx.lineWidth = lw;
        ctx.setLineDash([5 * scale, 3 * scale]);
        ctx.strokeRect(pts[0][0], pts[0][1], pts[1][0] - pts[0][0], pts[1][1] - pts[0][1]);
        ctx.setLineDash([]);
      } else if (this.draft.tool !== "box") {
        this.polyline(pts, this.draft.tool === "fg" ? "#12e070" : "#ff3b3b", Math.max(2, this.brush * 2), true);
      }
    }
  }

  polyline(points, colour, width, round, dots) {
    const ctx = this.ctx;
    ctx.strokeStyle = colour;
    ctx.fillStyle = colour;
    ctx.lineWidth = width;
    ctx.lineCap = ctx.lineJoin = "round";
    if (points.length === 1 || round) {
      ctx.globalAlpha = 0.8;
    }
    ctx.beginPath();
    points.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    if (points.length === 1) {
      ctx.arc(points[0][0], points[0][1], width / 2, 0, 2 * Math.PI);
      ctx.fill();
    } else ctx.stroke();
    ctx.globalAlpha = 1;
    if (dots) {
      for (const [x, y] of points) {
        ctx.beginPath();
        ctx.arc(x, y, width * 1.3, 0, 2 * Math.PI);
        ctx.fill();
      }
      const [x, y] = points[points.length - 1];
      if (points.length > 1) {  // an arrow head at the end
        const [px, py] = points[points.length - 2];
        const a = Math.atan2(y - py, x - px);
        const s = width * 5;
        ctx.beginPath();
        ctx.moveTo(x, y);
        ctx.lineTo(x - s * Math.cos(a - 0.4), y - s * Math.sin(a - 0.4));
        ctx.lineTo(x - s * Math.cos(a + 0.4), y - s * Math.sin(a + 0.4));
        ctx.closePath();
        ctx.fill();
      }
    }
  }
}
