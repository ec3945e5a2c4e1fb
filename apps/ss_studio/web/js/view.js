// The main view: the mesh drawn in the style on a canvas of the camera's size. Dragging orbits the
// camera; while dragging, previews (the server's preview size) follow the pointer, one request in
// flight at a time and always the latest camera; on release, the full size.

const DEGREES_PER_PIXEL = 0.5;

export class View {
  // settings() gives the current settings; onCamera(azimuth, elevation) while orbiting.
  constructor(session, settings, onCamera, onStatus, onError) {
    this.session = session;
    this.settings = settings;
    this.onCamera = onCamera;
    this.onStatus = onStatus;
    this.onError = onError;
    this.canvas = document.getElementById('view');
    this.context = this.canvas.getContext('2d', { willReadFrequently: true });
    this.inFlight = null;   // the purpose of the request under way
    this.wanted = null;     // the purpose asked for since it left
    this.stats = { previews: 0, views: 0, last: null, lastPreview: null, lastView: null, drawn: 0 };
    this.orbit();
  }

  orbit() {
    let start = null;
    this.canvas.addEventListener('pointerdown', (event) => {
      event.preventDefault();
      this.canvas.setPointerCapture(event.pointerId);
      const camera = this.settings().camera;
      start = { x: event.clientX, y: event.clientY, azimuth: camera.azimuth, elevation: camera.elevation };
    });
    this.canvas.addEventListener('pointermove', (event) => {
      if (!start) return;
      const azimuth = start.azimuth - (event.clientX - start.x) * DEGREES_PER_PIXEL;
      const elevation = Math.max(-90, Math.min(90, start.elevation + (event.clientY - start.y) * DEGREES_PER_PIXEL));
      this.onCamera(Math.round(azimuth * 10) / 10, Math.round(elevation * 10) / 10);
      this.request('preview');
    });
    const end = () => {
      if (!start) return;
      start = null;
      this.request('view');
    };
    this.canvas.addEventListener('pointerup', end);
    this.canvas.addEventListener('pointercancel', end);
  }

  // Asks for a render; a view outranks a preview asked for while another request is under way.
  request(purpose) {
    if (this.inFlight) {
      if (this.wanted !== 'view') this.wanted = purpose;
      return;
    }
    this.send(purpose);
  }

  async send(purpose) {
    this.inFlight = purpose;
    const settings = this.settings();
    const started = performance.now();
    try {
      const image = await this.session.render(settings, purpose);
      const bitmap = await createImageBitmap(image.blob);
      const { width, height } = settings.camera;
      if (this.canvas.width !== width || this.canvas.height !== height) {
        this.canvas.width = width;
        this.canvas.height = height;
      }
      this.context.drawImage(bitmap, 0, 0, width, height);
      bitmap.close();
      const record = { purpose, width: image.width, height: image.height, ms: performance.now() - started,
                       server: image.ms, camera: { ...settings.camera } };
      this.stats.last = record;
      this.stats.drawn += 1;
      if (purpose === 'preview') { this.stats.previews += 1; this.stats.lastPreview = record; }
      else { this.stats.views += 1; this.stats.lastView = record; }
      this.onStatus(record);
    } catch (error) {
      this.onError(error);
    } finally {
      this.inFlight = null;
      const next = this.wanted;
      this.wanted = null;
      if (next) this.send(next);
    }
  }

  busy() { return this.inFlight !== null || this.wanted !== null; }
}
