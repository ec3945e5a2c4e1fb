// The drawing's calibration: the server's overlay (ss::calib::draw_overlay of the ellipse in
// force) under three handles (centre, major axis end, minor axis end) that drag the ellipse; on
// release the server rectifies the drawing with it and the atlas follows.

const RAD = Math.PI / 180;

export class Calibration {
  // onAtlas(drawing) after every change of the atlas; onError(error) on a refusal.
  constructor(session, onAtlas, onError) {
    this.session = session;
    this.onAtlas = onAtlas;
    this.onError = onError;
    this.figure = document.getElementById('calibration');
    this.image = document.getElementById('overlay-image');
    this.svg = document.getElementById('handles');
    this.note = document.getElementById('calibration-note');
    this.circle = document.getElementById('circle-only');
    this.version = 0;
    this.drawing = null;  // the server's drawing_json
    this.ellipse = null;  // what the handles show: {cx, cy, a, b, angle_deg}, drawing px
    for (const [id, kind] of [['handle-centre', 'centre'], ['handle-major', 'major'], ['handle-minor', 'minor']]) {
      this.dragOn(document.getElementById(id), kind);
    }
    document.getElementById('reset-ellipse').addEventListener('click', () => {
      if (this.drawing) this.submit({ ...this.drawing.fitted });
    });
  }

  hide() { this.figure.hidden = true; this.drawing = null; }

  async upload(file) {
    const drawing = await this.session.uploadDrawing(file);
    this.show(drawing);
    return drawing;
  }

  show(drawing) {
    this.drawing = drawing;
    this.ellipse = { ...drawing.ellipse };
    this.figure.hidden = false;
    this.svg.setAttribute('viewBox', `-0.5 -0.5 ${drawing.width} ${drawing.height}`);
    this.image.src = this.session.overlayUrl(++this.version);
    this.note.textContent = drawing.found ? (drawing.corrected ? 'corrected by hand' : `found: ${drawing.fit.shape}`)
                                          : `no sphere found (${drawing.message}): drag the circle onto it`;
    this.draw();
    this.onAtlas(drawing);
  }

  // The handles and the live outline at this.ellipse.
  draw() {
    const e = this.ellipse;
    const set = (id, attrs) => { const el = document.getElementById(id); for (const k in attrs) el.setAttribute(k, attrs[k]); };
    const c = Math.cos(e.angle_deg * RAD), s = Math.sin(e.angle_deg * RAD);
    const major = { x: e.cx + e.a * c, y: e.cy + e.a * s }, minor = { x: e.cx - e.b * s, y: e.cy + e.b * c };
    set('live-ellipse', { cx: e.cx, cy: e.cy, rx: e.a, ry: e.b, transform: `rotate(${e.angle_deg} ${e.cx} ${e.cy})` });
    set('major-axis', { x1: e.cx, y1: e.cy, x2: major.x, y2: major.y });
    set('minor-axis', { x1: e.cx, y1: e.cy, x2: minor.x, y2: minor.y });
    set('handle-centre', { cx: e.cx, cy: e.cy });
    set('handle-major', { cx: major.x, cy: major.y });
    set('handle-minor', { cx: minor.x, cy: minor.y });
    const r = 7 * this.unitsPerPixel();
    for (const id of ['handle-centre', 'handle-major', 'handle-minor']) set(id, { r });
  }

  unitsPerPixel() {
    const box = this.svg.getBoundingClientRect();
    return box.width > 0 && this.drawing ? this.drawing.width / box.width : 1;
  }

  // The pointer's position in drawing px.
  toDrawing(event) {
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(this.svg.getScreenCTM().inverse());
    return { x: p.x, y: p.y };
  }

  dragOn(handle, kind) {
    handle.addEventListener('pointerdown', (down) => {
      down.preventDefault();
      handle.setPointerCapture(down.pointerId);
      const start = this.toDrawing(down), from = { ...this.ellipse };
      const move = (event) => {
        const p = this.toDrawing(event);
        const e = this.ellipse;
        if (kind === 'centre') {
          e.cx = from.cx + p.x - start.x;
          e.cy = from.cy + p.y - start.y;
        } else {
          const dx = p.x - e.cx, dy = p.y - e.cy, length = Math.max(4, Math.hypot(dx, dy));
          const angle = Math.atan2(dy, dx) / RAD;
          if (kind === 'major') { e.a = length; e.angle_deg = angle; } else { e.b = length; e.angle_deg = angle - 90; }
          if (this.circle.checked) e.a = e.b = length;
        }
        this.draw();
      };
      const up = () => {
        handle.removeEventListener('pointermove', move);
        handle.removeEventListener('pointerup', up);
        handle.removeEventListener('pointercancel', up);
        this.submit(this.ellipse);
      };
      handle.addEventListener('pointermove', move);
      handle.addEventListener('pointerup', up);
      handle.addEventListener('pointercancel', up);
    });
  }

  async submit(ellipse) {
    try {
      this.show(await this.session.correctEllipse(ellipse));
    } catch (error) {
      this.ellipse = { ...this.drawing.ellipse };
      this.draw();
      this.onError(error);
    }
  }
}
