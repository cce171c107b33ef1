/**
 * The texts the elements show the shopper, by language: English (the default, and the fallback for an
 * unknown language or a missing key) and German, and more through `registerMessages()`. Messages are
 * keyed; `{name}` marks a parameter. Numbers and lengths go through `Intl.NumberFormat` in the language
 * of the table in use. An element's language is its `lang` attribute, else the nearest ancestor's (across
 * shadow roots), else the document's (docs/i18n.md). Messages for developers (a `TryOnError`'s message,
 * warnings, the console) stay English and are not here. Nothing here touches the DOM at import.
 */
import { TryOnError } from '../core/errors.js';

const EN = {
  // <tryon-viewer>'s overlays (viewer/template.ts, viewer/source-controller.ts, viewer/product-controller.ts)
  'viewer.hint': 'Look straight at the camera',
  'viewer.starting': 'Starting the camera…',
  'viewer.photoButton': 'Choose a photo',
  'viewer.cameraDenied': 'Camera access was denied. Allow the camera in your browser\'s site settings, or try on with a photo instead.',
  'viewer.cameraUnavailable': 'The camera is not available: it may be missing, in use by another application, or blocked on this page. You can try on with a photo instead.',
  'viewer.mountFailed': 'The try-on could not start.',
  // The error overlay's sentence per error code (the error's own message, for developers, follows it in English).
  'error.invalid-spec': 'The product\'s try-on data is not valid.',
  'error.asset-load-failed': 'A file the try-on needs could not be loaded. Check the connection and reload the page.',
  'error.webgl-unavailable': 'This browser cannot draw 3D (WebGL is unavailable or disabled). Enable hardware acceleration or use another browser.',
  'error.tracking-failed': 'Tracking stopped unexpectedly. Reload the page to try again.',
  'error.other': 'Something went wrong. Reload the page to try again.',
  'common.cancel': 'Cancel',
  // calibrate(): the hand wave (calibration-flow.ts)
  'calibration.starting': 'Starting the camera and hand tracker…',
  'calibration.refining': 'Refining the stored calibration ({views} views)',
  'calibration.showHand': 'Hold up one open hand, fingers spread, 25-50 cm from the camera',
  'calibration.spread': 'Spread your fingers and keep the hand flat',
  'calibration.slower': 'A little slower',
  'calibration.turn.left': 'Turn your open hand slowly to the left',
  'calibration.turn.right': 'Turn your open hand slowly to the right',
  'calibration.turn.up': 'Tilt your fingertips slowly away from you',
  'calibration.turn.down': 'Tilt your fingertips slowly towards you',
  'calibration.tilts': 'Tilts covered',
  'calibration.tilt.left': '◀ left',
  'calibration.tilt.up': '▲ away',
  'calibration.tilt.down': '▼ towards',
  'calibration.tilt.right': 'right ▶',
  'calibration.progress': 'Calibration progress',
  'calibration.views': '{count} views',
  'calibration.storedViews': '(+{count} stored)',
  'calibration.reason.no-hand': 'no hand in view',
  'calibration.reason.low-confidence': 'the hand was unclear',
  'calibration.reason.not-open': 'fingers not spread',
  'calibration.reason.not-flat': 'hand not flat',
  'calibration.reason.motion-blur': 'moving too fast',
  'calibration.reason.too-similar': 'same view as before',
  // calibrate({ target: 'card' }) (card-calibration-flow.ts)
  'cardCalibration.showCard': 'Hold a bank or ID card towards the camera, 20-35 cm away, the whole card in view.',
  'cardCalibration.tilt.left': 'Tilt the card: pull its left edge towards you',
  'cardCalibration.tilt.right': 'Tilt the card: pull its right edge towards you',
  'cardCalibration.tilt.top': 'Tilt the card: pull its top edge towards you',
  'cardCalibration.tilt.bottom': 'Tilt the card: pull its bottom edge towards you',
  'cardCalibration.prompt': '{tilt}, then hold it still for a moment, each time in another part of the picture.',
  'cardCalibration.reason.no-card': 'no card found',
  'cardCalibration.reason.low-confidence': 'card edges unclear',
  'cardCalibration.reason.moving': 'card moving',
  'cardCalibration.reason.too-flat': 'card not tilted enough',
  'cardCalibration.reason.too-similar': 'same tilt as before',
  // measureCardScale(): the corner editor (card-flow.ts)
  'card.check': 'Please check the corners: {reason}. Drag each corner onto the card\'s outer corner.',
  'card.found': 'Card found ({percent} % sure). Drag the corners onto the card\'s corners if needed.',
  'card.notFound': 'No card found. Drag the four corners onto your card\'s corners.',
  'card.notFoundBecause': 'No card found ({reason}). Drag the four corners onto your card\'s corners.',
  'card.reason.unsure': 'the detection is unsure',
  'card.reason.no-pose': 'the card outline found does not give a card pose',
  'card.reason.not-on-face': 'the outline found does not match a card on your forehead',
  'card.reason.faint': 'the card edges are faint',
  'card.reason.shape': 'the outline found is not quite card-shaped',
  'card.reason.inside': 'the card seems to go on beyond the outline found (perhaps a printed box on the card)',
  'card.reason.iris': 'the outline found gives an implausible iris of {iris}',
  'card.reason.not-by-hand': 'the outline found does not match a card held beside your fingers',
  'card.reason.hand-tilt': 'the card is tilted against your hand; hold it flat, in the plane of your palm',
  'card.reason.hand-size': 'the outline found gives a hand size no hand has',
  'card.confirm': 'Use these corners',
  'card.editor': 'Card corners. Keys 1 to 4 choose a corner, the arrow keys move it (with Shift in larger steps), Enter uses the corners, Escape cancels.',
  'card.corner': 'Corner {n} of 4, {position}',
  'card.position.top-left': 'top left',
  'card.position.top-right': 'top right',
  'card.position.bottom-right': 'bottom right',
  'card.position.bottom-left': 'bottom left',
  // <tryon-size-picker>
  'picker.label': 'Sizes',
  'picker.recommended': 'Recommended for you',
  // <tryon-measurement>
  'measurement.head.label': 'Your head, tape-measured',
  'measurement.head.how': 'Measure round the head just above the ears.',
  'measurement.wrist.label': 'Your wrist, tape-measured',
  'measurement.wrist.how': 'Measure round the wrist just above the wrist bone.',
  'measurement.save': 'Save',
  'measurement.clear': 'Clear',
  'measurement.saved': 'Saved on this device: {value}.',
  'measurement.range': 'Type a value from {min} to {max}.',
  'measurement.failed': 'The measurement could not be saved.',
  // <tryon-compare>
  'compare.label': 'Sizes compared',
  'compare.oneSize': 'This product has one size.',
  'compare.waiting': 'Sizes are compared once a picture is shown.',
  'compare.alt': 'Size {size} on the picture',
  'compare.failed': 'The pictures could not be made.',
} as const;

