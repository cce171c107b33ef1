#!/usr/bin/env node
// The "before" build for `npm run bench`: builds a git ref (env BENCH_BASELINE, default 85d676e, the commit
// before the platform work of issue 11) into REPO/.bench-baseline/<sha>/dist, git-ignored, reused when present.
//
//   git worktree add --detach <tmp> <sha>; node_modules -> the repository's (symlink); npx rollup -c there;
//   copy its dist/ to .bench-baseline/<sha>/dist (a real directory inside the repository: the static server
//   refuses symlinks that leave it); git worktree remove <tmp>.
//
// BENCH_BASELINE=none skips it (ensureBaseline() resolves null). Run alone: node scripts/bench-baseline.mjs.
import { execFileSync } from 'node:child_process';
import { cpSync, existsSync, mkdtempSync, rmSync, symlinkSync, mkdirSync, renameSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { REPO } from './bench-browser.mjs';

export const DEFAULT_BASELINE = '85d676e';

const git = (...args) => execFileSync('git', args, { cwd: REPO, encoding: 'utf8' }).trim();

/**
 * Resolves { ref, sha, subject, dist (absolute), url (/.bench-baseline/<sha>/dist), buildMs, reused }, or null
 * for BENCH_BASELINE=none.
 */
export async function ensureBaseline(ref = process.env.BENCH_BASELINE || DEFAULT_BASELINE) {
  if (ref === 'none') return null;
  const sha = git('rev-parse', '--verify', `${ref}^{commit}`);
  const subject = git('log', '-1', '--format=%s', sha);
  const rel = `.bench-baseline/${sha}/dist`;
  const dist = join(REPO, rel);
  const info = { ref, sha, short: sha.slice(0, 7), subject, dist, url: `/${rel}`, buildMs: 0, reused: true };
  if (existsSync(join(dist, 'define.js')) && existsSync(join(dist, 'index.js'))) return info;
  const started = Date.now();
  const tmp = mkdtempSync(join(tmpdir(), `bench-baseline-${sha.slice(0, 7)}-`));
  const tree = join(tmp, 'tree');
  git('worktree', 'add', '--detach', tree, sha);
  try {
    symlinkSync(join(REPO, 'node_modules'), join(tree, 'node_modules'), 'dir');
    execFileSync(process.execPath, [join(REPO, 'node_modules/rollup/dist/bin/rollup'), '-c', '--silent'], { cwd: tree, stdio: ['ignore', 'ignore', 'inherit'] });
    if (!existsSync(join(tree, 'dist/define.js'))) throw new Error(`the build of ${sha} made no dist/define.js`);
    // Copy beside the target, then rename, so a half-copied dist is never taken for a finished one.
    const partial = `${dist}.partial-${process.pid}`;
    rmSync(partial, { recursive: true, force: true });
    mkdirSync(join(REPO, '.bench-baseline', sha), { recursive: true });
    cpSync(join(tree, 'dist'), partial, { recursive: true, dereference: true });
    rmSync(dist, { recursive: true, force: true });
    renameSync(partial, dist);
  } finally {
    try {
      git('worktree', 'remove', '--force', tree);
    } catch {
      rmSync(tree, { recursive: true, force: true });
      try { git('worktree', 'prune'); } catch { /* nothing to prune */ }
    }
    rmSync(tmp, { recursive: true, force: true });
  }
  return { ...info, buildMs: Date.now() - started, reused: false };
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  const b = await ensureBaseline();
  if (!b) console.log('baseline: none (BENCH_BASELINE=none)');
  else console.log(`baseline ${b.short} "${b.subject}": ${b.url} (${b.reused ? 'reused' : `built in ${(b.buildMs / 1000).toFixed(1)} s`})`);
}
