import { describe, expect, it } from 'vitest';
import { describeReadError, detectFileType, extensionOf } from '../../web/src/filetype.js';

const enc = (s) => new TextEncoder().encode(s);

describe('detectFileType', () => {
  it('recognises TRC by content, whatever the name', () => {
    expect(detectFileType(enc('PathFileType\t4\t(X/Y/Z)\tx.trc\n'), 'data.txt').kind).toBe('trc');
    expect(detectFileType(enc('\uFEFFPathFileType\t4\n'), '').kind).toBe('trc');
  });

  it('recognises CSV exports', () => {
    expect(detectFileType(enc('Trajectories\n100\n'), 'x').kind).toBe('csv');
    expect(detectFileType(enc('1.0,2.0,3.0\n'), 'gait-raw.c3d').kind).toBe('csv');
    expect(detectFileType(enc('anything'), 'x.csv').kind).toBe('csv');
  });

  it('recognises binary files and says what they look like', () => {
    const c3d = new Uint8Array(1024);
    c3d[0] = 2;
    c3d[1] = 0x50;
    expect(detectFileType(c3d, 'walk.c3d')).toMatchObject({ kind: 'c3d', label: 'a C3D file' });
    expect(detectFileType(new Uint8Array([0x89, 0x50, 0x4e, 0x47, 13, 10]), 'x.trc').kind).toBe('png');
    expect(detectFileType(new Uint8Array([0x50, 0x4b, 3, 4, 0]), 'x.trc').kind).toBe('zip');
    expect(detectFileType(enc('MATLAB 5.0 MAT-file'), 'x.mat').kind).toBe('mat');
    expect(detectFileType(new Uint8Array([1, 2, 0, 4]), 'x').kind).toBe('binary');
    expect(detectFileType(new Uint8Array(0), 'x').kind).toBe('empty');
  });

  it('takes an ArrayBuffer too', () => {
    expect(detectFileType(enc('PathFileType\t4').buffer, '').kind).toBe('trc');
  });
});

describe('describeReadError', () => {
  it('names the file, the problem, and the look of a non-trial file', () => {
    expect(describeReadError('a.trc', { kind: 'trc' }, 'line 4: no Frame# column')).toBe(
      'Cannot read "a.trc": line 4: no Frame# column.',
    );
    expect(describeReadError('p.png', { kind: 'png', label: 'a PNG image' }, 'not a trial.')).toBe(
      'Cannot read "p.png": not a trial. It looks like a PNG image.',
    );
  });

  it('extensionOf', () => {
    expect(extensionOf('A.TRC')).toBe('trc');
    expect(extensionOf('noext')).toBe('');
  });
});