/** The key of a message (docs/i18n.md lists them). */
export type MessageKey = keyof typeof EN;
/** A language's messages: every key with its text, `{name}` marking a parameter. */
export type Messages = { readonly [K in MessageKey]: string };


const tables = new Map<string, Partial<Messages>>([['en', {}]]);
/** The shipped languages besides English, each in its own chunk, loaded when first needed. */
const shipped: Record<string, () => Promise<{ default: Partial<Messages> }>> = {
  de: () => import('./messages-de.js'),
};
const loading = new Map<string, Promise<void>>();
/** Called when a table arrives or changes (the elements' `watchLanguage` callbacks). */
const listeners = new Set<() => void>();

/** Every message key, in the English table's order. */
export const MESSAGE_KEYS = Object.keys(EN) as MessageKey[];

const normalise = (lang: string) => lang.trim().toLowerCase().replace(/_/g, '-');
const primary = (tag: string) => tag.split('-')[0]!;

/**
 * Adds a language, or changes some texts of one (English included): `registerMessages('fr', { 'picker.label':
 * 'Tailles', ... })`. Keys left out fall back to English; a later call for the same language adds to the
 * earlier ones. The elements on the page show the new texts at once. Throws `invalid-argument` for a text
 * that is not a string; an unknown key is reported on the console and ignored.
 */
