/**
 * The layering of docs/architecture.md, checked on the imports (static, re-exports and dynamic): each
 * folder of src/ may import only the folders below it. `math/` imports nothing; `core/` holds the
 * ground-floor types. A new import that breaks the order fails here, with the file named.
 */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';

const SRC = join(process.cwd(), 'src');

/** Which folders each folder may import (besides itself). `(top)` is src/*.ts: index, define, plugin... */
const ALLOWED: Record<string, readonly string[]> = {
  math: [],
  core: ['math'],
  tracking: ['core', 'math'],
  physics: ['core', 'math'],
  storage: ['core', 'math'],
  render: ['core', 'math', 'tracking'],
  calibration: ['core', 'math', 'tracking'],
  // The contract, registry and spec helpers; the type folders import only src/plugin.ts (plugin-boundaries.test.ts).
  items: ['core', 'math', 'physics', '(top)'],
  session: ['core', 'math', 'tracking', 'render', 'physics', 'items'],
  elements: ['core', 'math', 'tracking', 'render', 'physics', 'items', 'calibration', 'session', 'storage'],
  '(top)': ['core', 'math', 'tracking', 'render', 'physics', 'items', 'calibration', 'session', 'storage', 'elements'],
  react: ['core', 'math', 'elements'], // truesize-tryon/react: a top layer, types of the element and its events
};

function files(dir: string): string[] {
  return readdirSync(dir).flatMap((f) => {
    const p = join(dir, f);
    return statSync(p).isDirectory() ? files(p) : p.endsWith('.ts') ? [p] : [];
  });
}

const folderOf = (file: string): string => {
  const parts = relative(SRC, file).split('/');
  return parts.length === 1 ? '(top)' : parts[0]!;
};

export function importsOf(code: string): string[] {
  const out: string[] = [];
  for (const m of code.matchAll(/(?:^|\n)\s*(?:import|export)\b[^'"`;]*?from\s*['"]([^'"]+)['"]/g)) out.push(m[1]!);
  for (const m of code.matchAll(/\bimport\(\s*['"]([^'"]+)['"]\s*\)/g)) out.push(m[1]!);
  return out.filter((s) => s.startsWith('.'));
}

describe('src/ layering', () => {
  const all = files(SRC);

  it('knows every folder', () => {
    const folders = new Set(all.map(folderOf));
    expect([...folders].filter((f) => !(f in ALLOWED))).toEqual([]);
  });

  it('imports only go down', () => {
    const bad: string[] = [];
    for (const file of all) {
      const from = folderOf(file);
      for (const spec of importsOf(readFileSync(file, 'utf8'))) {
        const to = folderOf(resolve(dirname(file), spec));
        if (to !== from && !ALLOWED[from]!.includes(to)) bad.push(`${relative(SRC, file)} -> ${spec} (${from} -> ${to})`);
      }
    }
    expect(bad).toEqual([]);
  });

  it('the rule can fail', () => {
    expect(importsOf("import { Session } from '../session/session.js';\nconst x = import('../physics/load.js');")).toEqual(['../session/session.js', '../physics/load.js']);
    expect(ALLOWED.math).toEqual([]);
    expect(ALLOWED.core).not.toContain('items');
  });
});
