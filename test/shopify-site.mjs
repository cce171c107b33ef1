// The Shopify theme app block (examples/shopify) rendered the way a shop renders it, for
// test/browser/shopify-block.test.js. Used by web-test-runner.config.mjs as a middleware.
//
// renderProductPage() renders blocks/tryon.liquid with liquidjs against sample product data, with
// Shopify's own tags and filters stubbed (strictFilters: a filter nobody stubbed fails the render):
//   - {% schema %}: renders nothing; its JSON gives the settings' defaults (as the theme editor fills them)
//     and the block's "javascript"/"stylesheet" assets, which Shopify adds to the page once (the script
//     deferred): the page template below does the same;
//   - asset_url: the extension's assets on a "CDN": the other loopback name (127.0.0.1 <-> localhost), so the
//     SDK and its workers come from another origin, as from cdn.shopify.com;
//   - t: the extension's locales/<locale>.json (fallback en.default.json), with {{ name }} interpolation;
//   - json: JSON.stringify (Shopify's json filter on a JSON metafield's value).
// /shopify-site/<page>.html serves a product page (PAGES); /shopify-site/assets/<file> serves
// examples/shopify/assets/<file>, and the SDK files a merchant uploads beside them (README's "Where the SDK
// files go") from this repository's dist/.
import { createReadStream, existsSync, readFileSync } from 'node:fs';
import { extname, join } from 'node:path';
import { Liquid, Tag } from 'liquidjs';

const PREFIX = '/shopify-site/';
const SDK_FILES = ['truesize-tryon.classic.js', 'tracking-worker.js', 'calibration-worker.js', 'physics.js'];
const TYPES = { '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.map': 'application/json' };

/** The try-on spec a merchant stores in the product metafield truesize.tryon_spec (type JSON). */
export const SAMPLE_SPEC = {
  type: 'glasses',
  id: 'aviator-gold',
  name: 'Aviator, gold',
  sizes: [
    { id: '50', lensWidth: 50, bridgeWidth: 18, templeLength: 140, frameWidth: 130, lensHeight: 40 },
    { id: '54', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 42 },
  ],
};

const product = (metafields) => ({
  id: 8123456789,
  handle: 'aviator-gold',
  title: 'Aviator "Gold" <limited>',
  featured_image: null,
  metafields,
});

/** The settings a merchant would pick in the theme editor for the test pages (the rest: schema defaults). */
const TEST_SETTINGS = {
  default_size: '54',
  aspect_ratio: '3 / 4', // the photo is portrait (820 x 1024)
  accent_color: '#0a5c36',
  asset_base: '/assets/',
  photo_src: '/assets/media/faces/face_frontal_obama_pd.jpg',
};

export const PAGES = {
  'with-metafield': { product: product({ truesize: { tryon_spec: { type: 'json', value: SAMPLE_SPEC } } }), settings: TEST_SETTINGS },
  'without-metafield': { product: product({ reviews: { rating: { type: 'rating', value: 4 } } }), settings: TEST_SETTINGS },
  'with-metafield-fr': { product: product({ truesize: { tryon_spec: { type: 'json', value: SAMPLE_SPEC } } }), settings: TEST_SETTINGS, locale: 'fr' },
};

class SchemaTag extends Tag {
  constructor(token, remainTokens, liquid) {
    super(token, remainTokens, liquid);
    for (let t = remainTokens.shift(); ; t = remainTokens.shift()) {
      if (!t) throw new Error('{% schema %} without {% endschema %}');
      if (t.kind === 4 /* TokenKind.Tag */ && t.name === 'endschema') break;
    }
  }
  *render() {}
}

/** The block's {% schema %} JSON. */
export function blockSchema(root) {
  const source = readFileSync(join(root, 'examples/shopify/blocks/tryon.liquid'), 'utf8');
  const m = source.match(/{%-?\s*schema\s*-?%}([\s\S]*?){%-?\s*endschema\s*-?%}/);
  if (!m) throw new Error('blocks/tryon.liquid has no {% schema %}');
  return JSON.parse(m[1]);
}

function locales(root, locale) {
  const read = (name) => JSON.parse(readFileSync(join(root, 'examples/shopify/locales', name), 'utf8'));
  return [locale && locale !== 'en' ? read(`${locale}.json`) : {}, read('en.default.json')];
}

