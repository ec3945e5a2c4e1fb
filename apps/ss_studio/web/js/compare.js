// The panels side by side, drawn from the current camera: the lit sphere, the paper preset, the
// default and full-flann (seconds: its progress bar polls the server while it runs).

const TITLES = { 'lit-sphere': 'lit sphere', paper: 'paper preset', default: 'default', 'full-flann': 'full-flann' };

export class Compare {
  constructor(session, panels, settings, onError) {
    this.session = session;
    this.settings = settings;
    this.onError = onError;
    this.canvases = new Map();
    this.running = 0;
    const host = document.getElementById('panels');
    for (const panel of panels) {
      const figure = document.createElement('figure');
      const canvas = document.createElement('canvas');
      canvas.id = `panel-${panel}`;
      canvas.width = canvas.height = 256;
      const caption = document.createElement('figcaption');
      caption.textContent = TITLES[panel] || panel;
      figure.append(canvas, caption);
      if (panel === 'full-flann') {
        const bar = document.createElement('progress');
        bar.id = 'flann-progress';
        bar.max = 1;
        bar.value = 0;
        figure.append(bar);
      }
      host.append(figure);
      this.canvases.set(panel, canvas);
    }
    document.getElementById('compare-run').addEventListener('click', () => this.run());
  }

  async run() {
    const settings = this.settings();
    this.running += 1;
    const poll = setInterval(() => this.poll(), 250);
    let drawn = [];
    try {
      drawn = await Promise.all([...this.canvases.keys()].map((panel) => this.draw(panel, settings)));
    } finally {
      clearInterval(poll);
      this.running -= 1;
    }
    // Set before the page reads as idle: a poll still in flight is ignored once nothing runs.
    const bar = document.getElementById('flann-progress');
    const panels = [...this.canvases.keys()];
    if (bar && this.running === 0 && drawn[panels.indexOf('full-flann')]) bar.value = 1;
  }

  async draw(panel, settings) {
    try {
      const image = await this.session.compare(settings, panel);
      const canvas = this.canvases.get(panel);
      const bitmap = await createImageBitmap(image.blob);
      canvas.width = image.width;
      canvas.height = image.height;
      canvas.getContext('2d').drawImage(bitmap, 0, 0);
      bitmap.close();
      canvas.dataset.drawn = String(Number(canvas.dataset.drawn || 0) + 1);
      canvas.title = `${image.width}x${image.height}, synthesis ${image.ms.synthesis.toFixed(0)} ms`;
      return true;
    } catch (error) {
      if (error.status !== 409) this.onError(error);  // 409: a newer comparison replaced this one
      return false;
    }
  }

  async poll() {
    const bar = document.getElementById('flann-progress');
    if (!bar) return;
    try {
      const p = await this.session.progress();
      if (this.running && p.running) bar.value = p.fraction;
    } catch (error) {
      this.onError(error);
    }
  }

  busy() { return this.running > 0; }
}
