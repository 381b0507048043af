// The index page: lists the runs of the site's manifest (inlined into
// index.html by `cotransport site`), opens one in the viewer, or several to
// compare them.

import { formatMetres, formatNumber } from './plots.js';

export const MANIFEST_FORMAT = 'cotransport.site-manifest/1';

export function startIndex() {
  const table = document.getElementById('runs');
  const compare = document.getElementById('compare');
  const message = document.getElementById('message');
  let manifest;
  try {
    manifest = readManifest(document.getElementById('cotransport-manifest'));
  } catch (error) {
    message.textContent = error.message;
    message.className = 'error';
    message.hidden = false;
    document.body.dataset.error = error.message;
    return;
  }
  if (location.protocol === 'file:') {
    message.textContent = 'Opened from disk: the viewer links need this folder served (for example `python3 -m http.server` here); standalone .html files open directly.';
    message.className = 'info';
    message.hidden = false;
  }
  const tbody = table.tBodies[0];
  if (manifest.runs.length === 0) {
    const cell = tbody.insertRow().insertCell();
    cell.colSpan = 8;
    cell.textContent = 'No runs yet: `cotransport run SCENARIO.json --out THIS_FOLDER` adds one.';
  }
  for (const run of manifest.runs) tbody.append(runRow(run));
  const selected = () => [...tbody.querySelectorAll('input[type=checkbox]:checked')].map((box) => box.value);
  const updateCompare = () => {
    const count = selected().length;
    compare.disabled = count < 2;
    compare.textContent = count < 2 ? 'Compare (pick 2 or more)' : `Compare ${count} runs`;
  };
  tbody.addEventListener('change', updateCompare);
  compare.addEventListener('click', () => { location.href = viewerUrl(selected()); });
  updateCompare();
  document.body.dataset.ready = '';
}

function readManifest(script) {
  if (!script) throw new Error('index.html: no run list inlined (rebuild it with `cotransport site FOLDER`)');
  let manifest;
  try {
    manifest = JSON.parse(script.textContent);
  } catch (error) {
    throw new Error(`index.html: the inlined run list is not valid JSON (${error.message})`);
  }
  if (manifest?.format !== MANIFEST_FORMAT) {
    throw new Error(`index.html: run list format is ${JSON.stringify(manifest?.format)}, expected "${MANIFEST_FORMAT}"`);
  }
  if (!Array.isArray(manifest.runs)) throw new Error('index.html: run list has no "runs" list');
  return manifest;
}

export function viewerUrl(trajectories) {
  return 'viewer.html?' + trajectories.map((file) => 'run=' + encodeURIComponent(file)).join('&');
}

function runRow(run) {
  const row = document.createElement('tr');
  const pick = document.createElement('input');
  pick.type = 'checkbox';
  pick.value = run.packed;  // the packed run loads several times faster than the trajectory
  pick.setAttribute('aria-label', `select ${run.title} for comparison`);
  row.insertCell().append(pick);
  const open = document.createElement('a');
  open.href = viewerUrl([run.packed]);
  open.textContent = run.title;
  row.insertCell().append(open);
  row.insertCell().textContent = run.name;
  row.insertCell().textContent = String(run.robot_count);
  row.insertCell().textContent = formatMetres(run.final_error_norm);
  row.insertCell().textContent = formatMetres(run.predicted_error_norm);
  row.insertCell().textContent = run.settled ? `yes, at ${formatNumber(run.settling_time)} s` : 'no';
  const files = row.insertCell();
  files.append(fileLink(run.trajectory, 'JSON'));
  if (run.video) files.append(' ', fileLink(run.video, 'video'));
  if (run.standalone) files.append(' ', fileLink(run.standalone, 'standalone'));
  return row;
}

// Links only into the site's folder: './' and every reserved character
// percent-encoded, so no name (`javascript:…`, `//host/…`, `../…`) can make
// the link go elsewhere or run script.
export function fileHref(file) {
  return './' + encodeURIComponent(file);
}

function fileLink(file, text) {
  const link = document.createElement('a');
  link.href = fileHref(file);
  link.textContent = text;
  return link;
}