export function registerMessages(lang: string, messages: Partial<Messages>): void {
  const tag = typeof lang === 'string' ? normalise(lang) : '';
  if (!tag || typeof messages !== 'object' || !messages) throw new TryOnError('invalid-argument', 'registerMessages(lang, messages) takes a language tag and an object of texts by key (docs/i18n.md).');
  const table: Record<string, string> = { ...tables.get(tag) };
  for (const [key, text] of Object.entries(messages)) {
    if (!(key in EN)) console.warn(`TrueSize Try-On: registerMessages: unknown message key "${key}" ignored (docs/i18n.md).`);
    else if (typeof text !== 'string') throw new TryOnError('invalid-argument', `registerMessages: the text of "${key}" must be a string.`);
    else table[key] = text;
  }
  tables.set(tag, table);
  for (const listener of listeners) listener();
}

/**
 * Loads a shipped language's table ('de') ahead of time, so the elements show it from their first
 * render; they load it by themselves otherwise, and show English until it arrives (a few ms). Resolves
 * at once for English, a registered language or one not shipped.
 */
export function loadMessages(lang: string): Promise<void> {
  const tag = primary(normalise(lang));
  const load = shipped[tag];
  if (!load || tables.has(tag)) return Promise.resolve();
  let pending = loading.get(tag);
  if (!pending) {
    pending = load().then((m) => {
      if (!tables.has(tag)) registerMessages(tag, m.default);
    });
    loading.set(tag, pending);
  }
  return pending;
}

/** The languages with a table (lower case): 'en', the shipped ones ('de') and the registered ones. */
export function registeredLanguages(): string[] {
  return [...new Set([...tables.keys(), ...Object.keys(shipped)])];
}

/**
 * The table that serves a language tag: the tag itself, else its primary language ('de' for 'de-CH'),
 * else null (English). A shipped table not loaded yet starts loading and serves from its arrival.
 */
function tableTag(lang: string | null | undefined): string | null {
  if (!lang) return null;
  const tag = normalise(lang);
  if (tables.has(tag)) return tag;
  if (tables.has(primary(tag))) return primary(tag);
  void loadMessages(tag).catch(() => undefined);
  return null;
}

/**
 * The language texts and numbers are given in for a requested tag: the tag when a table serves it (so
 * 'de-CH' formats numbers the Swiss way), else 'en'.
 */
export function effectiveLanguage(lang: string | null | undefined): string {
  return tableTag(lang) ? normalise(lang!) : 'en';
}

/**
 * Every message of a language as the elements show it (missing keys in English); with `{ fallback: false }`
 * only the language's own texts (to see which keys a translation lacks). A shipped table needs
 * `loadMessages()` first.
 */
export function messagesOf(lang: string): Messages;
export function messagesOf(lang: string, options: { fallback: false }): Partial<Messages>;
export function messagesOf(lang: string, { fallback = true }: { fallback?: boolean } = {}): Partial<Messages> {
  const tag = tableTag(lang);
  const own = { ...(tag ? tables.get(tag) : {}) };
  return fallback ? { ...EN, ...tables.get('en'), ...own } : own;
}

export type MessageParams = Readonly<Record<string, string | number>>;

/**
 * The text of `key` in `lang` (English for an unknown language or a key the language lacks), with its
 * `{name}` parameters filled in; a number parameter is formatted with `formatNumber`.
 */
