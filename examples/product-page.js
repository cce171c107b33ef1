// Product page: mounts the product in <tryon-viewer>, shows the live fit, and falls back to sample photos
// when there is no camera. Uses only the SDK's public element API and events.
import { registerItemType } from 'truesize-tryon';
import { findProduct, formatPrice, handSamplePhotos, hatCircumference, hatRange, headRange, maskFits, maskWidth, presentMedia, ringDiameter, sampleClips, samplePhotos as allSamplePhotos, sizeCode, strapRange, watchCase, wristSamplePhotos } from './products.js';

// Headbands are not built into the SDK: a third-party plugin (plugins/headband/headband.js) handles them,
// loaded only when a headband is mounted. product.html's import map points 'truesize-tryon' (and the
// plugin's 'truesize-tryon/plugin') at /dist, the same modules /dist/define.js uses.
registerItemType('headband', () => import('./plugins/headband/headband.js').then((m) => m.default));

const $ = (id) => document.getElementById(id);
// Sample media that is installed (files only a mirror provides may be absent: see presentMedia).
const product = findProduct(new URLSearchParams(location.search).get('id') ?? '');
// Rings go on a hand, watches on a wrist: their samples are hand and wrist photos (no clips).
const onHand = product?.type === 'ring' || product?.type === 'watch';
const samplePhotos = await presentMedia(product?.type === 'ring' ? handSamplePhotos : product?.type === 'watch' ? wristSamplePhotos : allSamplePhotos);
const samples = onHand ? samplePhotos : [...samplePhotos, ...(await presentMedia(sampleClips))];

const SCALE_NAMES = { iris: 'your iris (average size)', card: 'a bank card', profile: 'your saved profile', prior: 'an average face' };
const INTRINSICS_NAMES = {
  prior: 'default (uncalibrated)',
  calibrated: 'calibrated for this camera',
  explicit: 'set by the shop',
};

const mm = (v, digits = 0) => (Number.isFinite(v) ? `${v.toFixed(digits)} mm` : '–');
const pct = (v) => `${(v * 100).toFixed(1)} %`;

