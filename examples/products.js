// The demo shop's catalogue. Each entry is a product spec exactly as <tryon-viewer>.mount() takes it
// (src/items/glasses/spec.ts: sizes are the measurements printed on a temple, in millimetres), plus a few
// shop-only fields (price, description, colourName, credit) that the SDK ignores.

/** @type {Array<Record<string, any>>} */
const catalogue = [
  {
    type: 'glasses',
    id: 'metro-rectangle',
    name: 'Metro',
    units: 'mm',
    price: 129,
    colourName: 'Matte black',
    description:
      'An everyday rectangle frame in lightweight acetate. Straight brow line, slim rims and clear lenses ready for your prescription.',
    frame: { shape: 'rectangle', color: '#1c1c1e', lensColor: '#9fb3c2', lensOpacity: 0.12, rimWidth: 2.8, thickness: 3.6 },
    sizes: [
      { id: 's', label: 'S', lensWidth: 50, bridgeWidth: 18, templeLength: 140, frameWidth: 130, lensHeight: 38 },
      { id: 'm', label: 'M', lensWidth: 52, bridgeWidth: 18, templeLength: 145, frameWidth: 135, lensHeight: 40 },
      { id: 'l', label: 'L', lensWidth: 54, bridgeWidth: 19, templeLength: 145, frameWidth: 141, lensHeight: 41 },
    ],
    defaultSize: 'm',
  },
  {
    type: 'glasses',
    id: 'orbit-round',
    name: 'Orbit',
    units: 'mm',
    price: 139,
    colourName: 'Tortoise brown',
    description:
      'A classic round frame with a keyhole-style wide bridge. Sits a little higher on the nose and suits narrower faces.',
    frame: { shape: 'round', color: '#6b3a1f', lensColor: '#b9c6cf', lensOpacity: 0.1, rimWidth: 2.4, thickness: 3.2 },
    sizes: [
      { id: '47', label: '47', lensWidth: 47, bridgeWidth: 21, templeLength: 140, frameWidth: 128, lensHeight: 44 },
      { id: '49', label: '49', lensWidth: 49, bridgeWidth: 21, templeLength: 145, frameWidth: 132, lensHeight: 46 },
    ],
    defaultSize: '47',
  },
  {
    type: 'glasses',
    id: 'pilot-aviator',
    name: 'Pilot',
    units: 'mm',
    price: 159,
    colourName: 'Gold with green lenses',
    description:
      'A teardrop aviator with a thin metal-look rim and tinted green lenses. Two sizes: the 55 for most faces, the 58 for wider ones.',
    frame: { shape: 'aviator', color: '#b8902f', lensColor: '#2f4a35', lensOpacity: 0.72, rimWidth: 1.6, thickness: 2.4 },
    sizes: [
      { id: '55', label: '55', lensWidth: 55, bridgeWidth: 14, templeLength: 135, frameWidth: 134, lensHeight: 48 },
      { id: '58', label: '58', lensWidth: 58, bridgeWidth: 14, templeLength: 140, frameWidth: 140, lensHeight: 50 },
    ],
    defaultSize: '55',
  },
  {
    type: 'glasses',
    id: 'khronos-sunglasses',
    name: 'Horizon 3D',
    units: 'mm',
    price: 189,
    colourName: 'Black with smoke lenses',
    description:
      'Our aviator sunglasses as a detailed 3D model (glTF): real frame geometry and lenses, scaled to the size you pick.',
    frame: { shape: 'aviator', color: '#222222', lensColor: '#3a3a3a', lensOpacity: 0.8 },
    // The Khronos sample model is in metres and 15.0 cm wide; each size scales it to its own frame width.
    model: { url: '/assets/media/products/khronos_SunglassesKhronos.glb', units: 'm', referenceWidth: 0.15 },
    sizes: [
      { id: '56', label: '56', lensWidth: 56, bridgeWidth: 15, templeLength: 140, frameWidth: 138, lensHeight: 48 },
      { id: '60', label: '60', lensWidth: 60, bridgeWidth: 15, templeLength: 145, frameWidth: 146, lensHeight: 51 },
    ],
    defaultSize: '56',
    credit: {
      text: '3D model "Sunglasses Khronos" © 2024 Darmstadt Graphics Group GmbH, model by Eric Chadwick',
      licence: 'CC BY 4.0',
      licenceUrl: 'https://creativecommons.org/licenses/by/4.0/',
      source: 'https://github.com/KhronosGroup/glTF-Sample-Assets/tree/main/Models/SunglassesKhronos',
    },
  },
  // A type that is not built into the SDK: the example plugin in plugins/headband/ (a third party's code,
  // registered with registerItemType in product-page.js). Sizes are the head circumferences each fits, mm.
  {
    type: 'headband',
    id: 'stride-headband',
    name: 'Stride',
    units: 'mm',
    price: 19,
    colourName: 'Navy knit',
    description:
      'A wide ribbed sports headband in soft elastic knit. Three sizes by head circumference, worn just above the eyebrows. ' +
      'Tried on by an example third-party plugin (examples/plugins/headband), not by the SDK itself.',
    band: { width: 45, thickness: 4, color: '#22426e' },
    fit: { aboveBrows: 6 },
    sizes: [
      { id: 's', label: 'S', headCircumference: { min: 540, max: 550 } },
      { id: 'm', label: 'M', headCircumference: { min: 560, max: 570 } },
      { id: 'l', label: 'L', headCircumference: { min: 580, max: 590 } },
    ],
    defaultSize: 'm',
  },
  {
    type: 'headband',
    id: 'loop-headband',
    name: 'Loop',
    units: 'mm',
    price: 12,
    colourName: 'Coral',
    description: 'A slim elastic band for the hairline. Two sizes by head circumference.',
    band: { width: 18, thickness: 3, color: '#d9583b' },
    fit: { aboveBrows: 22, tilt: 8 },
    sizes: [
      { id: 's-m', label: 'S/M', headCircumference: { min: 530, max: 560 } },
      { id: 'm-l', label: 'M/L', headCircumference: { min: 560, max: 590 } },
    ],
    defaultSize: 's-m',
  },
  // Hats (built in: docs/items/hat.md). Sizes are head circumferences in the hat trade's systems: US fitted
  // sizes ("7 1/8" = 56.9 cm; UK runs one eighth smaller), letters (S 54-55, M 56-57, L 58-59, XL 60-61 cm),
  // centimetres, or `circumference` in mm. The hat's own measurements are mm at the reference size.
  {
    type: 'hat',
    id: 'harbour-fedora',
    name: 'Harbour',
    units: 'mm',
    price: 89,
    colourName: 'Fawn felt, black ribbon',
    description:
      'A wool-felt fedora with a pinched teardrop crown and a 6 cm snap brim. Fitted sizes in eighths: ' +
      'the fit panel estimates your head from the camera, or type your tape measure for the exact size.',
    sizeSystem: 'us',
    hat: { shape: 'fedora', color: '#8a6a48', bandColor: '#1d1a18', brimWidth: 285, crownHeight: 112, pinch: 14, crease: 22 },
    sizes: [
      { id: '6-7-8', size: '6 7/8', label: 'US 6 7/8' }, { id: '7', size: '7', label: 'US 7' }, { id: '7-1-8', size: '7 1/8', label: 'US 7 1/8' }, { id: '7-1-4', size: '7 1/4', label: 'US 7 1/4' },
      { id: '7-3-8', size: '7 3/8', label: 'US 7 3/8' }, { id: '7-1-2', size: '7 1/2', label: 'US 7 1/2' }, { id: '7-5-8', size: '7 5/8', label: 'US 7 5/8' },
    ],
    defaultSize: '7-1-8',
  },
  {
    type: 'hat',
    id: 'fjord-beanie',
    name: 'Fjord',
    units: 'mm',
    price: 29,
    colourName: 'Brick red rib knit',
    description: 'A chunky rib-knit beanie with a deep fold-up cuff. Letter sizes by head circumference.',
    hat: { shape: 'beanie', color: '#b23a2e', bandColor: '#a3342a', crownHeight: 95, cuffHeight: 50 },
    sizes: [
      { id: 'S', system: 'letter', size: 'S', label: 'S' }, { id: 'M', system: 'letter', size: 'M', label: 'M' },
      { id: 'L', system: 'letter', size: 'L', label: 'L' }, { id: 'XL', system: 'letter', size: 'XL', label: 'XL' },
    ],
    defaultSize: 'M',
  },
  {
    type: 'hat',
    id: 'jester-clown-hat',
    name: 'Jester 3D',
    units: 'mm',
    price: 24,
    colourName: 'Carnival colours, 3D model',
    description:
      'A three-horned jester hat as a 3D model (glTF). Its units are unknown, so the SDK measures the opening at its base ' +
      'and scales it to each size\'s head circumference.',
    model: { url: '/assets/media/products/mindar_hat_clown.glb', units: 'unknown' }, optional: true, // a mirror-only model: listed when installed
    sizes: [{ id: 'M', system: 'letter', size: 'M', label: 'M' }, { id: 'L', system: 'letter', size: 'L', label: 'L' }],
    defaultSize: 'M',
    credit: {
      text: 'This work is based on "Clown Hat" by PatelDev (sketchfab.com/PatelDev)',
      licence: 'CC BY 4.0',
      licenceUrl: 'https://creativecommons.org/licenses/by/4.0/',
      source: 'https://sketchfab.com/3d-models/clown-hat-0f5ef2e6205c4b438c593a979a3ccdae',
    },
  },
  // Face masks (built in: docs/items/mask.md). A size is the mask's flat width: the standard names take the
  // SDK's widths (child 145, S 160, M 175, L 190 mm), or a size gives its own `width` in mm.
  {
    type: 'mask',
    id: 'breeze-mask',
    name: 'Breeze',
    units: 'mm',
    price: 9,
    colourName: 'Sky blue pleated',
    description:
      'A three-layer pleated cotton mask with a soft nose wire, from the bridge of the nose to under the chin. ' +
      'Four sizes by width: the fit panel says which one your face takes.',
    material: { color: '#6f9fd8', pattern: 'pleated' },
    sizes: [{ id: 'child', label: 'Child' }, { id: 'S', label: 'S' }, { id: 'M', label: 'M' }, { id: 'L', label: 'L' }],
    defaultSize: 'M',
  },
  {
    type: 'mask',
    id: 'dots-mask',
    name: 'Polka',
    units: 'mm',
    price: 12,
    colourName: 'Navy polka print',
    description:
      'A printed cloth mask. The print is an image in the face mesh\'s UV layout (textures/mask-polka.svg, drawn for ' +
      'this demo), so it sits on the face the way it was drawn.',
    material: { texture: './textures/mask-polka.svg', roughness: 0.85 },
    sizes: [{ id: 'S', label: 'S' }, { id: 'M', label: 'M' }, { id: 'L', label: 'L', width: 192 }],
    defaultSize: 'M',
  },
  // Earrings (built in: docs/items/earrings.md). A size is the drop length below the piercing and the width,
  // in mm; drops and hoops swing with the SDK's physics rig (ammo.js, loaded only for them), studs need none.
  {
    type: 'earrings',
    id: 'jade-drop-earrings',
    name: 'Jade drop',
    units: 'mm',
    price: 89,
    colourName: 'Jade and pearl, 3D model',
    description:
      'Drop earrings as a detailed 3D model (glTF) that swing as you move your head. Two lengths.',
    // The model's units are unknown: it is scaled to each size's drop length.
    earring: { style: 'drop', model: { url: '/assets/media/products/mindar_earring_jade.glb', units: 'unknown' } }, optional: true, // mirror-only model
    sizes: [{ id: 'short', label: 'Short', dropLength: 28, width: 10 }, { id: 'long', label: 'Long', dropLength: 40, width: 14 }],
    defaultSize: 'short',
    credit: {
      text: '3D model "Earring Jade" by Softmind Game Factory',
      licence: 'CC BY 4.0',
      licenceUrl: 'https://creativecommons.org/licenses/by/4.0/',
      source: 'https://github.com/hiukim/mind-ar-js/tree/master/examples/face-tracking/assets/earring',
    },
  },
  {
    type: 'earrings',
    id: 'ember-drop-earrings',
    name: 'Ember',
    units: 'mm',
    price: 49,
    colourName: 'Gold with orange glass',
    description: 'A teardrop of orange glass on a short gold wire. Swings freely from the hook.',
    earring: { style: 'drop', color: '#d4af37', gemColor: '#ff6a1a', mass: 0.004 },
    sizes: [{ id: 's', label: 'S', dropLength: 30, width: 9 }, { id: 'm', label: 'M', dropLength: 38, width: 11 }, { id: 'l', label: 'L', dropLength: 48, width: 13 }],
    defaultSize: 'm',
  },
  {
    type: 'earrings',
    id: 'halo-hoops',
    name: 'Halo',
    units: 'mm',
    price: 59,
    colourName: 'Polished gold',
    description: 'Classic gold hoops in three diameters.',
    earring: { style: 'hoop', color: '#e2b94c', wire: 1.6, mass: 0.002 },
    sizes: [{ id: '20', label: '20 mm', dropLength: 20, width: 20 }, { id: '30', label: '30 mm', dropLength: 30, width: 30 }, { id: '40', label: '40 mm', dropLength: 40, width: 40 }],
    defaultSize: '30',
  },
  {
    type: 'earrings',
    id: 'dot-studs',
    name: 'Dot',
    units: 'mm',
    price: 29,
    colourName: 'Emerald green',
    description: 'Round studs that sit on the lobe. Three diameters.',
    earring: { style: 'stud', color: '#d4af37', gemColor: '#1f9e5a' },
    sizes: [{ id: '4', label: '4 mm', dropLength: 4, width: 4 }, { id: '6', label: '6 mm', dropLength: 6, width: 6 }, { id: '8', label: '8 mm', dropLength: 8, width: 8 }],
    defaultSize: '6',
  },
  // Rings (built in, docs/items/ring.md): sizes in the shop's ring size system; the ring goes on the ring
  // finger and the viewer measures the finger from the person mask.
  {
    type: 'ring',
    id: 'aurum-solitaire',
    name: 'Aurum',
    units: 'mm',
    price: 249,
    colourName: 'Yellow gold, white stone',
    description: 'A comfort-fit gold band with a 5 mm stone in four prongs. US sizes 5 to 9 in half sizes.',
    sizeSystem: 'us',
    band: { width: 2.2, thickness: 1.6, profile: 'comfort', color: '#e2b94c' },
    stone: { diameter: 5, color: '#f4f8ff', setting: 'prongs' },
    sizes: [5, 5.5, 6, 6.5, 7, 7.5, 8, 8.5, 9].map((n) => ({ id: `us-${n}`, size: n })),
    defaultSize: 'us-6',
  },
  {
    type: 'ring',
    id: 'plain-band-eu',
    name: 'Linea',
    units: 'mm',
    price: 119,
    colourName: 'Brushed silver',
    description: 'A flat 4 mm band in brushed silver, sized in EU (inner circumference in mm).',
    sizeSystem: 'eu',
    band: { width: 4, thickness: 1.8, profile: 'flat', color: '#c9ccd1', roughness: 0.45 },
    sizes: [48, 50, 52, 54, 56, 58, 60].map((n) => ({ id: `eu-${n}`, size: n })),
    defaultSize: 'eu-52',
  },
  // Watches (built in, docs/items/watch.md): a size is a strap, given as the wrist circumferences it fits
  // (mm, tightest to loosest setting); the case is product-level unless a size has its own `caseDiameter`.
  // The viewer measures the wrist from the person mask. `hand: 'any'`: the watch goes on whichever wrist is
  // in view (the SDK's default is the left; most of the sample photos show a right hand).
  {
    type: 'watch',
    id: 'field-40',
    name: 'Trail 40',
    units: 'mm',
    price: 189,
    colourName: 'Steel, black dial, brown leather',
    description:
      'A 40 mm field watch in brushed steel with a black dial and a 20 mm brown leather strap. Three strap lengths ' +
      'by wrist circumference: the fit panel measures your wrist, or type your tape measure.',
    hand: 'any',
    case: { diameter: 40, thickness: 11, lugWidth: 20, shape: 'round', color: '#b9bcc0', dialColor: '#1d1f1c', roughness: 0.35 },
    strap: { material: 'leather', color: '#6b4326', thickness: 3.5 },
    sizes: [
      { id: 's', label: 'S', strap: { min: 135, max: 165 } },
      { id: 'm', label: 'M', strap: { min: 150, max: 190 } },
      { id: 'l', label: 'L', strap: { min: 170, max: 210 } },
    ],
    defaultSize: 'm',
  },
  {
    type: 'watch',
    id: 'quadra-36',
    name: 'Quadra',
    units: 'mm',
    price: 229,
    colourName: 'Gold tone, champagne dial, bracelet',
    description:
      'A square dress watch on a gold-tone link bracelet: 36 mm for smaller wrists, or the 40 mm case on a longer bracelet.',
    hand: 'any',
    case: { diameter: 36, thickness: 8, lugWidth: 18, shape: 'square', color: '#d4af37', dialColor: '#efe3c2', roughness: 0.25 },
    strap: { material: 'metal', thickness: 3 },
    fit: { offset: 15 }, // a bracelet sits a little lower on the wrist
    sizes: [
      { id: '36', label: '36 mm', strap: { min: 140, max: 180 } },
      { id: '40', label: '40 mm', strap: { min: 160, max: 205 }, caseDiameter: 40 },
    ],
    defaultSize: '36',
  },
];

