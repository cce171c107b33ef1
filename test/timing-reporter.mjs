// Prints how long each browser test file took, slowest first, when the run ends: `npm test` should stay
// within about 20 minutes on a 2-core machine, and this says where the minutes go. Files run two at a time
// (web-test-runner.config.mjs), so the time between one file's report and the next is that file's share of
// the run, not its own duration: a long file overlaps the short ones beside it.
export function timingReporter() {
  let last = 0;
  const times = [];
  return {
    start() {
      last = Date.now();
    },
    reportTestFileResults({ testFile }) {
      const now = Date.now();
      times.push([testFile, now - last]);
      last = now;
    },
    onTestRunFinished() {
      if (!times.length) return;
      const total = times.reduce((s, [, ms]) => s + ms, 0);
      const rows = [...times].sort((a, b) => b[1] - a[1]);
      const root = process.cwd() + '/';
      console.log(`\nbrowser test files by time (${(total / 1000).toFixed(0)} s in all):`);
      for (const [file, ms] of rows) {
        console.log(`  ${(ms / 1000).toFixed(1).padStart(6)} s  ${file.replace(root, '')}`);
      }
    },
  };
}