// What the page shows per item type: the size table's columns, the selected size's facts, the fit panel.
const KINDS = {
  glasses: {
    setup() {},
    cells: (p, s) => [sizeCode(s), `${s.frameWidth} mm`, `${s.lensHeight} mm`],
    facts: (p, s) => [
      ['Selected', `${s.label} (${sizeCode(s)})`],
      ['Lens width', `${s.lensWidth} mm`],
      ['Bridge', `${s.bridgeWidth} mm`],
      ['Temple length', `${s.templeLength} mm`],
      ['Frame width', `${s.frameWidth} mm`],
    ],
    showSize(p, s) {
      $('fit-frame').textContent = `${s.frameWidth} mm`;
    },
  },
  headband: {
    setup(p) {
      const crumb = document.querySelector('.breadcrumb a[href$="#glasses"]');
      if (crumb) Object.assign(crumb, { textContent: 'Headbands', href: './index.html#headbands' });
      $('size-table').querySelector('caption').textContent = 'Head circumferences each size fits, and the band';
      $('size-table').querySelector('thead').innerHTML = '<tr><th scope="col">Size</th><th scope="col">Head circumference</th><th scope="col">Band (width × thickness)</th></tr>';
      $('prompt').querySelector('p').textContent = 'Use your camera to see this headband on your head, life-size. Or start with one of our sample photos.';
      const label = (id, text) => ($(id).previousElementSibling.textContent = text);
      const hide = (id) => { $(id).hidden = true; $(id).previousElementSibling.hidden = true; };
      label('fit-face', 'Temple breadth');
      label('fit-frame', 'Band breadth (inside)');
      hide('fit-pd');
      hide('fit-diff');
      $('fit-note').textContent = 'Temple breadth is measured across your forehead at the temples, facing the camera. The band is elastic: it is drawn at the middle of its size\'s head circumferences, so a size that is too small sits into the forehead and one too large stands off it.';
    },
    cells: (p, s) => [headRange(s), `${p.band?.width ?? 40} × ${p.band?.thickness ?? 4} mm`],
    facts: (p, s) => [
      ['Selected', `${s.label} (${headRange(s)})`],
      ['Head circumference', `${s.headCircumference.min}-${s.headCircumference.max} mm`],
      ['Band width', `${p.band?.width ?? 40} mm`],
      ['Band thickness', `${p.band?.thickness ?? 4} mm`],
    ],
    showSize() {
      $('fit-frame').textContent = '–';
    },
  },
  // Hats (built in, docs/items/hat.md): a size is a head circumference (US/UK fitted, letter, cm); the fit
  // panel shows the head circumference the camera estimates (with its uncertainty) or the shopper's tape.
  hat: {
    setup(p) {
      const crumb = document.querySelector('.breadcrumb a[href$="#glasses"]');
      if (crumb) Object.assign(crumb, { textContent: 'Hats', href: './index.html#hats' });
      $('size-table').querySelector('caption').textContent = 'Hat sizes and the head circumferences they fit';
      $('size-table').querySelector('thead').innerHTML = '<tr><th scope="col">Size</th><th scope="col">Hat (sweatband)</th><th scope="col">Fits heads</th></tr>';
      $('prompt').querySelector('p').textContent = 'Use your camera to see this hat on your head, life-size. Or start with one of our sample photos.';
      const label = (id, text) => ($(id).previousElementSibling.textContent = text);
      const hide = (id) => { $(id).hidden = true; $(id).previousElementSibling.hidden = true; };
      label('fit-face', 'Your head (round)');
      label('fit-frame', 'Hat size');
      label('fit-diff', 'Ease');
      hide('fit-pd');
      $('fit-note').textContent = 'A camera sees your face, not the back of your head: it can only estimate your head circumference to about ±1.5 cm (one and a half sizes). A tape measure round your head, just above the ears and across the forehead, is exact.';
    },
    cells: (p, s) => [`${(hatCircumference(hatSized(p, s)) / 10).toFixed(1)} cm`, hatRange(hatSized(p, s))],
    facts: (p, s) => [
      ['Selected', `${s.label ?? s.size ?? s.id}`],
      ['Hat circumference', `${(hatCircumference(hatSized(p, s)) / 10).toFixed(1)} cm`],
      ['Fits heads', hatRange(hatSized(p, s))],
      ['Style', p.model ? '3D model' : p.hat?.shape ?? 'fedora'],
    ],
    showSize(p, s) {
      $('fit-frame').textContent = `${(hatCircumference(hatSized(p, s)) / 10).toFixed(1)} cm`;
    },
  },
  // Face masks (built in, docs/items/mask.md): a size is the mask's flat width; the fit panel compares it
  // with the width the shopper's face takes.
  mask: {
    setup(p) {
      const crumb = document.querySelector('.breadcrumb a[href$="#glasses"]');
      if (crumb) Object.assign(crumb, { textContent: 'Face masks', href: './index.html#masks' });
      $('size-table').querySelector('caption').textContent = 'Mask widths (laid flat) and the face breadths they fit';
      $('size-table').querySelector('thead').innerHTML = '<tr><th scope="col">Size</th><th scope="col">Mask width</th><th scope="col">Fits faces about</th></tr>';
      $('prompt').querySelector('p').textContent = 'Use your camera to see this mask on your face, life-size. Or start with one of our sample photos.';
      const label = (id, text) => ($(id).previousElementSibling.textContent = text);
      const hide = (id) => { $(id).hidden = true; $(id).previousElementSibling.hidden = true; };
      label('fit-face', 'Face breadth');
      label('fit-frame', 'Mask width');
      label('fit-diff', 'Your face takes');
      hide('fit-pd');
      $('fit-note').textContent = 'Face breadth is measured at the ears, facing the camera. A mask that is too small stops short on your cheeks; one too large reaches round to your ears.';
    },
    cells: (p, s) => [`${maskWidth(s)} mm`, maskFits(s)],
    facts: (p, s) => [
      ['Selected', `${s.label ?? s.id} (${maskWidth(s)} mm)`],
      ['Width (flat)', `${maskWidth(s)} mm`],
      ['Fits faces about', maskFits(s)],
    ],
    showSize(p, s) {
      $('fit-frame').textContent = `${maskWidth(s)} mm`;
    },
  },
  // Rings (built in, docs/items/ring.md): a size is an inner diameter from the product's size system; the
  // fit panel shows the finger's breadth measured at the ring position and the size it suggests.
  ring: {
    setup(p) {
      const crumb = document.querySelector('.breadcrumb a[href$="#glasses"]');
      if (crumb) Object.assign(crumb, { textContent: 'Rings', href: './index.html#rings' });
      $('size-table').querySelector('caption').textContent = `Ring sizes (${(p.sizeSystem ?? 'us').toUpperCase()}): inner diameter and circumference`;
      $('size-table').querySelector('thead').innerHTML = '<tr><th scope="col">Size</th><th scope="col">Inner diameter</th><th scope="col">Inner circumference</th></tr>';
      $('prompt').querySelector('p').textContent = 'Hold up your hand, palm or back to the camera, to see this ring on your ring finger, life-size. Or start with a sample photo.';
      const label = (id, text) => ($(id).previousElementSibling.textContent = text);
      label('fit-face', 'Finger breadth');
      label('fit-frame', 'Ring inner diameter');
      label('fit-diff', 'Suggested size');
      $('fit-pd').hidden = true;
      $('fit-pd').previousElementSibling.hidden = true;
      $('fit-note').textContent = 'Your ring finger is measured across, at the base, with the palm or the back of the hand facing the camera. An average hand size sets the scale (about ±7 %, a size and a half) unless you measure with a card.';
    },
    cells: (p, s) => [`${ringDiameter(p.sizeSystem, s.size).toFixed(2)} mm`, `${(Math.PI * ringDiameter(p.sizeSystem, s.size)).toFixed(1)} mm`],
    facts: (p, s) => [
      ['Selected', `${s.label ?? `${(p.sizeSystem ?? 'us').toUpperCase()} ${s.size}`}`],
      ['Inner diameter', `${ringDiameter(p.sizeSystem, s.size).toFixed(2)} mm`],
      ['Band', `${p.band?.width ?? 3} mm wide, ${p.band?.profile ?? 'comfort'}`],
      ['Stone', p.stone ? `${p.stone.diameter} mm` : 'none'],
    ],
    showSize(p, s) {
      $('fit-frame').textContent = `${ringDiameter(p.sizeSystem, s.size).toFixed(2)} mm`;
    },
  },
  // Watches (built in, docs/items/watch.md): a size is a strap, as the wrist circumferences it fits; the fit
  // panel shows the wrist circumference (the camera's estimate +/- one sigma, or the shopper's tape), the
  // selected strap's range, the recommended size and the case against the wrist's breadth.
  watch: {
    setup(p) {
      const crumb = document.querySelector('.breadcrumb a[href$="#glasses"]');
      if (crumb) Object.assign(crumb, { textContent: 'Watches', href: './index.html#watches' });
      $('size-table').querySelector('caption').textContent = 'Strap sizes: the wrist circumferences each strap fits';
      $('size-table').querySelector('thead').innerHTML = '<tr><th scope="col">Size</th><th scope="col">Fits wrists</th><th scope="col">Case</th></tr>';
      $('prompt').querySelector('p').textContent = 'Hold up your arm with your wrist in view, the back of your hand to the camera, to see this watch on your wrist, life-size. Or start with a sample photo.';
      const label = (id, text) => ($(id).previousElementSibling.textContent = text);
      label('fit-face', 'Wrist (round)');
      label('fit-pd', 'Case on the wrist');
      label('fit-frame', 'Strap fits wrists');
      label('fit-diff', 'Suggested size');
      $('samples-title').textContent = 'Sample wrist photos';
      $('fit-scale-note').textContent = '';
      $('fit-note').textContent = 'Your wrist is measured across, where a watch sits, from the outline of your arm (the person mask), and its circumference worked out from that width; an average hand size sets the scale (about ±7 %) unless you measure with a card. A tape measure round your wrist, just above the wrist bone, is exact: type it below.';
    },
    cells: (p, s) => [strapRange(s), `${watchCase(p, s)} mm ${p.case?.shape ?? 'round'}`],
    facts: (p, s) => [
      ['Selected', `${s.label ?? s.id} (${strapRange(s)} wrists)`],
      ['Strap fits wrists', strapRange(s)],
      ['Case', `${watchCase(p, s)} mm ${p.case?.shape ?? 'round'}, ${p.case?.thickness ?? 11} mm thick`],
      ['Strap', `${p.strap?.material === 'metal' ? 'metal bracelet' : `${p.strap?.material ?? 'leather'}`}, ${p.case?.lugWidth ?? Math.round(p.case.diameter / 2)} mm wide`],
    ],
    showSize(p, s) {
      $('fit-frame').textContent = strapRange(s);
    },
  },
  // Earrings (built in, docs/items/earrings.md): a size is the drop length and width; no fit report.
  earrings: {
    setup(p) {
      const crumb = document.querySelector('.breadcrumb a[href$="#glasses"]');
      if (crumb) Object.assign(crumb, { textContent: 'Earrings', href: './index.html#earrings' });
      $('size-table').querySelector('caption').textContent = 'Earring sizes: length below the piercing and width';
      $('size-table').querySelector('thead').innerHTML = '<tr><th scope="col">Size</th><th scope="col">Drop length</th><th scope="col">Width</th></tr>';
      $('prompt').querySelector('p').textContent = 'Use your camera to see these earrings on your ears, life-size; move your head to see them swing. Or start with a sample photo or clip.';
      const label = (id, text) => ($(id).previousElementSibling.textContent = text);
      const hide = (id) => { $(id).hidden = true; $(id).previousElementSibling.hidden = true; };
      label('fit-frame', 'Drop length');
      hide('fit-face');
      hide('fit-pd');
      hide('fit-diff');
      $('fit-note').textContent = p.earring?.style === 'stud'
        ? 'Studs sit on the ear lobe at their real diameter.'
        : 'Drawn at the real length below the piercing, swinging with a physics simulation as your head moves. An ear turned away from the camera hides its earring behind your head.';
    },
    cells: (p, s) => [`${s.dropLength} mm`, `${s.width} mm`],
    facts: (p, s) => [
      ['Selected', `${s.label ?? s.id}`],
      ['Drop length', `${s.dropLength} mm`],
      ['Width', `${s.width} mm`],
      ['Style', p.earring?.style ?? 'drop'],
    ],
    showSize(p, s) {
      $('fit-frame').textContent = `${s.dropLength} mm`;
    },
  },
};
/** A hat size with its system (the product's sizeSystem unless the size names its own). */
const hatSized = (p, s) => ({ system: p.sizeSystem, ...s });

