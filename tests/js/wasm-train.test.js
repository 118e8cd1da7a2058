// Training on other trials through the wasm module (what the batch panel's
// "Fill again, trained on the checked trials" sends): the fill learns from
// the training trials' frames, writes the target's frames only, and the
// report names the trials. GAPLESS_GENERATED_DIR points at another build's
// web/generated (default: this checkout's).
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { createEngine, outputText } from '../../web/src/worker/engine.js';
import { repoRoot } from '../../scripts/web/data.mjs';

const generated = process.env.GAPLESS_GENERATED_DIR || join(repoRoot, 'web', 'generated');

// One subject: 8 markers moving with three shared motions; frames
// [from, from + frames) of its recording, marker `gapped` missing from frame
// `missingFrom` on (-1: none), with `prefix` before every marker name.
function trc({ from = 0, frames = 300, gapped = -1, missingFrom = 0, prefix = '' }) {
  const names = Array.from({ length: 8 }, (_, i) => `${prefix}M${i + 1}`);
  const lines = [
    'PathFileType\t4\t(X/Y/Z)\tt.trc',
    'DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames',
    `100\t100\t${frames}\t8\tmm\t100\t1\t${frames}`,
    ['Frame#', 'Time', ...names.flatMap((n) => [n, '', ''])].join('\t'),
    ['', '', ...names.flatMap((_, i) => [`X${i + 1}`, `Y${i + 1}`, `Z${i + 1}`])].join('\t'),
    '',
  ];
  for (let k = 0; k < frames; k++) {
    const s = (from + k) / 100;
    const lat = [
      Math.sin(2 * Math.PI * 0.7 * s),
      Math.cos(2 * Math.PI * 0.31 * s),
      Math.sin(2 * Math.PI * 1.3 * s + 0.5),
    ];
    const cells = [k + 1, (k / 100).toFixed(2)];
    for (let m = 0; m < 8; m++)
      for (let a = 0; a < 3; a++) {
        if (m === gapped && k >= missingFrom) {
          cells.push('');
          continue;
        }
        let v = 100 * Math.sin(m * 3 + a) + 20 * s;
        for (let j = 0; j < 3; j++) v += 40 * Math.sin(1 + m * 7 + a * 5 + j * 11) * lat[j];
        cells.push(v.toFixed(5));
      }
    lines.push(cells.join('\t'));
  }
  return new TextEncoder().encode(lines.join('\n') + '\n');
}

describe('wasm: training on other trials', () => {
  let engine;
  beforeAll(async () => {
    const wasm = join(generated, 'gapless.wasm');
    if (!existsSync(wasm)) throw new Error(`${wasm} is missing: run \`npm run build:wasm\` first`);
    const { default: createGapless } = await import(pathToFileURL(join(generated, 'gapless.mjs')).href);
    engine = createEngine(await createGapless({ wasmBinary: readFileSync(wasm) }));
  });

  it("fills a marker missing for most of the target from the training trial's frames, and names it", () => {
    const target = trc({ gapped: 2, missingFrom: 30 });
    const other = trc({ from: 300 });
    const alone = engine.fill(target, {}, null, { file: 'target.trc' });
    const trained = engine.fill(target, {}, null, {
      file: 'target.trc',
      training: [{ name: 'other.trc', bytes: other }],
    });
    expect(trained.report.trainedOn).toEqual(['other.trc']);
    expect(trained.report.gaps[0].trainedOn).toEqual(['other.trc']);
    expect(trained.report.gaps[0].filled).toBe(true);
    expect(trained.report.gaps[0].expectedMeanMm).toBeLessThan(alone.report.gaps[0].expectedMeanMm / 10);
    const json = JSON.parse(trained.reportJson);
    expect(json.trained_on).toEqual(['other.trc']);
    expect(json.gaps[0].trained_on).toEqual(['other.trc']);
    expect('trained_on' in JSON.parse(alone.reportJson)).toBe(false);
    // the target's frames only, its measured cells as they were
    const rows = outputText(trained).trimEnd().split('\n').slice(6);
    const source = new TextDecoder().decode(target).trimEnd().split('\n').slice(6);
    expect(rows.length).toBe(300);
    expect(trained.xyz.length).toBe(300 * 8 * 3);
    rows.forEach((row, i) => {
      const a = row.split('\t');
      source[i].split('\t').forEach((cell, k) => {
        if (cell !== '') expect(a[k]).toBe(cell);
      });
    });
  });

  it('a training trial that shares no marker, or is no marker file, is refused by name', () => {
    const target = trc({ gapped: 2, missingFrom: 30 });
    expect(() => engine.fill(target, {}, null, { training: [{ name: 'x.trc', bytes: trc({ prefix: 'X' }) }] })).toThrow(
      /training trial x\.trc shares no marker name/,
    );
    expect(() =>
      engine.fill(target, {}, null, { training: [{ name: 'junk.txt', bytes: new TextEncoder().encode('hello\n') }] }),
    ).toThrow(/^training trial junk\.txt: /);
  });
});
