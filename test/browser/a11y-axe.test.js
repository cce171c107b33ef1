// An automated accessibility check (axe-core 4, WCAG 2.1 A and AA rules) of the demo storefront: the shop
// index and a product page of each kind, in an iframe, with the SDK's elements in them (their shadow DOM
// is checked too: axe walks open shadow roots). The product pages are checked before and after a sample
// photo is tried on, so the fit panel, the size picker with a recommendation, the tape measure and the
// compare view are in the check. Serious and critical violations fail the test; the rest are logged.
import { assert } from './helpers/assert.js';
import { page, until } from './helpers/pages.js';

const AXE = '/node_modules/axe-core/axe.min.js';
const PAGES = [
  ['/examples/index.html', false],
  ['/examples/product.html?id=metro-rectangle', true],
  ['/examples/product.html?id=field-40', true],
];

async function axeOn(frame) {
  const win = frame.contentWindow;
  if (!win.axe) {
    const script = frame.contentDocument.createElement('script');
    script.src = AXE;
    const loaded = new Promise((r) => (script.onload = r));
    frame.contentDocument.head.append(script);
    await loaded;
  }
  const results = await win.axe.run(frame.contentDocument, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa', 'best-practice'] }, resultTypes: ['violations'] });
  return results.violations;
}

function describeViolations(violations) {
  return violations.map((v) => `${v.impact} ${v.id} (${v.nodes.length}): ${v.help}; e.g. ${v.nodes[0]?.target.join(' ')}`).join('\n  ');
}

describe('accessibility of the demo pages (axe-core)', function () {
  this.timeout(600000);
  const rows = [];
  after(() => console.log(`axe-core on the demo pages:\n  ${rows.join('\n  ')}`));

  for (const [url, tryOn] of PAGES) {
    it(`${url}: no serious or critical violations${tryOn ? ', before and after a sample photo is tried on' : ''}`, async () => {
      const frame = await page(url, { width: 1280, height: 900 });
      try {
        const doc = frame.contentDocument;
        await until('the page content', () => doc.querySelector('.card, #size-table tbody tr'), 30000);
        const check = async (when) => {
          const violations = await axeOn(frame);
          const bad = violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
          rows.push(`${url} (${when}): ${violations.length} rules violated, ${bad.length} serious or critical${violations.length ? `\n  ${describeViolations(violations)}` : ''}`);
          assert(bad.length === 0, `${url} (${when}): ${describeViolations(bad)}`);
        };
        await check('loaded');
        if (tryOn) {
          doc.getElementById('start-photo').click();
          const viewer = doc.getElementById('viewer');
          await until('a fit report on the sample photo', () => viewer.fitReport, 120000);
          await new Promise((r) => setTimeout(r, 1000));
          await check('tried on');
        }
      } finally {
        frame.remove();
      }
    });
  }
});