/** Accessory types the SDK supports (`available`: can be tried on today); headbands are a plugin, the rest built in. */
export const categories = [
  { id: 'glasses', name: 'Glasses', available: true, blurb: 'Optical frames and sunglasses, shown at their real width on your face.' },
  { id: 'headbands', name: 'Headbands', available: true, blurb: 'Elastic headbands sized by head circumference, drawn at the size you pick.' },
  { id: 'masks', name: 'Face masks', available: true, blurb: 'Cloth and pleated masks by width, fitted to your face as it moves.' },
  { id: 'hats', name: 'Hats', available: true, blurb: 'Fedoras and beanies sized to your head circumference, with the size advice honest about what a camera can measure.' },
  { id: 'earrings', name: 'Earrings', available: true, blurb: 'Studs and drops at their true length, with natural swing.' },
  { id: 'rings', name: 'Rings', available: true, blurb: 'Rings on your own hand, with your ring size measured.' },
  { id: 'watches', name: 'Watches', available: true, blurb: 'Watch faces at their real case diameter on your wrist, with your strap size measured.' },
];

/** Sample photos bundled with the demo (licences in the footer; see assets/media/MANIFEST). */
export const samplePhotos = [
  { file: 'face_glasses_beard_hat_pexels.jpeg', label: 'Man with beard and hat', licence: 'Pexels licence' },
  { file: 'face_frontal_earrings_facepaint_cc0.png', label: 'Woman with drop earrings', licence: 'CC0' },
  { file: 'business-person.png', label: 'Woman in business attire', licence: 'Apache-2.0' },
  { file: 'face_threequarter_backlit_cc0.png', label: 'Woman turned three-quarters, backlit', licence: 'CC0' },
  // A frame cut from a clip: no public origin, only a mirror has it (optional: left out when absent).
  { file: 'face_dim_darkbg_videoframe.jpg', label: 'Dim room, dark background', licence: 'Apache-2.0', optional: true },
].map((p) => ({ ...p, url: `/assets/media/faces/${p.file}` }));