function engine(root, { locale, assetBase }) {
  const liquid = new Liquid({ root: join(root, 'examples/shopify/blocks'), extname: '.liquid', strictFilters: true, ownPropertyOnly: true });
  liquid.registerTag('schema', SchemaTag);
  liquid.registerFilter('asset_url', (name) => `${assetBase}${encodeURIComponent(name)}?v=1734400000`);
  const tables = locales(root, locale);
  liquid.registerFilter('t', (key, ...args) => {
    const value = tables.map((t) => key.split('.').reduce((o, k) => o?.[k], t)).find((v) => typeof v === 'string');
    if (value === undefined) return `translation missing: ${locale ?? 'en'}.${key}`;
    const vars = Object.fromEntries(args.filter(Array.isArray));
    return value.replace(/{{\s*(\w+)\s*}}/g, (_, name) => String(vars[name] ?? ''));
  });
  liquid.registerFilter('json', (value) => JSON.stringify(value ?? null));
  return liquid;
}

/**
 * A product page with the block in its section, as Shopify would render it: the block's stylesheet and
 * (deferred) script from the schema, then the block. `cdn` is the origin of asset_url's files.
 */
export async function renderProductPage(root, { product, settings = {}, locale, blockId = 'AbC123' }, { cdn = '' } = {}) {
  const schema = blockSchema(root);
  const defaults = Object.fromEntries(schema.settings.filter((s) => s.id).map((s) => [s.id, s.default ?? (s.type === 'checkbox' ? false : '')]));
  const assetBase = `${cdn}${PREFIX}assets/`;
  const liquid = engine(root, { locale, assetBase });
  const block = {
    id: blockId,
    type: 'shopify://apps/truesize-tryon/blocks/tryon/0f6b1c2e',
    settings: { ...defaults, ...settings },
    shopify_attributes: `data-shopify-editor-block="{&quot;id&quot;:&quot;${blockId}&quot;}"`,
  };
  const html = await liquid.renderFile('tryon', { product, block, request: { locale: { iso_code: locale ?? 'en' } } });
  const asset = (name) => `${assetBase}${encodeURIComponent(name)}?v=1734400000`;
  return `<!doctype html>
<html lang="${locale ?? 'en'}">
<head>
<meta charset="utf-8">
<title>${product.handle}</title>
${schema.stylesheet ? `<link rel="stylesheet" href="${asset(schema.stylesheet)}">` : ''}
${schema.javascript ? `<script src="${asset(schema.javascript)}" defer></script>` : ''}
</head>
<body>
<main>
<section class="shopify-section product">
<h1>${product.handle}</h1>
<div class="shopify-block shopify-app-block">
${html}
</div>
</section>
</main>
</body>
</html>
`;
}

/** Koa middleware for the web-test-runner config: product pages and the extension's assets under /shopify-site/. */
export function shopifySiteMiddleware(root, log = (m) => console.log(m)) {
  return async (ctx, next) => {
    if (!ctx.path.startsWith(PREFIX)) return next();
    const rest = decodeURIComponent(ctx.path.slice(PREFIX.length));
    try {
      ctx.set('Cache-Control', 'no-store');
      if (rest.startsWith('assets/')) {
        const name = rest.slice('assets/'.length);
        if (name.includes('/') || name.startsWith('.')) return void (ctx.status = 403);
        const own = join(root, 'examples/shopify/assets', name);
        const sdk = SDK_FILES.some((f) => name === f || name === `${f}.map`) ? join(root, 'dist', name) : null;
        const file = existsSync(own) ? own : sdk;
        if (!file || !existsSync(file)) {
          ctx.status = 404;
          ctx.body = `not an asset of the extension: ${name}${sdk ? ' (build first: npx rollup -c)' : ''}`;
          return;
        }
        ctx.type = TYPES[extname(file)] ?? 'application/octet-stream';
        // Shopify's CDN serves theme assets with CORS open.
        ctx.set('Access-Control-Allow-Origin', '*');
        ctx.body = createReadStream(file);
        return;
      }
      const page = PAGES[rest.replace(/\.html$/, '')];
      if (!page) {
        ctx.status = 404;
        ctx.body = `no such product page: ${rest} (${Object.keys(PAGES).join(', ')})`;
        return;
      }
      const other = ctx.hostname === '127.0.0.1' ? 'localhost' : '127.0.0.1';
      const cdn = ctx.query.cdn === 'same' ? '' : `${ctx.protocol}://${other}:${ctx.host.split(':').pop()}`;
      ctx.type = 'text/html; charset=utf-8';
      ctx.body = await renderProductPage(root, page, { cdn });
    } catch (error) {
      ctx.status = 500;
      ctx.type = 'text/plain';
      ctx.body = `shopify-site: ${error.stack ?? error}`;
      log(`shopify-site: ${error.stack ?? error}`);
    }
  };
}
