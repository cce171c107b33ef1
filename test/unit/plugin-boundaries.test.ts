/**
 * Plugin boundaries: every item type under src/items/<type>/ imports only the public plugin entry
 * (src/plugin.ts, published as `truesize-tryon/plugin`), three, and files of its own folder, exactly as a
 * third-party plugin must. And every such folder is registered as a built-in type.
 */
import { readdirSync, readFileSync, statSync, existsSync } from 'node:fs';
import { join, relative, resolve } from 'node:path';

const ROOT = process.cwd();
const ITEMS = join(ROOT, 'src/items');

const typeFolders = readdirSync(ITEMS).filter((d) => statSync(join(ITEMS, d)).isDirectory());

function sources(dir: string): string[] {
  return readdirSync(dir).flatMap((f) => {
    const p = join(dir, f);
    return statSync(p).isDirectory() ? sources(p) : p.endsWith('.ts') ? [p] : [];
  });
}

/** Module specifiers of static imports, re-exports and dynamic imports. */
function specifiers(code: string): string[] {
  const out: string[] = [];
  for (const m of code.matchAll(/(?:^|\n)\s*(?:import|export)\b[^'"`;]*?from\s*['"]([^'"]+)['"]/g)) out.push(m[1]!);
  for (const m of code.matchAll(/(?:^|\n)\s*import\s*['"]([^'"]+)['"]/g)) out.push(m[1]!);
  for (const m of code.matchAll(/\bimport\(\s*['"]([^'"]+)['"]\s*\)/g)) out.push(m[1]!);
  return out;
}

describe('item plugins use only the plugin entry', () => {
  it('finds the item folders', () => {
    expect(typeFolders).toContain('glasses');
  });

  for (const type of typeFolders) {
    it(`${type}/ imports only truesize-tryon/plugin, three and its own files`, () => {
      const folder = join(ITEMS, type);
      const bad: string[] = [];
      for (const file of sources(folder)) {
        for (const spec of specifiers(readFileSync(file, 'utf8'))) {
          if (spec === 'three' || spec.startsWith('three/')) continue;
          if (!spec.startsWith('.')) { bad.push(`${relative(ROOT, file)}: ${spec}`); continue; }
          const target = resolve(file, '..', spec).replace(/\.js$/, '.ts');
          const ok = target === join(ROOT, 'src/plugin.ts') || target.startsWith(folder + '/');
          if (!ok) bad.push(`${relative(ROOT, file)}: ${spec}`);
        }
      }
      expect(bad).toEqual([]);
    });

    it(`${type} is a registered built-in type with an index.ts entry`, () => {
      expect(existsSync(join(ITEMS, type, 'index.ts'))).toBe(true);
      expect(readFileSync(join(ITEMS, 'builtins.ts'), 'utf8')).toMatch(new RegExp(`\\b${type}: \\(\\) => import\\('\\./${type}/index\\.js'\\)`));
    });
  }

  it('catches a forbidden import (the rule can fail)', () => {
    const code = "import { canonicalFace } from '../../tracking/canonical-face.js';\nimport { Group } from 'three';";
    expect(specifiers(code)).toEqual(['../../tracking/canonical-face.js', 'three']);
  });
});
