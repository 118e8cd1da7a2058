// The batch panel: one row per file with its status while the pool works,
// the timing once it is done, and "Download all (zip)". Hidden until a batch
// starts. The scheduling is batch.js's; the zip and its names downloads.js's;
// summary.csv is the core's (a worker's summary request).
import { createEntries, requeue, runBatch, statusText } from './batch.js';
import { batchFiles, downloadBlob, summaryRows, zipFiles } from './downloads.js';
import { readFileBytes } from './files.js';
import { formatMm } from '../shared/gaps.js';
import { summaryExpectedMm } from '../shared/summary.js';

const seconds = (ms) => `${(ms / 1000).toFixed(2)} s`;

export class BatchPanel {
  // el: {panel, table, status, download, cancel, close}. createClient(lane)
  // -> a GaplessClient; workers: pool size; getOptions() -> fill options and
  // getRead() -> how files are read (both asked when a batch starts); checkFile(name, size) -> null or why the
  // file is refused before it is read; onOpen(entry) when a row is clicked;
  // nextRequest() -> the page's next request number, which the table carries
  // as data-request while its data-state goes reading, running, then done,
  // cancelled or failed.
  constructor(
    el,
    { createClient, workers, getOptions, getRead = () => ({}), checkFile = () => null, onOpen = () => {}, nextRequest },
  ) {
    this.el = el;
    this.createClient = createClient;
    this.workers = workers;
    this.getOptions = getOptions;
    this.getRead = getRead;
    this.checkFile = checkFile;
    this.onOpen = onOpen;
    let requests = 0;
    this.nextRequest = nextRequest || (() => ++requests);
    this.entries = [];
    this.rows = [];
    this.options = null;
    this.read = {};
    this.summary = null;
    this.abort = null;
    this.running = false;
    // the expected-error column, after those of index.html
    const head = el.table.tHead && el.table.tHead.rows[0];
    if (head && !head.querySelector('[data-column=expected]')) {
      const th = document.createElement('th');
      th.dataset.column = 'expected';
      th.textContent = 'Expected error';
      th.title = "Mean expected error of the file's fills (self-validation), in mm";
      head.appendChild(th);
    }
    // Training on other trials: a checkbox per row (and one for all) marks
    // the trials that train the others' fills; "Fill again" runs the batch
    // again with them (each trial trains on the checked others, never on
    // itself). The report names them (trained_on).
    if (head && !head.querySelector('[data-column=train]')) {
      const th = document.createElement('th');
      th.dataset.column = 'train';
      th.title = "Use this trial's frames to train the other trials' fills";
      const all = document.createElement('input');
      all.type = 'checkbox';
      all.setAttribute('data-testid', 'batch-train-all');
      all.setAttribute('aria-label', 'Train every trial on the others');
      all.addEventListener('change', () => {
        for (const entry of this.entries) entry.train = all.checked;
        for (const tr of this.rows) {
          const box = tr.querySelector('input[type=checkbox]');
          if (box) box.checked = all.checked;
        }
        this.updateTrainButton();
      });
      th.append(all, ' Train');
      head.appendChild(th);
      this.trainAll = all;
    }
    this.trainButton = document.createElement('button');
    this.trainButton.type = 'button';
    this.trainButton.disabled = true;
    this.trainButton.setAttribute('data-testid', 'batch-train');
    this.trainButton.textContent = 'Fill again, trained on the checked trials';
    this.trainButton.title = "Fill every trial again, its models trained on the checked trials' frames too";
    el.download.before(this.trainButton);
    this.trainButton.addEventListener('click', () => this.fillTrained());
    el.download.addEventListener('click', () => this.download());
    el.cancel.addEventListener('click', () => this.abort?.abort());
    el.close.addEventListener('click', () => {
      if (this.running) return;
      el.panel.hidden = true;
      this.entries = [];
      this.rows = [];
      el.table.tBodies[0].replaceChildren();
    });
    el.table.addEventListener('click', (e) => {
      if (e.target.closest('input')) return; // a training checkbox, not an open
      const tr = e.target.closest('tr[data-index]');
      const entry = tr && this.entries[Number(tr.dataset.index)];
      if (entry && entry.bytes) this.onOpen(entry);
    });
  }

