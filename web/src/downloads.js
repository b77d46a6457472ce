// Files the page gives and takes: the result and report (server URLs), the
// constraint file (made here from the list), and local files the user opens.
import * as api from './api.js';

const $ = (id) => document.getElementById(id);

/** Points the download buttons at job `jobId` (null disables them). */
export function setResultDownloads(jobId) {
  const links = { 'download-obj': 'obj', 'download-ply': 'ply', 'download-glb': 'glb' };
  for (const [id, format] of Object.entries(links)) {
    const a = $(id);
    if (jobId) a.href = api.resultDownloadUrl(jobId, format);
    else a.removeAttribute('href');
    a.setAttribute('aria-disabled', jobId ? 'false' : 'true');
  }
  const r = $('download-report');
  if (jobId) r.href = api.reportDownloadUrl(jobId);
  else r.removeAttribute('href');
  r.setAttribute('aria-disabled', jobId ? 'false' : 'true');
}

/** Saves `text` as a file named `name` through the browser's download. */
export function saveText(name, text, type = 'application/json') {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** Opens the file chooser `inputId`; calls onFile(file) with the chosen file. */
export function bindFilePicker(buttonId, inputId, onFile) {
  const input = $(inputId);
  $(buttonId).addEventListener('click', () => input.click());
  input.addEventListener('change', () => {
    const file = input.files[0];
    input.value = ''; // choosing the same file again still fires
    if (file) onFile(file);
  });
}