/** Sample hand photos for rings (assets/media/hands; see assets/media/MANIFEST). */
export const handSamplePhotos = [
  { file: 'hands_dorsal_spread.jpg', label: 'Two hands, backs to the camera', licence: 'see MANIFEST' },
  { file: 'hand_palm_open_wrist_videoframe.jpg', label: 'Open hand, palm to the camera', licence: 'Apache-2.0', optional: true },
  { file: 'hand_test_image.jpg', label: 'Thumbs up (the curled finger hides the ring)', licence: 'see MANIFEST' },
].map((p) => ({ ...p, url: `/assets/media/hands/${p.file}` }));

/** Sample wrist photos for watches: bare wrists and forearms (assets/media/hands; see assets/media/MANIFEST). */
export const wristSamplePhotos = [
  // Frames cut from clips (the first and the last): no public origin, only a mirror has them (optional: left out when absent).
  { file: 'hand_raised_inner_wrist_videoframe.jpg', label: 'Raised hand, inner wrist', licence: 'Apache-2.0', optional: true },
  { file: 'hand_thumbsup_wrist_forearm.png', label: 'Thumbs up, forearm', licence: 'Apache-2.0' },
  { file: 'hands_wristband_face_glasses_videoframe.jpg', label: 'Both hands, a band on the left wrist', licence: 'Apache-2.0', optional: true },
].map((p) => ({ ...p, url: `/assets/media/hands/${p.file}` }));