  setStatus(text) {
    this.el.status.textContent = text;
  }

  // files: [{file, path}] or a promise of it (a folder being walked).
  async start(files) {
    this.el.panel.hidden = false;
    if (this.running) {
      this.setStatus('A batch is running: cancel it before starting another.');
      return null;
    }
    return this.guardedRun(async () => {
      const { table } = this.el;
      table.dataset.state = 'reading';
      for (const key of ['totalMs', 'fillSumMs', 'wallSumMs', 'workers', 'done', 'failed']) delete table.dataset[key];
      this.setStatus('Reading the dropped files…');
      const list = await files;
      this.entries = createEntries(
        list.map(({ file, path }) => ({
          name: file.name,
          path: path || file.name,
          load: () => readFileBytes(file),
        })),
      );
      this.entries.forEach((entry, i) => {
        const refused = this.checkFile(list[i].file.name, list[i].file.size);
        if (refused) {
          entry.status = 'failed';
          entry.message = refused;
        }
      });
      this.renderRows();
      table.dataset.files = String(this.entries.length);
      if (!this.entries.length) {
        this.setStatus('No marker files (TRC, C3D, CSV, TSV) in what was dropped.');
        table.dataset.state = 'done';
        return null;
      }
      this.options = this.getOptions();
      this.read = this.getRead();
      return await this.run([]);
    });
  }

  // Runs `work` (async: reads, fills, -> its summary or null) as one batch
  // request: the panel is running (the table has a new data-request, the
  // download waits); a failure is the status's and data-state failed; either
  // way the controls come back.
  async guardedRun(work) {
    this.running = true;
    const { table, download, cancel } = this.el;
    table.dataset.request = String(this.nextRequest());
    download.disabled = true;
    this.summary = null;
    try {
      return await work();
    } catch (e) {
      this.setStatus(`The batch stopped: ${e.message}`);
      table.dataset.state = 'failed';
      return null;
    } finally {
      this.running = false;
      cancel.disabled = true;
      this.abort = null;
      this.updateTrainButton();
    }
  }

  // Fills the queued entries (training: the entries that train the others).
  async run(training) {
    const { table, cancel } = this.el;
    this.abort = new AbortController();
    cancel.disabled = false;
    this.trainButton.disabled = true;
    table.dataset.state = 'running';
    table.dataset.trainedOn = String(training.length);
    const workers = Math.min(this.workers, this.entries.length);
    const trained = training.length ? `, trained on ${training.length} of them` : '';
    this.setStatus(`Filling ${this.entries.length} files with ${workers} worker${workers === 1 ? '' : 's'}${trained}…`);
    const summary = await runBatch(this.entries, {
      createClient: this.createClient,
      workers: this.workers,
      options: this.options,
      read: this.read,
      onUpdate: (entry) => this.queueRow(entry),
      signal: this.abort.signal,
      training,
    });
    this.finish(summary);
    return summary;
  }

  updateTrainButton() {
    const checked = this.entries.filter((e) => e.train).length;
    // one checked trial trains the others; it needs another to train itself
    this.trainButton.disabled = this.running || checked === 0 || this.entries.length < 2;
    if (this.trainAll) this.trainAll.checked = checked > 0 && checked === this.entries.length;
  }

  // The batch again, every trial trained on the checked ones (but itself).
  async fillTrained() {
    if (this.running) return null;
    const training = this.entries.filter((e) => e.train);
    if (!training.length) return null;
    return this.guardedRun(async () => {
      this.options = this.getOptions();
      this.read = this.getRead();
      requeue(this.entries);
      for (const entry of this.entries) this.renderRow(entry);
      return await this.run(training);
    });
  }