export function formatMessage(lang: string | null | undefined, key: MessageKey, params?: MessageParams): string {
  const tag = tableTag(lang);
  // The language's text, else English as registered (a page may change English texts too), else the built-in.
  const text = (tag ? tables.get(tag)![key] : undefined) ?? tables.get('en')![key] ?? EN[key];
  const locale = tag ? normalise(lang!) : 'en';
  return params ? text.replace(/\{(\w+)\}/g, (whole, name: string) => {
    const value = params[name];
    return value === undefined ? whole : typeof value === 'number' ? formatNumber(locale, value) : value;
  }) : text;
}

const formats = new Map<string, Intl.NumberFormat>();

/** A number as `lang` writes it (`Intl.NumberFormat`; default: up to one decimal): 1.5 in en, 1,5 in de. */
export function formatNumber(lang: string | null | undefined, value: number, options: Intl.NumberFormatOptions = { maximumFractionDigits: 1 }): string {
  const locale = effectiveLanguage(lang);
  const id = locale + JSON.stringify(options);
  let format = formats.get(id);
  if (!format) {
    // A tag Intl refuses (malformed): its primary language, else English.
    for (const candidate of [locale, primary(locale), 'en']) {
      try {
        format = new Intl.NumberFormat(candidate, options);
        break;
      } catch {
        // the next one
      }
    }
    formats.set(id, format!);
  }
  return format!.format(value);
}

export type LengthUnit = 'mm' | 'cm' | 'in';

/**
 * A length with its unit as `lang` writes it (`Intl.NumberFormat`, `style: 'unit'`): "57.5 cm", "57,5 cm".
 * `digits`: the most decimals (default 1); `fixed` shows exactly that many.
 */
export function formatLength(lang: string | null | undefined, value: number, unit: LengthUnit, { digits = 1, fixed = false } = {}): string {
  return formatNumber(lang, value, {
    style: 'unit', unit: unit === 'mm' ? 'millimeter' : unit === 'cm' ? 'centimeter' : 'inch', maximumFractionDigits: digits, minimumFractionDigits: fixed ? digits : 0,
  });
}

/**
 * The language an element is shown in: its `lang` attribute, else the nearest ancestor's (leaving a
 * shadow root for its host), else the document's `<html lang>`; '' when none says.
 */
export function languageOf(element: Element | null | undefined): string {
  let node: Element | null | undefined = element;
  while (node) {
    const holder = node.closest('[lang]');
    if (holder) return holder.getAttribute('lang')!;
    node = (node.getRootNode() as ShadowRoot).host;
  }
  return element?.ownerDocument?.documentElement?.lang ?? '';
}

/** An element's texts: its language as `effectiveLanguage` gives it, and the formatters bound to it. */
export interface ElementTexts {
  readonly lang: string;
  t(key: MessageKey, params?: MessageParams): string;
  number(value: number, options?: Intl.NumberFormatOptions): string;
  length(value: number, unit: LengthUnit, options?: { digits?: number; fixed?: boolean }): string;
}

export function textsFor(element: Element | null | undefined): ElementTexts {
  const lang = effectiveLanguage(languageOf(element));
  return {
    lang,
    t: (key, params) => formatMessage(lang, key, params),
    number: (value, options) => formatNumber(lang, value, options),
    length: (value, unit, options) => formatLength(lang, value, unit, options),
  };
}

/**
 * Calls `onChange` when a `lang` attribute changes on the element or anywhere above it (its document and
 * the shadow roots it sits in), and when a table arrives or changes; returns the function that stops.
 */
export function watchLanguage(element: Element, onChange: () => void): () => void {
  const observer = new MutationObserver(onChange);
  for (let node: Element | undefined = element; node; node = (node.getRootNode() as ShadowRoot).host) {
    observer.observe(node.getRootNode(), { attributeFilter: ['lang'], subtree: true });
  }
  listeners.add(onChange);
  return () => {
    observer.disconnect();
    listeners.delete(onChange);
  };
}

/**
 * Dispatched (not bubbling, inside the viewer's shadow root) on the calibration layer when the viewer's
 * texts change, so an open calibration or card overlay shows them again.
 */
export const RELABEL_EVENT = 'tryon-relabel';
