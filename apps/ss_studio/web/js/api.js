// The studio's HTTP API, one function a route (apps/ss_studio/README.md lists them).
// Every failure becomes an Error whose message is the server's one-line reason.

async function check(response) {
  if (response.ok) return response;
  const text = (await response.text()).trim();
  const error = new Error(text || `HTTP ${response.status}`);
  error.status = response.status;
  throw error;
}

async function json(response) { return (await check(response)).json(); }

export async function info() { return json(await fetch('/api/info')); }

export class Session {
  constructor(state) { this.id = state.id; this.base = `/api/sessions/${state.id}`; }

  static async open() { return new Session(await json(await fetch('/api/sessions', { method: 'POST' }))); }

  close() { navigator.sendBeacon(`${this.base}/close`); }
  async state() { return json(await fetch(this.base)); }
  async useStyle(name) { return json(await fetch(`${this.base}/style?name=${encodeURIComponent(name)}`, { method: 'POST' })); }
  async uploadDrawing(file) { return json(await fetch(`${this.base}/drawing`, { method: 'POST', body: file })); }
  async correctEllipse(e) { return json(await fetch(`${this.base}/ellipse`, { method: 'POST', body: JSON.stringify(e) })); }
  async useMesh(name) { return json(await fetch(`${this.base}/mesh?name=${encodeURIComponent(name)}`, { method: 'POST' })); }
  async uploadMesh(file, ext) {
    return json(await fetch(`${this.base}/mesh?ext=${encodeURIComponent(ext)}`, { method: 'POST', body: file }));
  }
  overlayUrl(version) { return `${this.base}/overlay.png?v=${version}`; }
  atlasUrl(version) { return `${this.base}/atlas.png?v=${version}`; }

  // A PNG with what the server measured: {blob, width, height, ms: {render, synthesis, encode}}.
  async image(path, settings) {
    const response = await check(await fetch(`${this.base}/${path}`, { method: 'POST', body: JSON.stringify(settings) }));
    const size = (response.headers.get('X-Size') || '0x0').split('x').map(Number);
    const ms = (name) => Number(response.headers.get(name) || 0);
    return { blob: await response.blob(), width: size[0], height: size[1],
             ms: { render: ms('X-Render-Ms'), synthesis: ms('X-Synthesis-Ms'), encode: ms('X-Encode-Ms') } };
  }
  render(settings, purpose) { return this.image(`render?purpose=${purpose}`, settings); }
  compare(settings, panel) { return this.image(`compare/${panel}`, settings); }
  exportPng(settings) { return this.image('export.png', settings); }
  async exportAtlas() {
    const [jsonResponse, pngResponse] = await Promise.all([
      check(await fetch(`${this.base}/export/atlas.json`)), check(await fetch(`${this.base}/export/atlas.png`))]);
    const name = (r) => /filename="([^"]+)"/.exec(r.headers.get('Content-Disposition') || '')[1];
    const files = [{ name: name(jsonResponse), blob: await jsonResponse.blob() }, { name: name(pngResponse), blob: await pngResponse.blob() }];
    // The paper sample the JSON names beside the PNG, when the atlas has one (a drawing's does).
    if (JSON.parse(await files[0].blob.text()).paper_sample) {
      const paperResponse = await check(await fetch(`${this.base}/export/atlas_paper.png`));
      files.push({ name: name(paperResponse), blob: await paperResponse.blob() });
    }
    return files;
  }
  // The MP4 of a turntable from these settings' camera: {blob, name, frames}.
  async exportTurntable(settings, frames, degrees) {
    const url = `${this.base}/export/turntable?frames=${encodeURIComponent(frames)}&degrees=${encodeURIComponent(degrees)}`;
    const response = await check(await fetch(url, { method: 'POST', body: JSON.stringify(settings) }));
    const name = /filename="([^"]+)"/.exec(response.headers.get('Content-Disposition') || '')[1];
    return { blob: await response.blob(), name, frames: Number(response.headers.get('X-Frames')) };
  }
  async progress() { return json(await fetch(`${this.base}/progress`)); }
}

// Saves a blob as a download named `name`.
export function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}