  finish(summary) {
    const { table, download } = this.el;
    cancelAnimationFrame(this.frameRequest);
    this.flushRows();
    this.summary = summary;
    const failed = this.entries.filter((e) => e.status === 'failed').length;
    const parts = [`${summary.done} of ${this.entries.length} files filled`];
    if (failed) parts.push(`${failed} failed`);
    if (summary.cancelled) parts.push(`${summary.cancelled} cancelled`);
    this.setStatus(
      `${parts.join(', ')} · ${summary.workers} worker${summary.workers === 1 ? '' : 's'} · ` +
        `wall time ${seconds(summary.totalMs)} · sum of fill times ${seconds(summary.fillSumMs)}`,
    );
    Object.assign(table.dataset, {
      state: summary.cancelled ? 'cancelled' : 'done',
      totalMs: String(Math.round(summary.totalMs * 10) / 10),
      fillSumMs: String(Math.round(summary.fillSumMs * 10) / 10),
      wallSumMs: String(Math.round(summary.wallSumMs * 10) / 10),
      workers: String(summary.workers),
      done: String(summary.done),
      failed: String(failed),
    });
    download.disabled = summary.done === 0;
  }

  // Progress comes once per marker: rows are redrawn at most once a frame,
  // so the page's thread stays out of the workers' way.
  queueRow(entry) {
    this.dirty ||= new Set();
    this.dirty.add(entry);
    if (this.frameRequest) return;
    this.frameRequest = requestAnimationFrame(() => this.flushRows());
  }

  flushRows() {
    this.frameRequest = 0;
    const dirty = this.dirty || new Set();
    this.dirty = null;
    for (const entry of dirty) this.renderRow(entry);
  }

  renderRows() {
    const tbody = this.el.table.tBodies[0];
    this.rows = this.entries.map((entry) => {
      const tr = document.createElement('tr');
      tr.dataset.index = String(entry.index);
      tr.tabIndex = 0;
      tr.title = 'Open this file in the viewer (once it has been read)';
      for (let k = 0; k < 8; k++) tr.appendChild(document.createElement('td'));
      tr.cells[0].textContent = entry.path;
      tr.cells[1].className = 'status';
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = entry.train;
      box.setAttribute('data-testid', 'batch-train-check');
      box.setAttribute('aria-label', `Train the other trials on ${entry.path}`);
      box.addEventListener('change', () => {
        entry.train = box.checked;
        this.updateTrainButton();
      });
      tr.cells[7].appendChild(box);
      return tr;
    });
    tbody.replaceChildren(...this.rows);
    for (const entry of this.entries) this.renderRow(entry);
  }

  renderRow(entry) {
    const tr = this.rows[entry.index];
    if (!tr) return;
    const t = entry.trial;
    tr.dataset.status = entry.status;
    tr.className = entry.status === 'done' ? 'ok' : entry.status === 'failed' ? 'bad' : '';
    const cells = [
      entry.path,
      statusText(entry),
      t ? t.markers.length : '',
      t ? t.numFrames : '',
      t ? t.gaps.length : '',
      entry.fillMs == null ? '' : Math.round(entry.fillMs),
      // the mean expected error of the file's fills, as its summary line says it
      entry.status === 'done' ? formatMm(summaryExpectedMm(entry.result.summaryHeader, entry.result.summaryLine)) : '',
    ];
    cells.forEach((v, k) => {
      const s = String(v);
      if (tr.cells[k].textContent !== s) tr.cells[k].textContent = s;
    });
  }

  // summary.csv from the core: the filled files' own lines, and the core's
  // line for each file that failed or was cancelled, asked of a worker of
  // its own (the batch's have been disposed; the single-file view's may be
  // filling).
  async summaryCsv() {
    const client = this.createClient(-1);
    try {
      return await client.summary(summaryRows(this.entries));
    } finally {
      client.dispose();
    }
  }

  async download() {
    if (!this.entries.some((e) => e.status === 'done') || this.running) return;
    const { download } = this.el;
    download.disabled = true;
    const before = this.el.status.textContent;
    this.setStatus('Making the zip…');
    try {
      const zip = await zipFiles(batchFiles(this.entries, await this.summaryCsv()));
      downloadBlob(zip, 'gapless_batch.zip', 'application/zip');
      this.setStatus(before);
    } catch (e) {
      this.setStatus(`The zip could not be made: ${e.message}`);
    } finally {
      download.disabled = false;
    }
  }
}
