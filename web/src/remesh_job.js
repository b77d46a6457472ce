// One remesh on the server: POST /api/remesh, then GET /api/remesh/ID every
// POLL_MS until it is done, failed or cancelled, with a progress bar naming
// the stage. Starting another one supersedes this one (the server cancels it;
// the page stops following it at once).
import * as api from './api.js';

const POLL_MS = 150;
const $ = (id) => document.getElementById(id);

const STAGE_NAMES = {
  read: 'reading',
  prepare: 'preparing',
  field: 'solving the field',
  gradient: 'gradient',
  spacing: 'spacing',
  features: 'sharp features',
  tracing: 'tracing lines',
  extraction: 'extracting polygons',
  't-junctions': 'joining T-junctions',
  conforming: 'conforming',
  write: 'writing',
  constraints: 'constraints',
  finishing: 'finishing',
};

export function stageName(stage) {
  return STAGE_NAMES[stage] ?? stage ?? '';
}

export class RemeshRunner {
  constructor() {
    this.current = null; // the job id followed now
  }

  /**
   * Runs one remesh; resolves with the final job status ({state: 'done', report, job})
   * or null when superseded. Rejects with the server's error.
   */
  async run(meshId, constraints, options) {
    this.showProgress(0, 'starting…', false);
    const started = performance.now();
    const elapsed = () => `${((performance.now() - started) / 1000).toFixed(1)} s`;
    const { job } = await api.startRemesh(meshId, constraints, options);
    this.current = job;
    for (;;) {
      await new Promise((r) => setTimeout(r, POLL_MS));
      if (this.current !== job) return null;
      const s = await api.getJob(job);
      if (this.current !== job) return null;
      if (s.state === 'done') {
        this.showProgress(1, `done in ${elapsed()}`, false);
        return s;
      }
      if (s.state === 'cancelled') return null;
      if (s.state !== 'failed') {
        // running, or queued behind a superseded job that is stopping.
        const done = (s.stages_done ?? []).length;
        const what = s.state === 'running' ? `${stageName(s.stage)}…` : `${s.state}…`;
        this.showProgress(s.fraction ?? 0, `${what} (${done} stage${done === 1 ? '' : 's'} done, ${elapsed()})`, false);
        continue;
      }
      this.showProgress(1, `failed: ${s.error ?? 'unknown error'}`, true);
      const err = new Error(s.error ?? 'the remesh failed');
      err.shown = true;
      throw err;
    }
  }

  showProgress(fraction, text, failed) {
    $('progress').hidden = false;
    $('progress').classList.toggle('failed', failed);
    $('progress-fill').style.width = `${Math.round(Math.min(1, Math.max(0, fraction)) * 100)}%`;
    $('progress-text').textContent = text;
    $('progress').dataset.state = failed ? 'failed' : fraction >= 1 ? 'done' : 'running';
  }
}
