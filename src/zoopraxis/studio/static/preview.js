// The preview: the rendered PNG frames on a canvas, with play/pause and a scrubbing timeline.

export class Preview {
  constructor(canvas, play, timeline, label) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.play = play;
    this.timeline = timeline;
    this.label = label;
    this.frames = [];
    this.fps = 25;
    this.playing = false;
    this.index = 0;
    play.addEventListener("click", () => (this.playing ? this.pause() : this.start()));
    timeline.addEventListener("input", () => {
      this.pause();
      this.showFrame(Number(timeline.value));
    });
  }

  async load(urls, fps) {
    this.pause();
    this.fps = fps || 25;
    const images = urls.map((url) => {
      const image = new Image();
      image.src = url;
      return image;
    });
    await Promise.all(images.map((image) => image.decode().catch(() => null)));
    this.frames = images;
    this.timeline.max = Math.max(0, images.length - 1);
    if (images.length) {
      this.canvas.width = images[0].naturalWidth;
      this.canvas.height = images[0].naturalHeight;
    }
    this.showFrame(0);
  }

  showFrame(k) {
    if (!this.frames.length) return;
    this.index = ((k % this.frames.length) + this.frames.length) % this.frames.length;
    this.ctx.drawImage(this.frames[this.index], 0, 0);
    this.timeline.value = this.index;
    this.label.textContent = `${this.index + 1} / ${this.frames.length}`;
  }

  start() {
    if (!this.frames.length) return;
    this.playing = true;
    this.play.textContent = "\u275A\u275A Pause";
    const t0 = performance.now() - (this.index / this.fps) * 1000;
    const tick = (now) => {
      if (!this.playing) return;
      this.showFrame(Math.floor(((now - t0) / 1000) * this.fps));
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  pause() {
    this.playing = false;
    this.play.textContent = "\u25B6 Play";
  }
}