/** A ring size's inner diameter in mm, from its system (the published formulas the SDK uses, docs/items/ring.md). */
export function ringDiameter(system, size) {
  if (system === 'eu') return size / Math.PI;
  if (system === 'jp') return 13 + (size - 1) / 3;
  if (system === 'uk') return (37.8 + Math.PI * 0.4064 * ('ABCDEFGHIJKLMNOPQRSTUVWXYZ'.indexOf(String(size)[0]) + (/½|1\/2|\.5/.test(String(size)) ? 0.5 : 0))) / Math.PI;
  return 11.63 + 0.8128 * Number(size);
}

/** A sample clip for photo mode (plays in a <video>; the viewer tracks every frame). */
export const sampleClips = [
  { file: 'mediapipe-samples_gesture_recognizer_test_video.mp4', label: 'Clip: face in a dim room', licence: 'Apache-2.0' },
].map((c) => ({ ...c, url: `/assets/media/video/src/${c.file}`, clip: true }));

/**
 * The items whose files are present: `npm run assets` lists what it installed in /assets/installed.json;
 * files only a mirror provides (derived frames and clips) may be missing, and the demo leaves them out.
 * Without the list, optional items are left out and the rest kept (each has a public origin).
 */
async function installedFiles() {
  try {
    const res = await fetch('/assets/installed.json', { cache: 'no-cache' });
    if (res.ok) return new Set((await res.json()).files);
  } catch {
    /* no list: keep what has a public origin */
  }
  return null;
}

