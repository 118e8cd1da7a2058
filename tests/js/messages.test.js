// The page's failure messages: the size limit, a reader's message, the
// engine stopping, a fill abandoned for another file.
import { describe, expect, it } from 'vitest';
import { describeReadError } from '../../web/src/shared/filetype.js';
import {
  MAX_FILE_BYTES,
  abandonedFillMessage,
  engineStoppedMessage,
  fileTooLargeMessage,
  fillProgressText,
  readerNotesMessage,
} from '../../web/src/shared/messages.js';
import { EngineStoppedError } from '../../web/src/shared/protocol.js';

describe('size limit', () => {
  it('is 200 MB (MiB), checked on the size alone', () => {
    expect(MAX_FILE_BYTES).toBe(200 * 1024 * 1024);
    expect(fileTooLargeMessage('ok.trc', MAX_FILE_BYTES)).toBeNull();
    expect(fileTooLargeMessage('ok.trc', 0)).toBeNull();
    expect(fileTooLargeMessage('ok.trc', 5e6)).toBeNull();
  });

  it('refuses one byte more, saying the size, the limit and why', () => {
    const m = fileTooLargeMessage('big.trc', MAX_FILE_BYTES + 1);
    expect(m).toMatch(/^"big\.trc" is 200 MB, over the 200 MB limit\./);
    expect(m).toMatch(/wasm32: 2–4 GB/);
    expect(m).toMatch(/the parsed trial and the PCA's working copies/);
    expect(fileTooLargeMessage('huge.c3d', 3.5 * 1024 ** 3)).toMatch(/^"huge\.c3d" is 3584 MB, over the 200 MB limit/);
  });
});

describe("a reader's message", () => {
  // What a file holds (an image, an archive, an empty file...) is the core's
  // to say: filetype.test.js checks its sentences reach the user.
  it('reaches the user as it is, naming the file', () => {
    expect(describeReadError('t.trc', 'line 3: the header ends early')).toBe(
      'Cannot read "t.trc": line 3: the header ends early.',
    );
  });
});

describe('the engine stopping', () => {
  it('a crash says the engine stopped, why, and that a fresh one runs', () => {
    const e = new EngineStoppedError('Uncaught Error: simulated crash');
    expect(engineStoppedMessage(e, { fileOpen: true })).toBe(
      'The fill engine stopped: Uncaught Error: simulated crash. A fresh one was started and your file is still open; you can fill again.',
    );
    expect(engineStoppedMessage(e)).not.toMatch(/file is still open/);
  });

  it('out of memory says so and what to try', () => {
    const e = new EngineStoppedError('out of memory (the trial is too large for this browser tab)', {
      outOfMemory: true,
    });
    expect(engineStoppedMessage(e, { fileOpen: true })).toBe(
      'The fill engine stopped: out of memory (the trial is too large for this browser tab). ' +
        'It was restarted to free its memory and your file is still open. ' +
        'Try a single method instead of auto, or a shorter part of the trial.',
    );
  });

  it('a fill abandoned for another file, and reader notes', () => {
    expect(abandonedFillMessage('big.trc', 'small.trc')).toBe(
      'The fill of "big.trc" was stopped because "small.trc" was opened; nothing from it was kept.',
    );
    expect(readerNotesMessage('a.trc', [])).toBeNull();
    expect(
      readerNotesMessage('a.trc', ["line 3: NumFrames says '464' but the file has 8 data rows; using the rows"]),
    ).toBe(`Opened "a.trc" with a note: line 3: NumFrames says '464' but the file has 8 data rows; using the rows.`);
    expect(readerNotesMessage('a.trc', ['a.', 'b', 'c', 'd', 'e'])).toBe(
      'Opened "a.trc" with 5 notes: a; b; c (and 2 more).',
    );
  });

  it("names the page's control where the core's note names a CLI flag", () => {
    // the core's wording (core/src/io/reader_util.cpp)
    const note =
      'marker LSHO is exactly 0, 0, 0 in 30 frames (61-90): read as a position; if the exporter wrote zeros for a gap, use --zeros-missing';
    const text = readerNotesMessage('z.trc', [note]);
    expect(text).not.toMatch(/--zeros-missing/);
    expect(text).toMatch(/if the exporter wrote zeros for a gap, tick "0, 0, 0 is a gap" beside Open file\.$/);
    expect(
      readerNotesMessage('z.trc', [
        '3 markers are exactly 0, 0, 0 in some frames (read as positions; see --zeros-missing)',
      ]),
    ).toMatch(/see "0, 0, 0 is a gap" beside Open file\)\.$/);
  });
});

describe('fill progress text', () => {
  it('says how far and on what; no time left before there is something to extrapolate from', () => {
    expect(fillProgressText(0, 10, 'LKNE (pca)', 0)).toBe('Filling… 0 % (LKNE (pca))');
    expect(fillProgressText(1, 2, 'B', 400)).toBe('Filling… 50 % (B)');
    expect(fillProgressText(1, 100, 'B', 5000)).toBe('Filling… 1 % (B)');
  });
  it('extrapolates the time left from the time so far', () => {
    expect(fillProgressText(1, 4, 'B', 3000)).toBe('Filling… 25 % (B) · about 9 s left');
    expect(fillProgressText(10, 100, '', 30000)).toBe('Filling… 10 % · about 5 min left');
    expect(fillProgressText(4, 4, 'B', 3000)).toBe('Filling… 100 % (B)');
  });
});
