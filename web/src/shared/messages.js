// What the page says when something goes wrong that is not the reader's own
// message: a file too large to try, the engine stopping, a fill abandoned.
// Pure functions, tested in Vitest.

// The page refuses larger files before reading them: the file's bytes, the
// parsed trial (8 bytes per coordinate), the copy a fill works on and the
// PCA's matrices must all fit in the tab's wasm32 memory, which is 2 GB (at
// most 4 GB) whatever the machine has.
export const MAX_FILE_MB = 200;
export const MAX_FILE_BYTES = MAX_FILE_MB * 1024 * 1024;

function megabytes(bytes) {
  const mb = bytes / (1024 * 1024);
  return mb >= 10 ? `${Math.round(mb)} MB` : `${mb.toFixed(1)} MB`;
}

// null when `size` (bytes) is within the limit, else the message to show.
export function fileTooLargeMessage(name, size) {
  if (!(size > MAX_FILE_BYTES)) return null;
  return (
    `"${name}" is ${megabytes(size)}, over the ${MAX_FILE_MB} MB limit. ` +
    `The fill runs in this tab's WebAssembly memory (wasm32: 2–4 GB at most), which must hold the file, ` +
    `the parsed trial and the PCA's working copies. Split the trial into shorter parts and fill each.`
  );
}

// The worker died or its engine broke (shared/protocol.js EngineStoppedError); a
// fresh worker is already starting.
export function engineStoppedMessage(error, { fileOpen = false } = {}) {
  const reason = String((error && error.message) || 'unknown reason').replace(/[.\s]+$/, '');
  const kept = fileOpen ? ' and your file is still open' : '';
  if (error && error.outOfMemory) {
    return (
      `The fill engine stopped: ${reason}. It was restarted to free its memory${kept}. ` +
      `Try a single method instead of auto, or a shorter part of the trial.`
    );
  }
  return `The fill engine stopped: ${reason}. A fresh one was started${kept}; you can fill again.`;
}

// A file opened while another one was being filled.
export function abandonedFillMessage(previousName, name) {
  return `The fill of "${previousName}" was stopped because "${name}" was opened; nothing from it was kept.`;
}

// Notes from the reader (e.g. a NumFrames that disagrees with the rows, the
// sign of a truncated file), shown once the file is open.
export function readerNotesMessage(name, warnings) {
  if (!warnings || !warnings.length) return null;
  const shown = warnings
    .slice(0, 3)
    .map((w) => pageWording(String(w)).replace(/[.\s]+$/, ''))
    .join('; ');
  const more = warnings.length > 3 ? ` (and ${warnings.length - 3} more)` : '';
  return `Opened "${name}" with ${warnings.length === 1 ? 'a note' : `${warnings.length} notes`}: ${shown}${more}.`;
}

// The core's reader notes name the CLI's flags; the page names its own
// control for the same thing.
export function pageWording(note) {
  return note
    .replace(/use --zeros-missing/g, 'tick "0, 0, 0 is a gap" beside Open file')
    .replace(/see --zeros-missing/g, 'see "0, 0, 0 is a gap" beside Open file');
}

// The status text while a fill runs: how far (per cent of the core's steps:
// for auto, one per marker and candidate of the validation, then the fills
// and the choice), what it is on, and the time left, extrapolated from the
// time so far once there is something to extrapolate from (1 s, 2 % done).
export function fillProgressText(done, total, what, elapsedMs) {
  const share = total > 0 ? Math.min(1, Math.max(0, done / total)) : 0;
  let text = `Filling… ${Math.floor(share * 100)} %`;
  if (what) text += ` (${what})`;
  if (share >= 0.02 && share < 1 && elapsedMs >= 1000) {
    const left = (elapsedMs * (1 - share)) / share / 1000;
    text +=
      left < 60 ? ` · about ${Math.max(1, Math.round(left))} s left` : ` · about ${Math.round(left / 60)} min left`;
  }
  return text;
}
