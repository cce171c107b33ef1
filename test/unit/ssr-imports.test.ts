/**
 * Every dist entry imports in plain Node with no DOM, and nothing reads window, document, navigator,
 * localStorage or indexedDB at import time (server-side rendering imports the SDK). Runs the built files
 * in a child Node process whose DOM globals throw when touched.
 */
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';

const root = process.cwd();
const entries = ['index.js', 'define.js', 'glasses.js', 'calibration.js'];

// three itself checks \`typeof window\` at import (for its devtools hook); it is an external peer
// dependency, so it is loaded before the traps are set and only the SDK's own code is judged.
const script = `
await import('three');
const touched = [];
for (const name of ['window', 'document', 'navigator', 'localStorage', 'indexedDB', 'self']) {
  Object.defineProperty(globalThis, name, { configurable: true, get() { touched.push(name); throw new Error(name + ' touched at import'); } });
}
const results = {};
for (const entry of ${JSON.stringify(entries)}) {
  const mod = await import(${JSON.stringify(join(root, 'dist'))} + '/' + entry);
  results[entry] = Object.keys(mod).length;
}
console.log(JSON.stringify({ touched, results }));
`;

describe('server-side rendering safety', () => {
  const built = entries.every((e) => existsSync(join(root, 'dist', e)));

  (built ? it : it.skip)('imports every entry without a DOM and touches no browser global', () => {
    const out = execFileSync(process.execPath, ['--input-type=module', '-e', script], { cwd: root, encoding: 'utf8' });
    const { touched, results } = JSON.parse(out.trim().split('\n').pop()!);
    expect(touched).toEqual([]);
    expect(results['index.js']).toBeGreaterThan(10);
    expect(results['glasses.js']).toBeGreaterThan(0);
    expect(results['calibration.js']).toBeGreaterThan(0);
  });

  it('the build exists when the test suite runs (npm test builds first)', () => {
    expect(built).toBe(true);
  });
});