export async function presentMedia(items) {
  const installed = await installedFiles();
  return items.filter((item) => (installed ? installed.has(item.url.replace(/^\/assets\//, '')) : !item.optional));
}

/** The products whose model files are present (a product marked `optional` has a mirror-only model). */
async function presentProducts(items) {
  const installed = await installedFiles();
  const modelOf = (p) => p.model?.url ?? p.earring?.model?.url ?? null;
  return items.filter((p) => !p.optional || (installed !== null && installed.has(String(modelOf(p)).replace(/^\/assets\//, ''))));
}

/** The shop's catalogue as shown: every product whose files are installed. */
export const products = await presentProducts(catalogue);

export function findProduct(id) {
  return products.find((p) => p.id === id) ?? null;
}

export function formatPrice(value) {
  return new Intl.NumberFormat('en-GB', { style: 'currency', currency: 'EUR' }).format(value);
}

/** "52-18-140", the way opticians print a size. */
export function sizeCode(s) {
  return `${s.lensWidth}-${s.bridgeWidth}-${s.templeLength}`;
}

const cm = (mm) => (mm / 10).toFixed(mm % 10 ? 1 : 0);

/** "54-55 cm": the head circumferences a headband size fits. */
export function headRange(s) {
  return `${cm(s.headCircumference.min)}-${cm(s.headCircumference.max)} cm`;
}

/** "153 mm": the face breadth a mask size fits (the SDK's M, 175 mm, fits the average 153.2 mm face). */
export function maskFits(s) {
  return `${Math.round((maskWidth(s) * 153.2) / 175)} mm`;
}

/** A mask size's flat width, mm: its own, or the standard size's (docs/items/mask.md). */
export function maskWidth(s) {
  return s.width ?? { child: 145, s: 160, m: 175, l: 190 }[(s.standard ?? s.id).toLowerCase()];
}

/** "150-190 mm": the wrist circumferences a watch strap size fits (tightest to loosest setting). */
export function strapRange(s) {
  return `${s.strap.min}-${s.strap.max} mm`;
}

/** A watch size's case diameter, mm: its own, or the product's (docs/items/watch.md). */
export function watchCase(p, s) {
  return s.caseDiameter ?? p.case.diameter;
}

/** A hat size's head range, "56.4-57.4 cm" (docs/items/hat.md: US/UK fitted sizes fit +/- 5 mm, letters two whole cm). */
export function hatRange(s) {
  const c = hatCircumference(s);
  const half = s.system === 'letter' ? 10 : 5;
  return `${((c - half) / 10).toFixed(1)}-${((c + half) / 10).toFixed(1)} cm`;
}

/** A hat size's circumference in mm, from its system (the same published conversions the SDK uses). */
export function hatCircumference(s) {
  if (s.circumference) return s.circumference;
  const system = s.system ?? 'us';
  if (system === 'letter') return { S: 545, M: 565, L: 585, XL: 605 }[String(s.size).toUpperCase()];
  if (system === 'cm') return s.size * 10;
  const [whole, frac] = String(s.size).split(' ');
  const n = Number(whole) + (frac ? Number(frac.split('/')[0]) / Number(frac.split('/')[1]) : 0);
  return Math.PI * (system === 'uk' ? n + 1 / 8 : n) * 25.4;
}
