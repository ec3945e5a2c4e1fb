// The studio page: opens this tab's session, builds the controls from the options' definitions,
// and wires the style, mesh, view, comparison and export together. window.studio exposes the
// state for the browser tests.
import { info as fetchInfo, Session, download } from './api.js';
import { Controls } from './controls.js';
import { Calibration } from './calibration.js';
import { View } from './view.js';
import { Compare } from './compare.js';

const $ = (id) => document.getElementById(id);

function setStatus(text, isError = false) {
  const status = $('status');
  status.textContent = text;
  status.classList.toggle('error', isError);
}

async function start() {
  const info = await fetchInfo();
  const session = await Session.open();
  window.addEventListener('pagehide', () => session.close());

  let settings;
  const current = () => structuredClone(settings);
  const fail = (error) => {
    setStatus(error.message, true);
    controls.markFromMessage(error.message);
  };

  const controls = new Controls($('options'), info.sections, (section, name, value) => {
    settings[section][name] = value;
    view.request('view');
  });
  settings = controls.defaults();

  const view = new View(session, current, (azimuth, elevation) => {
    settings.camera.azimuth = azimuth;
    settings.camera.elevation = elevation;
    controls.show({ camera: { azimuth, elevation } });
  }, (r) => {
    setStatus('ready');
    $('view-info').textContent = `${r.purpose} ${r.width}x${r.height} in ${r.ms.toFixed(0)} ms ` +
      `(render ${r.server.render.toFixed(0)}, synthesis ${r.server.synthesis.toFixed(0)}, png ${r.server.encode.toFixed(0)})`;
  }, fail);

  const showAtlas = () => { $('atlas-image').src = session.atlasUrl(Date.now()); };
  const calibration = new Calibration(session, () => { showAtlas(); view.request('view'); }, fail);
  const compare = new Compare(session, info.panels, current, fail);

  // Style: a bundled one, or a drawing dropped or chosen.
  for (const name of info.styles) $('style-select').append(new Option(name, name));
  const state = await session.state();
  $('style-select').value = state.style;
  $('style-select').addEventListener('change', async () => {
    try {
      await session.useStyle($('style-select').value);
      calibration.hide();
      showAtlas();
      view.request('view');
    } catch (error) { fail(error); }
  });
  const takeDrawing = async (file) => {
    if (!file) return;
    setStatus(`calibrating ${file.name}…`);
    try {
      await calibration.upload(file);
      $('style-select').value = '';
      setStatus('ready');
    } catch (error) { fail(error); }
  };
  $('drawing-input').addEventListener('change', (event) => takeDrawing(event.target.files[0]));
  const zone = $('drop-zone');
  document.addEventListener('dragover', (event) => event.preventDefault());
  document.addEventListener('drop', (event) => event.preventDefault());
  zone.addEventListener('dragenter', () => zone.classList.add('over'));
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', (event) => {
    zone.classList.remove('over');
    takeDrawing(event.dataTransfer.files[0]);
  });

  // Mesh: a bundled one, or an upload.
  for (const name of info.meshes) $('mesh-select').append(new Option(name, name));
  $('mesh-select').value = state.mesh;
  $('mesh-info').textContent = state.mesh_report;
  $('mesh-input').accept = info.mesh_extensions.map((e) => `.${e}`).join(',');
  $('mesh-select').addEventListener('change', async () => {
    try {
      $('mesh-info').textContent = (await session.useMesh($('mesh-select').value)).mesh_report;
      view.request('view');
    } catch (error) { fail(error); }
  });
  $('mesh-input').addEventListener('change', async (event) => {
    const file = event.target.files[0];
    if (!file) return;
    try {
      const ext = file.name.includes('.') ? file.name.split('.').pop() : '';
      $('mesh-info').textContent = (await session.uploadMesh(file, ext)).mesh_report;
      $('mesh-select').value = '';
      view.request('view');
    } catch (error) { fail(error); }
  });

  // The paper preset and the default, one click each (the synthesis fields; the camera stays).
  const usePreset = (name) => {
    settings.synth = structuredClone(info.presets[name].synth);
    settings.analogy = structuredClone(info.presets[name].analogy);
    controls.show(settings);
    view.request('view');
  };
  $('preset-paper').addEventListener('click', () => usePreset('paper'));
  $('preset-default').addEventListener('click', () => usePreset('default'));

  // A full-image search in the main view shows its progress.
  setInterval(async () => {
    const full = settings.synth.search.startsWith('full');
    $('view-progress').hidden = !(full && view.inFlight === 'view');
    if ($('view-progress').hidden) return;
    try {
      const p = await session.progress();
      $('view-progress-bar').value = p.fraction;
      $('view-progress-text').textContent = p.running ? `${Math.round(100 * p.fraction)}%` : '';
    } catch (error) { fail(error); }
  }, 300);

  // Exports: the PNG as analogy_render writes it for these settings, the atlas JSON with its PNG.
  const exports = { png: 0, atlas: 0, turntable: 0 };
  $('export-png').addEventListener('click', async () => {
    try {
      const image = await session.exportPng(current());
      const name = `${(state.mesh || 'mesh').replace(/\.[^.]*$/, '')}_${$('style-select').value || 'drawing'}.png`;
      download(image.blob, name);
      exports.png += 1;
    } catch (error) { fail(error); }
  });
  $('export-atlas').addEventListener('click', async () => {
    try {
      for (const file of await session.exportAtlas()) download(file.blob, file.name);
      exports.atlas += 1;
    } catch (error) { fail(error); }
  });

  // The turntable: the server draws every frame (its progress polled), the page saves the MP4.
  let turning = false;
  $('export-turntable').addEventListener('click', async () => {
    if (turning) return;
    turning = true;
    $('export-turntable').disabled = true;
    const poll = setInterval(async () => {
      try {
        const t = (await session.progress()).turntable;
        if (t.running) $('turntable-status').textContent = `frame ${t.frame} of ${t.frames}`;
      } catch (error) { fail(error); }
    }, 500);
    try {
      const video = await session.exportTurntable(current(), $('turntable-frames').value, $('turntable-degrees').value);
      download(video.blob, video.name);
      exports.turntable += 1;
      $('turntable-status').textContent = `${video.frames} frames`;
    } catch (error) {
      $('turntable-status').textContent = '';
      fail(error);
    } finally {
      clearInterval(poll);
      turning = false;
      $('export-turntable').disabled = false;
    }
  });

  window.studio = {
    session: session.id, info, settings: current, view, compare, calibration, exports,
    busy: () => view.busy() || compare.busy() || turning,
  };
  showAtlas();
  view.request('view');
}

start().catch((error) => setStatus(`the studio could not start: ${error.message}`, true));