// Errors that calibrate() / measureCardScale() reject with; shown next to their button, not in the session box.
const FLOW_ERRORS = new Set(['calibration-timeout', 'calibration-degenerate', 'scale-failed', 'invalid-argument', 'asset-load-failed', 'camera-unavailable']);
const TILTS = [['left', '◀ left'], ['up', '▲ away'], ['down', '▼ towards'], ['right', 'right ▶']];
const REASON_WORDS = {
  'no-hand': 'no hand in view',
  'low-confidence': 'hand unclear',
  'not-open': 'fingers not spread',
  'not-flat': 'hand not flat',
  'motion-blur': 'moving too fast',
  'too-similar': 'same view as before',
};
let flow = null; // 'calibrate' | 'card' while one runs

if (!product) {
  $('not-found').hidden = false;
  document.title = 'Product not found · TrueSize Optics';
} else {
  init(product);
}

function init(p) {
  $('product').hidden = false;
  document.title = `Try on ${p.name} · TrueSize Optics`;
  $('crumb').textContent = p.name;
  // The breadcrumb's category, as the shop's index names it.
  const [anchor, category] = { headband: ['headbands', 'Headbands'], hat: ['hats', 'Hats'], earrings: ['earrings', 'Earrings'], ring: ['rings', 'Rings'], watch: ['watches', 'Watches'], mask: ['masks', 'Face masks'] }[p.type] ?? ['glasses', 'Glasses'];
  Object.assign($('crumb-category'), { href: `./index.html#${anchor}`, textContent: category });
  $('product-name').textContent = p.name;
  $('product-colour').textContent = p.type === 'ring' ? `ring · ${p.colourName}` : p.type === 'watch' ? `watch · ${p.colourName}` : p.type === 'headband' ? `headband · ${p.colourName}` : p.type === 'mask' ? `face mask · ${p.colourName}` : p.type === 'earrings' ? `${p.earring?.style ?? 'drop'} earrings · ${p.colourName}` : p.type === 'hat' ? `${p.model ? '3D' : p.hat?.shape ?? 'fedora'} hat · ${p.colourName}` : `${p.frame?.shape ?? 'rectangle'} frame · ${p.colourName}`;
  const kind = KINDS[p.type] ?? KINDS.glasses;
  kind.setup(p);
  if (onHand) {
    $('card-how').textContent = 'Hold a bank-card-sized card (ID-1, 85.6 x 54 mm) flat beside the fingers of your open hand, in the plane of your palm, '
      + 'with your hand and all four corners in view. Then check the card\'s corners in the frozen picture. Any card of that size works; nothing is uploaded.';
  }
  $('product-price').textContent = formatPrice(p.price);
  $('product-description').textContent = p.description;
  if (p.credit) {
    const c = $('product-credit');
    c.hidden = false;
    c.innerHTML = '';
    const a = Object.assign(document.createElement('a'), { href: p.credit.licenceUrl, textContent: p.credit.licence });
    c.append(`${p.credit.text}, `, a, '.');
  }

  /** @type {HTMLElement & Record<string, any>} */
  const viewer = $('viewer');
  let mounted = null; // the mount() promise, once started
  let captured = false; // the still shown is a photo taken from the camera (Take a photo)
  let selected = p.defaultSize ?? p.sizes[0].id;

  // ---- sizes: the static table, then the live picker once mounted ------------------------------------
  const tbody = $('size-table').querySelector('tbody');
  for (const s of p.sizes) {
    const tr = document.createElement('tr');
    tr.dataset.size = s.id;
    tr.innerHTML = `<th scope="row"></th>${kind.cells(p, s).map((c) => `<td>${c}</td>`).join('')}`;
    tr.querySelector('th').textContent = s.label;
    tbody.append(tr);
  }
  function showSize(id) {
    selected = id;
    const s = p.sizes.find((x) => x.id === id) ?? p.sizes[0];
    for (const tr of tbody.rows) tr.setAttribute('aria-current', String(tr.dataset.size === s.id));
    $('selected-facts').innerHTML = '';
    for (const [k, v] of kind.facts(p, s)) {
      $('selected-facts').append(Object.assign(document.createElement('dt'), { textContent: k }), Object.assign(document.createElement('dd'), { textContent: v }));
    }
    kind.showSize(p, s);
  }
  showSize(selected);

  viewer.addEventListener('tryon-size-change', (e) => {
    showSize(e.detail.to);
    $('picker-note').hidden = true;
    clearFit();
  });

  // ---- fit ------------------------------------------------------------------------------------------
  // The fit comes every frame and is noisy frame to frame: show an exponential average (about 1 s).
  let avg = null;
  let watchPaint = null; // a pending paint of the watch's fit (showWatchFit)
  function smooth(f) {
    const keys = ['faceWidth', 'pupillaryDistance'];
    const m = f.measures;
    if (!avg || avg.sizeId !== f.sizeId) avg = { sizeId: f.sizeId, ...Object.fromEntries(keys.map((k) => [k, m[k]])) };
    else for (const k of keys) if (Number.isFinite(m[k])) avg[k] += 0.12 * (m[k] - avg[k]);
    return { ...f, faceWidth: avg.faceWidth, pupillaryDistance: avg.pupillaryDistance, frameWidth: m.frameWidth, frameMinusFace: m.frameWidth - avg.faceWidth };
  }
  function clearFit() {
    avg = null;
    clearTimeout(watchPaint);
    for (const id of ['fit-face', 'fit-pd', 'fit-diff', 'fit-scale']) $(id).textContent = '–';
    $('fit-hint').textContent = '';
  }
  let lastFitPaint = 0;
  viewer.addEventListener('tryon-fit', (e) => {
    if (p.type === 'headband') return showHeadbandFit(e.detail);
    if (p.type === 'mask') return showMaskFit(e.detail);
    if (p.type === 'hat') return showHatFit(e.detail);
    if (p.type === 'ring') return showRingFit(e.detail);
    if (p.type === 'watch') return showWatchFit(e.detail);
    const f = smooth(e.detail);
    const now = performance.now();
    if (now - lastFitPaint < 200) return; // a readable rate; the event comes every frame
    lastFitPaint = now;
    $('fit-face').textContent = mm(f.faceWidth);
    $('fit-pd').textContent = mm(f.pupillaryDistance, 1);
    $('fit-frame').textContent = mm(f.frameWidth);
    const d = f.frameMinusFace;
    $('fit-diff').textContent = Number.isFinite(d) ? `${d > 0 ? '+' : d < 0 ? '−' : ''}${Math.abs(d).toFixed(0)} mm` : '–';
    $('fit-scale').textContent = SCALE_NAMES[f.scaleSource] ?? String(f.scaleSource);
    // The SDK's advice: a verdict beyond the measurement's uncertainty and a sentence for the shopper
    // (docs/items/glasses.md, "Fit report"); <tryon-size-picker> marks f.recommendedSize.
    const hint = $('fit-hint');
    hint.textContent = f.advice ?? '';
    hint.className = f.fit === 'narrow' ? 'fit-hint narrow' : f.fit === 'wide' ? 'fit-hint wide' : 'fit-hint';
  });

  // The headband plugin's fit report (plugins/headband/README.md): the temples' breadth measured on the
  // face and the band's own inner breadth; no verdict (a head circumference cannot be seen by the camera).
  function showHeadbandFit(f) {
    const now = performance.now();
    if (now - lastFitPaint < 200) return;
    lastFitPaint = now;
    const m = f.measures;
    const u = f.uncertainty?.templeBreadth;
    $('fit-face').textContent = Number.isFinite(u) ? `${mm(m.templeBreadth)} ± ${Math.max(1, Math.round(u))} mm` : mm(m.templeBreadth);
    $('fit-frame').textContent = mm(m.bandBreadth);
    $('fit-scale').textContent = SCALE_NAMES[f.scaleSource] ?? String(f.scaleSource);
    $('fit-hint').textContent = 'Elastic: a size fits the head circumferences in the table. Measure round your head above the eyebrows to choose.';
    $('fit-hint').className = 'fit-hint';
  }

  // The mask's fit report (docs/items/mask.md): the face breadth at the ears, the width of mask it takes,
  // the verdict (small / good / large beyond the uncertainty) and the recommended size.
  function showMaskFit(f) {
    const now = performance.now();
    if (now - lastFitPaint < 200) return;
    lastFitPaint = now;
    const m = f.measures;
    const u = f.uncertainty?.faceWidth;
    $('fit-face').textContent = Number.isFinite(u) ? `${mm(m.faceWidth)} ± ${Math.max(1, Math.round(u))} mm` : mm(m.faceWidth);
    $('fit-frame').textContent = mm(m.maskWidth);
    $('fit-diff').textContent = `${mm(m.fittingWidth)} wide`;
    $('fit-scale').textContent = SCALE_NAMES[f.scaleSource] ?? String(f.scaleSource);
    const hint = $('fit-hint');
    hint.textContent = f.advice ?? '';
    hint.className = f.fit === 'small' ? 'fit-hint narrow' : f.fit === 'large' ? 'fit-hint wide' : 'fit-hint';
  }

  // The ring's fit report (docs/items/ring.md): the finger's breadth +/- one sigma, the size it suggests.
  function showRingFit(f) {
    const m = f.measures;
    const u = f.uncertainty?.fingerBreadth;
    $('fit-face').textContent = Number.isFinite(u) ? `${mm(m.fingerBreadth, 1)} ± ${u.toFixed(1)} mm` : mm(m.fingerBreadth, 1);
    $('fit-frame').textContent = mm(m.sizeDiameter, 2);
    const rec = p.sizes.find((s) => s.id === f.recommendedSize);
    $('fit-diff').textContent = rec ? `${(p.sizeSystem ?? 'us').toUpperCase()} ${rec.size}` : '–';
    // The hand's own scale (the advice names it; f.scaleSource is the face's).
    $('fit-scale').textContent = /card/.test(f.advice ?? '') && !/hold a card/.test(f.advice ?? '') ? 'a bank card' : /saved hand/.test(f.advice ?? '') ? 'your saved profile' : 'an average hand';
    const hint = $('fit-hint');
    hint.textContent = f.advice ?? '';
    hint.className = f.fit === 'small' ? 'fit-hint narrow' : f.fit === 'large' ? 'fit-hint wide' : 'fit-hint';
  }

  // The watch's fit report (docs/items/watch.md): the wrist circumference (camera +/- one sigma, or the
  // tape), the selected strap's range, the recommended size, the case over the wrist's breadth, the verdict.
  // A still photo sends a few reports, the camera one a frame: paint at most every 200 ms, and the last one.
  function showWatchFit(f) {
    clearTimeout(watchPaint);
    const wait = 200 - (performance.now() - lastFitPaint);
    if (wait > 0) { watchPaint = setTimeout(() => showWatchFit(f), wait); return; }
    lastFitPaint = performance.now();
    const m = f.measures;
    const u = f.uncertainty?.wristCircumference;
    const how = m.tapeMeasured ? '(tape)' : Number.isFinite(m.wristWidth) ? '(camera)' : '(average wrist: not measured)';
    $('fit-face').textContent = `${mm(m.wristCircumference)}${!m.tapeMeasured && Number.isFinite(u) ? ` ± ${Math.max(1, Math.round(u))} mm` : ''} ${how}`;
    const size = p.sizes.find((s) => s.id === f.sizeId);
    $('fit-pd').textContent = size && Number.isFinite(m.caseToBreadth) ? `${watchCase(p, size)} mm on a ${mm(m.wristBreadth)} wide wrist (${m.caseToBreadth.toFixed(2)})` : '–';
    $('fit-frame').textContent = `${m.strapMin}-${m.strapMax} mm`;
    const rec = p.sizes.find((s) => s.id === f.recommendedSize);
    $('fit-diff').textContent = rec ? `${rec.label ?? rec.id} (${strapRange(rec)})` : '–';
    // The wrist's own scale (the advice names it; f.scaleSource is the face's).
    const advice = f.advice ?? '';
    $('fit-scale').textContent = m.tapeMeasured ? 'your tape measure' : /measured with the card/.test(advice) ? 'a bank card' : /saved hand/.test(advice) ? 'your saved profile' : /average hand/.test(advice) ? 'an average hand' : 'an average wrist';
    $('st-scale').textContent = $('fit-scale').textContent;
    const hint = $('fit-hint');
    hint.textContent = advice;
    hint.className = f.fit === 'small' ? 'fit-hint narrow' : f.fit === 'large' ? 'fit-hint wide' : 'fit-hint';
  }

  // The hat's fit report (docs/items/hat.md): the head circumference (camera estimate +/- one sigma, or the
  // tape), the ease of the selected size (+ loose, - tight), how sure, and the verdict beyond the uncertainty.
  function showHatFit(f) {
    const now = performance.now();
    if (now - lastFitPaint < 200) return;
    lastFitPaint = now;
    const m = f.measures;
    const u = f.uncertainty?.headCircumference;
    $('fit-face').textContent = `${(m.headCircumference / 10).toFixed(1)} cm ${m.tapeMeasured ? '(tape)' : Number.isFinite(u) ? `± ${(u / 10).toFixed(1)} cm (camera)` : ''}`;
    $('fit-frame').textContent = `${(m.sizeCircumference / 10).toFixed(1)} cm`;
    $('fit-diff').textContent = `${Math.abs(Math.round(m.ease))} mm ${m.ease >= 0 ? 'loose' : 'tight'} · ${Math.round(m.fitProbabilityPercent)} % sure`;
    $('fit-scale').textContent = SCALE_NAMES[f.scaleSource] ?? String(f.scaleSource);
    const hint = $('fit-hint');
    hint.textContent = f.advice ?? '';
    hint.className = f.fit === 'small' ? 'fit-hint narrow' : f.fit === 'large' ? 'fit-hint wide' : 'fit-hint';
  }
  // The tape measure: <tryon-measurement> stores it on this device (viewer.setMeasurements) and the hat's
  // fit report uses it in place of the camera's estimate (the watch's: the wrist's, measure
  // wrist-circumference); it is still there on the next visit.
  if (p.type === 'hat' || p.type === 'watch') {
    const tape = document.createElement('tryon-measurement');
    tape.className = 'tape';
    tape.setAttribute('for', viewer.id);
    tape.setAttribute('measure', p.type === 'watch' ? 'wrist-circumference' : 'head-circumference');
    $('fit-hint').after(tape);
  }

  // ---- session state ---------------------------------------------------------------------------------
  viewer.addEventListener('tryon-tracking-change', (e) => {
    const t = $('st-tracking');
    const words = p.type === 'watch'
      ? { idle: 'idle', searching: 'looking for your wrist…', tracking: 'tracking your wrist', lost: 'wrist lost, hold it up to the camera' }
      : p.type === 'ring'
      ? { idle: 'idle', searching: 'looking for your hand…', tracking: 'tracking your hand', lost: 'hand lost, hold it up to the camera' }
      : { idle: 'idle', searching: 'looking for your face…', tracking: 'tracking your face', lost: 'face lost, look at the camera' };
    t.dataset.state = e.detail.state;
    t.textContent = words[e.detail.state] ?? e.detail.state;
    if (e.detail.state !== 'tracking') clearFit();
  });
  let intrinsicsSource = null;
  function showIntrinsics(source, detail) {
    intrinsicsSource = source;
    let text = INTRINSICS_NAMES[source] ?? source;
    if (detail && Number.isFinite(detail.fx)) {
      text += ` · f = ${detail.fx.toFixed(0)} px`;
      if (source === 'calibrated' && Number.isFinite(detail.relativeStd)) text += ` ± ${pct(detail.relativeStd)}`;
    }
    $('st-intrinsics').textContent = text;
    $('st-intrinsics-note').hidden = source === 'calibrated';
    updateMeasureButtons();
  }
  function showScale(source) {
    $('st-scale').textContent = SCALE_NAMES[source] ?? String(source);
    // A watch is scaled from the hand (the fit note says how, showWatchFit shows which), not from the iris.
    if (p.type === 'watch') { $('fit-scale-note').textContent = ''; $('st-scale').textContent = 'your hand (see Your fit)'; return; }
    $('fit-scale-note').textContent = source === 'card'
      ? 'Sizes are scaled from your card measurement, so they are good to about ±1 %.'
      : source === 'profile'
        ? 'Sizes are scaled from your saved iris measurement.'
        : 'Sizes are scaled from an average iris (11.7 mm), so they are good to about ±4 %. Measure with a card (below the viewer) for about ±1 %.';
  }
  viewer.addEventListener('tryon-calibration-change', (e) => {
    showIntrinsics(e.detail.intrinsicsSource, e.detail);
    showScale(e.detail.scaleSource);
  });
  viewer.addEventListener('tryon-ready', (e) => {
    showIntrinsics(e.detail.intrinsicsSource, viewer.activeIntrinsics);
    const what = e.detail.source === 'camera' ? 'camera' : captured && e.detail.source === 'image' ? 'photo from your camera' : `sample ${e.detail.source === 'video' ? 'clip' : 'photo'}`;
    $('st-source').textContent = `${what} (${e.detail.width}×${e.detail.height})`;
    $('error-box').hidden = true;
  });

  // ---- errors and the no-camera fallback ---------------------------------------------------------------
  viewer.addEventListener('tryon-error', (e) => {
    const { code, message } = e.detail;
    // A cancelled calibration or card measurement is not a failure; the flows show their own errors.
    if (code === 'aborted') return;
    if (flow && FLOW_ERRORS.has(code)) return;
    if (code === 'camera-denied' || code === 'camera-unavailable') {
      $('fallback-title').textContent = code === 'camera-denied' ? 'Camera access was blocked' : 'No camera found';
      $('fallback-text').textContent = code === 'camera-denied'
        ? 'You can allow the camera in your browser\'s site settings, or try the frame on a sample photo below.'
        : 'We could not open a camera on this device. Try the frame on a sample photo below instead.';
      $('st-source').textContent = code === 'camera-denied' ? 'camera blocked' : 'no camera';
      $('samples').classList.add('highlight');
      setCameraButtons(false);
      return;
    }
    const box = $('error-box');
    box.hidden = false;
    box.textContent = message;
  });

  // ---- starting: camera or photo -------------------------------------------------------------------
  function mountOnce() {
    mounted ??= viewer.mount(p).catch((err) => {
      mounted = null;
      throw err;
    });
    return mounted;
  }
  function setCameraButtons(cameraOn) {
    $('use-camera').hidden = cameraOn;
    $('stop-camera').hidden = !cameraOn;
  }
  async function startCamera() {
    captured = false;
    $('prompt').hidden = true;
    $('samples').classList.remove('highlight');
    markSample(null);
    viewer.setAttribute('fit', 'cover');
    $('st-source').textContent = 'starting camera…';
    setCameraButtons(true);
    if (viewer.src) viewer.src = null;
    if (!mounted) await mountOnce().catch(() => undefined); // mount() opens the camera when no src is set
    else await viewer.start();
  }
  async function startPhoto(photo) {
    captured = false;
    $('prompt').hidden = true;
    $('samples').classList.remove('highlight');
    markSample(photo.url);
    // Photos come in any shape: show the whole photo rather than cropping it to the viewer.
    viewer.setAttribute('fit', 'contain');
    viewer.src = photo.url;
    setCameraButtons(false);
    $('st-source').textContent = 'loading photo…';
    await mountOnce().catch(() => undefined);
  }

  $('start-camera').addEventListener('click', startCamera);
  $('use-camera').addEventListener('click', startCamera);
  $('retry-camera').addEventListener('click', startCamera);
  $('start-photo').addEventListener('click', () => startPhoto(samplePhotos[0]));
  $('fallback-photo').addEventListener('click', () => startPhoto(samplePhotos[0]));
  $('stop-camera').addEventListener('click', () => {
    viewer.stop();
    setCameraButtons(false);
    $('st-source').textContent = 'camera stopped';
    $('prompt').hidden = false;
  });

  // ---- photo tools: take a photo, save the picture, compare sizes ------------------------------------
  // "Take a photo" freezes the camera's frame as a still (viewer.capturePhoto(): a blob URL in src, the
  // camera stops); "Use my camera" removes src again (startCamera). "Save picture" downloads
  // viewer.snapshot(): the frame with the product, at the source's resolution, made on the device.
  // <tryon-compare> shows two sizes on the picture: only for a still photo (a live camera would need a
  // refresh() every frame), and only once the photo is tracked.
  // (The SDK runs snapshots in another size and size changes one at a time, and never shows the borrowed size.)
  let ready = false; // tryon-ready came for the source now running
  const compareSection = $('compare-section');
  const compare = $('compare');
  const comparable = p.sizes.length > 1;
  let stillTracked = false;
  function updatePhotoTools() {
    const running = viewer.getAttribute('status') === 'running';
    if (!running) ready = false;
    const source = viewer.getAttribute('source');
    const busy = flow !== null || viewer.hasAttribute('calibrating');
    const take = $('take-photo');
    take.hidden = !(ready && source === 'camera');
    take.disabled = busy || capturing;
    $('save-picture').disabled = !ready || !mounted || saving;
    if (!running || source !== 'image') {
      stillTracked = false;
      compareSection.hidden = true;
      // The compare draws again on every size change: not for a live camera or a clip, nobody sees it.
      if (compare.target) compare.target = null;
    }
  }
  viewer.addEventListener('tryon-ready', () => {
    ready = true;
    updatePhotoTools();
  });
  viewer.addEventListener('tryon-photo-tracked', () => {
    if (!comparable) return;
    stillTracked = true;
    // Attaching draws the pictures (a later tracking of the same photo redraws them by itself).
    if (!compare.target) compare.target = viewer;
  });
  // A new size tracks the photo again: draw the pictures once that is done (tryon-photo-tracked), not twice.
  // This listener runs before the compare's (added when it was attached), so detaching it here keeps it from
  // redrawing at once.
  viewer.addEventListener('tryon-size-change', () => {
    if (compare.target) compare.target = null;
  });
  // Shown once the compare has drawn this photo (not with the last photo's pictures meanwhile).
  new MutationObserver(() => {
    if (stillTracked) compareSection.hidden = false;
  }).observe(compare.shadowRoot, { childList: true, subtree: true, characterData: true });

  let capturing = false;
  $('take-photo').addEventListener('click', async () => {
    if (capturing) return;
    capturing = true;
    updatePhotoTools();
    const take = $('take-photo');
    try {
      markSample(null);
      await viewer.capturePhoto();
      captured = true;
      setCameraButtons(false);
      $('st-source').textContent = 'photo from your camera…';
      // Keyboard users: the button they pressed goes away; "Use my camera" (back to the camera) is next to it.
      if (document.activeElement === take || document.activeElement === document.body) $('use-camera').focus();
    } catch (err) {
      showError(err);
    } finally {
      capturing = false;
      updatePhotoTools();
    }
  });

  let saving = false;
  $('save-picture').addEventListener('click', async () => {
    if (saving) return;
    saving = true;
    updatePhotoTools();
    try {
      const blob = await viewer.snapshot({ type: 'image/jpeg', quality: 0.9 });
      const url = URL.createObjectURL(blob);
      const a = Object.assign(document.createElement('a'), { href: url, download: `tryon-${p.id}-${selected}.jpg` });
      a.hidden = true;
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 10000); // after the download has read it
    } catch (err) {
      showError(err);
    } finally {
      saving = false;
      updatePhotoTools();
    }
  });
  function showError(err) {
    const box = $('error-box');
    box.hidden = false;
    box.textContent = err?.message ?? String(err);
  }

  // ---- calibration and the card ruler -----------------------------------------------------------------
  // The viewer reflects its state as attributes (status, source, tracking, calibrating): follow them.
  function updateMeasureButtons() {
    const running = viewer.getAttribute('status') === 'running';
    const source = viewer.getAttribute('source');
    const busy = flow !== null || viewer.hasAttribute('calibrating');
    const calib = $('calibrate');
    const why = $('calib-why');
    const camera = running && source === 'camera';
    calib.disabled = !camera || busy;
    if (flow === 'calibrate') why.textContent = '';
    else if (running && source === 'image') why.textContent = 'A still photo cannot be calibrated: switch to your camera to calibrate it.';
    else if (!camera) why.textContent = 'Start your camera to calibrate it.';
    else why.textContent = intrinsicsSource === 'calibrated' ? 'You can calibrate again, for example in other light.' : '';
    why.hidden = why.textContent === '';
    const forget = $('forget-calibration');
    forget.hidden = intrinsicsSource !== 'calibrated';
    forget.disabled = busy;

    const card = $('measure-card');
    const cardWhy = $('card-why');
    card.disabled = !running || busy || !mounted;
    if (flow === 'card') cardWhy.textContent = '';
    else if (!running) cardWhy.textContent = 'Start the camera or pick a sample photo first.';
    else if (viewer.getAttribute('tracking') !== 'tracking') cardWhy.textContent = onHand ? 'Needs your open hand in view.' : 'Needs your face in view: look at the camera.';
    else cardWhy.textContent = '';
    cardWhy.hidden = cardWhy.textContent === '';
    updatePhotoTools(); // "Take a photo" waits for a calibration or card measurement too
  }
  new MutationObserver(updateMeasureButtons).observe(viewer, { attributes: true, attributeFilter: ['status', 'source', 'tracking', 'calibrating'] });
  updateMeasureButtons();

  const tilts = $('calib-tilts');
  for (const [dir, label] of TILTS) {
    const li = document.createElement('li');
    li.dataset.dir = dir;
    li.dataset.covered = 'false';
    li.innerHTML = '<span aria-hidden="true"></span> <span class="visually-hidden"></span>';
    li.firstElementChild.textContent = label;
    li.lastElementChild.textContent = `${dir === 'up' ? 'away' : dir === 'down' ? 'towards you' : dir}: not yet`;
    tilts.append(li);
  }
  // Keyboard and screen-reader users: move focus into the viewer's own overlay (its documented parts) once it
  // appears, so its Cancel / confirm button is one key press away.
  function focusPart(part) {
    const until = performance.now() + 15000;
    const tick = () => {
      const el = viewer.shadowRoot?.querySelector(`[part~="${part}"]`);
      if (el) {
        viewer.scrollIntoView({ block: 'nearest', behavior: 'smooth' });
        el.focus({ preventScroll: true });
      } else if (flow && performance.now() < until) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }
  let lastProgressPaint = 0;
  function showProgress(pr, force = false) {
    const now = performance.now();
    if (!force && now - lastProgressPaint < 150) return; // onProgress comes every frame
    lastProgressPaint = now;
    $('calib-views').textContent = String(pr.acceptedViews);
    for (const li of tilts.children) {
      const n = pr.coverage?.[li.dataset.dir] ?? 0;
      li.dataset.covered = String(n > 0);
      li.dataset.next = String(pr.nextDirection === li.dataset.dir);
      const name = li.dataset.dir === 'up' ? 'away' : li.dataset.dir === 'down' ? 'towards you' : li.dataset.dir;
      li.lastElementChild.textContent = `${name}: ${n > 0 ? `${n} view${n === 1 ? '' : 's'}` : 'not yet'}`;
      li.title = `${n} view${n === 1 ? '' : 's'}`;
    }
    $('calib-f').textContent = Number.isFinite(pr.fx)
      ? `${pr.fx.toFixed(0)} px ± ${pct(pr.relativeStd)} (target 1 %)`
      : pr.acceptedViews < 12 ? `measuring after 12 views (${12 - pr.acceptedViews} to go)` : 'solving…';
    const v = pr.lastVerdict;
    $('calib-last').textContent = v?.accepted ? 'taken' : REASON_WORDS[v?.reason] ?? v?.reason ?? '–';
    $('calib-bar').value = Number.isFinite(pr.relativeStd) ? Math.min(1, 0.01 / pr.relativeStd) : Math.min(0.5, pr.acceptedViews / 24);
  }

  $('calibrate').addEventListener('click', async () => {
    if (flow) return;
    flow = 'calibrate';
    $('calib-result').textContent = 'Calibrating: hold up one open hand and follow the instructions in the viewer (Cancel is there too).';
    $('calib-result').dataset.kind = 'info';
    $('calib-progress').hidden = false;
    showProgress({ acceptedViews: 0, coverage: {}, lastVerdict: null }, true);
    updateMeasureButtons();
    focusPart('calibration-cancel');
    try {
      const r = await viewer.calibrate({ onProgress: (pr) => showProgress(pr) });
      $('calib-result').textContent = `Camera calibrated: f = ${r.fx.toFixed(0)} px ± ${pct(r.relativeStd)}. Sizes on this camera now use it.`;
      $('calib-result').dataset.kind = 'ok';
    } catch (err) {
      if (err?.code === 'aborted') {
        $('calib-result').textContent = 'Calibration cancelled. Nothing was changed.';
        $('calib-result').dataset.kind = 'info';
      } else {
        $('calib-result').textContent = err?.message ?? String(err);
        $('calib-result').dataset.kind = 'error';
      }
    } finally {
      flow = null;
      $('calib-progress').hidden = true;
      updateMeasureButtons();
      $('calibrate').focus({ preventScroll: true }); // focus was inside the viewer's overlay, which is gone
    }
  });

  $('forget-calibration').addEventListener('click', async () => {
    try {
      await viewer.clearCalibration();
      $('calib-result').textContent = 'Calibration forgotten: this camera uses the default camera model again.';
      $('calib-result').dataset.kind = 'info';
    } catch (err) {
      $('calib-result').textContent = err?.message ?? String(err);
      $('calib-result').dataset.kind = 'error';
    }
    $('calibrate').focus({ preventScroll: true });
  });

  $('measure-card').addEventListener('click', async () => {
    if (flow) return;
    flow = 'card';
    $('card-result').textContent = 'Check the card\'s corners in the viewer: drag them onto your card, then choose "Use these corners".';
    $('card-result').dataset.kind = 'info';
    updateMeasureButtons();
    focusPart('card-confirm');
    try {
      if (onHand) {
        // Rings and watches are sized from the hand: the card beside the fingers measures the hand itself.
        const r = await viewer.measureHandScale();
        $('card-result').textContent = `Measured: your hand is ${Math.round(r.factor * 100)} % of an average adult hand (± ${(r.expectedError * 100).toFixed(1)} %). ${p.type === 'ring' ? 'Ring' : 'Wrist'} sizes are now scaled from the card, and kept on this device.`;
      } else {
        const r = await viewer.measureCardScale();
        $('card-result').textContent = `Measured: iris diameter ${mm(r.irisDiameterMm, 1)}, pupillary distance ${mm(r.pupillaryDistanceMm, 1)}. Sizes are now scaled from the card.`;
      }
      $('card-result').dataset.kind = 'ok';
    } catch (err) {
      if (err?.code === 'aborted') {
        $('card-result').textContent = 'Card measurement cancelled. Nothing was changed.';
        $('card-result').dataset.kind = 'info';
      } else {
        $('card-result').textContent = err?.message ?? String(err);
        $('card-result').dataset.kind = 'error';
      }
    } finally {
      flow = null;
      updateMeasureButtons();
      $('measure-card').focus({ preventScroll: true });
    }
  });

  // ---- the sample strip ------------------------------------------------------------------------------
  const list = $('sample-list');
  for (const photo of samples) {
    const li = document.createElement('li');
    const b = document.createElement('button');
    b.type = 'button';
    b.dataset.url = photo.url;
    b.setAttribute('aria-pressed', 'false');
    b.setAttribute('aria-label', `Try on a sample ${photo.clip ? 'clip' : 'photo'}: ${photo.label} (${photo.licence})`);
    b.title = `${photo.label} · ${photo.licence}`;
    const thumb = photo.clip
      ? Object.assign(document.createElement('video'), { src: `${photo.url}#t=1`, muted: true, preload: 'metadata', playsInline: true })
      : Object.assign(document.createElement('img'), { src: photo.url, alt: '', loading: 'lazy', decoding: 'async' });
    b.append(thumb);
    b.addEventListener('click', () => startPhoto(photo));
    li.append(b);
    list.append(li);
  }
  // The shopper's own photo: read locally through an object URL, never uploaded.
  const li = document.createElement('li');
  li.innerHTML = '<label class="upload">Your own photo<input type="file" accept="image/*" class="visually-hidden"></label>';
  const input = li.querySelector('input');
  input.addEventListener('change', () => {
    const file = input.files?.[0];
    if (file) startPhoto({ url: URL.createObjectURL(file) });
  });
  list.append(li);

  function markSample(url) {
    for (const b of list.querySelectorAll('button')) b.setAttribute('aria-pressed', String(b.dataset.url === url));
  }
}
