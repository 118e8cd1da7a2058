// The page's failure messages: the size limit, formats that are never marker
// data, the engine stopping, a fill abandoned for another file.
import { describe, expect, it } from 'vitest';
import { detectFileType, unsupportedFormatMessage, describeReadError } from '../../web/src/filetype.js';
import {
  MAX_FILE_BYTES,
  abandonedFillMessage,
  engineStoppedMessage,
  fileTooLargeMessage,
  readerNotesMessage,
} from '../../web/src/messages.js';
import { EngineStoppedError } from '../../web/src/protocol.js';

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

const PNG = new Uint8Array([0x89, 0x50, 0x4e, 0x47, 13, 10, 26, 10, 0, 0, 0, 13]);
const ZIP = new Uint8Array([0x50, 0x4b, 0x03, 0x04, 20, 0, 0, 0]);
const MAT = new TextEncoder().encode('MATLAB 5.0 MAT-file, Platform: PCWIN64, Created on: Mon Jan  1 00:00:00 2018');
const TRC = new TextEncoder().encode('PathFileType\t4\t(X/Y/Z)\ta.trc\n');

describe('formats that are never marker data', () => {
  it('a PNG, a ZIP and a MATLAB file are refused with what they look like and what to do', () => {
    const png = unsupportedFormatMessage('photo.trc', detectFileType(PNG, 'photo.trc'));
    expect(png).toBe(
      'Cannot read "photo.trc": it is not a marker file. It looks like a PNG image. ' +
        'Gapless reads TRC, C3D, CSV and TSV files; an image holds no marker positions.',
    );
    expect(unsupportedFormatMessage('a.zip', detectFileType(ZIP, 'a.zip'))).toMatch(
      /It looks like a ZIP archive \(or an Office document\)\. .*unzip an archive/,
    );
    expect(unsupportedFormatMessage('trial.mat', detectFileType(MAT, 'trial.mat'))).toMatch(
      /It looks like a MATLAB \.mat file\. .*writematrix/,
    );
  });

  it('an empty file is refused before the reader, said once', () => {
    expect(unsupportedFormatMessage('e.trc', detectFileType(new Uint8Array(0), 'e.trc'))).toBe(
      'Cannot read "e.trc": the file is empty (0 bytes).',
    );
  });

  it('a marker file, or a binary the reader must judge, passes through', () => {
    expect(unsupportedFormatMessage('a.trc', detectFileType(TRC, 'a.trc'))).toBeNull();
    expect(unsupportedFormatMessage('x.bin', detectFileType(new Uint8Array([1, 0, 2]), 'x.bin'))).toBeNull();
    // the reader's own message names the line
    expect(describeReadError('t.trc', detectFileType(TRC, 't.trc'), 'line 3: the header ends early')).toBe(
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
});
