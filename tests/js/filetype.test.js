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
      'Cannot read "p.png": not a trial; it looks like a PNG image.',
    );
  });

  // The page used to append its own explanation to the reader's message:
  // 'Cannot read "e.trc": empty file. It looks like an empty file.'
  it('an empty file is said once, as one sentence', () => {
    const zero = detectFileType(new Uint8Array(0), 'e.trc');
    expect(describeReadError('e.trc', zero, 'empty file')).toBe('Cannot read "e.trc": the file is empty (0 bytes).');
    const blank = detectFileType(enc('  \n\n\t\n'), 'b.trc');
    expect(describeReadError('b.trc', blank, 'empty file')).toBe(
      'Cannot read "b.trc": the file is empty (it holds only spaces and blank lines).',
    );
  });

  it('what the file looks like is added only when the reason does not say it already', () => {
    const nul = detectFileType(new Uint8Array([0x61, 0x62, 0x63, 0, 0x64]), 'n.csv');
    expect(nul.kind).toBe('binary');
    const notText = 'not a text file: byte 4 is 0x00 (expected a TRC, C3D, CSV or TSV file)';
    expect(describeReadError('n.csv', nul, notText)).toBe(`Cannot read "n.csv": ${notText}.`);
    const c3d = new Uint8Array(1024);
    c3d[0] = 2;
    c3d[1] = 0x50;
    const reason = 'parameter section, byte 516: unknown processor type 0 (expected 84 Intel, 85 DEC or 86 SGI/MIPS)';
    // named .c3d: the name says it
    expect(describeReadError('w.c3d', detectFileType(c3d, 'w.c3d'), reason)).toBe(`Cannot read "w.c3d": ${reason}.`);
    // C3D bytes under another name: worth saying, in the same sentence
    expect(describeReadError('w.trc', detectFileType(c3d, 'w.trc'), reason)).toBe(
      `Cannot read "w.trc": ${reason}; it looks like a C3D file.`,
    );
    expect(describeReadError('w.trc', detectFileType(c3d, 'w.trc'), 'C3D: no POINT group')).toBe(
      'Cannot read "w.trc": C3D: no POINT group.',
    );
  });

  it('UTF-16 text is recognised, and named once whether or not the reader names it', () => {
    const u16 = new Uint8Array([0xff, 0xfe, ...Array.from(enc('PathFileType\t4\n'), (c) => [c, 0]).flat()]);
    expect(detectFileType(u16, 'u.trc')).toMatchObject({ kind: 'utf16', text: false });
    const be = new Uint8Array([0xfe, 0xff, ...Array.from(enc('Frame,X\n'), (c) => [0, c]).flat()]);
    expect(detectFileType(be, 'u.csv').kind).toBe('utf16');
    // no BOM, but every other byte NUL
    expect(detectFileType(new Uint8Array(Array.from(enc('Frame#\tTime\n'), (c) => [c, 0]).flat()), 'u.trc').kind).toBe(
      'utf16',
    );
    const type = detectFileType(u16, 'u.trc');
    expect(describeReadError('u.trc', type, 'not a text file: byte 4 is 0x00')).toBe(
      'Cannot read "u.trc": not a text file: byte 4 is 0x00; it looks like UTF-16 text (save it as UTF-8 and open that).',
    );
    const said = 'the file is UTF-16 text; save it as UTF-8 (in Excel: CSV UTF-8) and open that';
    expect(describeReadError('u.trc', type, said)).toBe(`Cannot read "u.trc": ${said}.`);
  });

  it('no sentence ends twice and nothing is repeated, for every kind', () => {
    const samples = [
      new Uint8Array(0),
      enc(' \n'),
      enc('PathFileType\t4\n'),
      enc('a,b\n'),
      new Uint8Array([1, 2, 0, 4]),
      new Uint8Array([0xff, 0xfe, 0x50, 0]),
    ];
    for (const bytes of samples) {
      const type = detectFileType(bytes, 'x.trc');
      for (const reason of ['empty file', 'empty file.', 'not a text file: byte 4 is 0x00', 'line 3: bad value.']) {
        const m = describeReadError('x.trc', type, reason);
        expect(m, `${type.kind}: ${reason}`).toMatch(/^Cannot read "x\.trc": [^]*[^.]\.$/);
        expect(m.split('. ').length, m).toBe(1);
        expect((m.match(/empty/g) || []).length, m).toBeLessThanOrEqual(1);
      }
    }
  });

  it('extensionOf', () => {
    expect(extensionOf('A.TRC')).toBe('trc');
    expect(extensionOf('noext')).toBe('');
  });
});
