// One row per marker across the trial's duration, its gaps drawn as marks
// (red before a fill, orange once filled, red again where a gap stayed
// unfilled). Clicking a row (or Enter on it) selects that marker.

export class GapOverview {
  constructor(container, { onSelect } = {}) {
    this.container = container;
    this.onSelect = onSelect || (() => {});
    this.rows = [];
    this.marks = new Map();
    container.addEventListener('click', (e) => {
      const row = e.target.closest('[data-marker]');
      if (row) this.onSelect(Number(row.dataset.marker));
    });
    container.addEventListener('keydown', (e) => {
      const row = e.target.closest('[data-marker]');
      if (!row) return;
      if (e.key === 'Enter') {
        e.preventDefault();
        e.stopPropagation();
        this.onSelect(Number(row.dataset.marker));
      }
    });
  }

  // gaps: [{marker, start, end}] (0-based, inclusive frames)
  setTrial(markers, numFrames, gaps) {
    this.container.replaceChildren();
    this.rows = [];
    this.marks = new Map();
    this.numFrames = numFrames;
    const byMarker = markers.map(() => []);
    gaps.forEach((g, index) => byMarker[g.marker].push({ ...g, index }));
    const fragment = document.createDocumentFragment();
    markers.forEach((name, i) => {
      const row = document.createElement('div');
      row.className = 'gap-row';
      row.dataset.marker = String(i);
      row.tabIndex = 0;
      row.setAttribute('role', 'option');
      row.setAttribute('aria-selected', 'false');
      const label = document.createElement('span');
      label.className = 'gap-name';
      label.textContent = String(name).split(':').pop(); // 'Subject:LASI' -> 'LASI'
      label.title = name;
      const track = document.createElement('span');
      track.className = 'gap-track';
      for (const g of byMarker[i]) {
        const mark = document.createElement('i');
        mark.className = 'gap-mark';
        mark.style.left = `${(100 * g.start) / numFrames}%`;
        mark.style.width = `max(2px, ${(100 * (g.end - g.start + 1)) / numFrames}%)`;
        mark.title = `${name}: frames ${g.start + 1}–${g.end + 1}`;
        track.appendChild(mark);
        this.marks.set(`${g.marker}:${g.start}`, mark);
      }
      const count = document.createElement('span');
      count.className = 'gap-count';
      count.textContent = byMarker[i].length ? String(byMarker[i].length) : '';
      row.append(label, track, count);
      fragment.appendChild(row);
      this.rows.push(row);
    });
    this.container.appendChild(fragment);
  }

  // After a fill: mark each reported gap filled or not.
  setStatus(reportGaps) {
    for (const g of reportGaps) {
      const mark = this.marks.get(`${g.marker}:${g.start}`);
      if (!mark) continue;
      mark.classList.toggle('filled', !!g.filled);
      mark.classList.toggle('unfilled', !g.filled);
    }
  }

  setSelected(marker) {
    this.rows.forEach((row, i) => {
      const on = i === marker;
      row.classList.toggle('selected', on);
      row.setAttribute('aria-selected', on ? 'true' : 'false');
    });
    // Scroll only the list itself (scrollIntoView would scroll the page too).
    const row = this.rows[marker];
    const box = this.container;
    if (row && box.clientHeight) {
      const top = row.offsetTop; // .gap-overview is position: relative
      if (top < box.scrollTop) box.scrollTop = top;
      else if (top + row.offsetHeight > box.scrollTop + box.clientHeight)
        box.scrollTop = top + row.offsetHeight - box.clientHeight;
    }
  }
}
