// The elements' accessibility and languages (issue 16, "Accessible and localisable"), without tracking: the
// size picker as a keyboard radio group (against a stub viewer), German and English texts from the message
// table on the viewer's overlays and the measurement field (with Intl's comma decimals), the calibration and
// card instructions in live regions, the card corner editor by keyboard, and a visible focus ring in every
// element's styles. No MediaPipe: the viewer runs no product that tracks, the flows get hosts of their own.
import { emulateMedia, sendKeys } from '@web/test-runner-commands';
import '/dist/define.js';
import { loadMessages } from '/dist/index.js';
import { runCalibrationFlow } from '/src/elements/calibration-flow.ts';
import { runCardCalibrationFlow } from '/src/elements/card-calibration-flow.ts';
import { runCardFlow } from '/src/elements/card-flow.ts';
// The flows above come from the sources, with the sources' copy of the message table.
import { loadMessages as loadSourceMessages } from '/src/elements/messages.ts';
import { assert, assertEqual } from './helpers/assert.js';
import { until } from './helpers/pages.js';

/** What a size picker needs of a viewer: sizes, the selected one, setSize (emits tryon-size-change) and a fit report. */
class StubViewer extends EventTarget {
  constructor() {
    super();
    this.product = { id: 'frame' };
    this.current = 'm';
    this.calls = [];
    this.measurements = {};
  }
  sizesOf() {
    return [{ id: 's', label: 'S' }, { id: 'm', label: 'M', description: '52-18' }, { id: 'l', label: 'L' }];
  }
  sizeOf() { return this.current; }
  fitReportOf() { return { recommendedSize: 'l' }; }
  async setSize(id) {
    this.calls.push(id);
    const from = this.current;
    this.current = id;
    await new Promise((r) => setTimeout(r, 5));
    this.dispatchEvent(new CustomEvent('tryon-size-change', { detail: { productId: 'frame', from, to: id } }));
  }
  async setMeasurements(change) {
    for (const [k, v] of Object.entries(change)) if (v === null) delete this.measurements[k]; else this.measurements[k] = v;
    this.dispatchEvent(new CustomEvent('tryon-measurements-change', { detail: { ...this.measurements, stored: true } }));
    return { ...this.measurements };
  }
}

/** The rule list of an element's shadow styles. */
const styleText = (el) => [...el.shadowRoot.querySelectorAll('style')].map((s) => s.textContent).join('\n');

function focusRingAndMotion(el, name) {
  const css = styleText(el);
  assert(/:focus-visible\s*\{[^}]*outline:\s*2px solid/.test(css), `${name}: a :focus-visible outline rule`);
  assert(/@media \(prefers-reduced-motion: reduce\)\s*\{[^@]*transition: none !important;[^@]*animation: none !important/.test(css), `${name}: transitions and animations off under prefers-reduced-motion`);
}

describe('elements: keyboard, ARIA and languages', function () {
  this.timeout(120000);

  it('<tryon-size-picker> is a radio group: one tab stop, arrows/Home/End move and select, aria-checked follows', async () => {
    const before = document.createElement('button');
    before.textContent = 'before';
    const after = document.createElement('button');
    after.textContent = 'after';
    const picker = document.createElement('tryon-size-picker');
    const stub = new StubViewer();
    document.body.append(before, picker, after);
    picker.target = stub;
    try {
      const root = picker.shadowRoot;
      const group = root.querySelector('[part~="list"]');
      const radios = () => [...root.querySelectorAll('[role="radio"]')];
      const checked = () => radios().filter((b) => b.getAttribute('aria-checked') === 'true').map((b) => b.dataset.size);
      const stops = () => radios().filter((b) => b.tabIndex === 0).map((b) => b.dataset.size);
      const focused = () => root.activeElement?.dataset.size;
      assertEqual(group.getAttribute('role'), 'radiogroup');
      assertEqual(group.getAttribute('aria-label'), 'Sizes');
      assertEqual(radios().length, 3);
      assert([...group.children].every((li) => li.getAttribute('role') === 'none'), 'the list items are presentational');
      assertEqual(checked().join(), 'm');
      assertEqual(stops().join(), 'm', 'the selected size is the one tab stop');
      assert(radios().every((b) => b.getAttribute('aria-checked') === String(b.dataset.size === 'm')), 'aria-checked on every radio');
      assert(radios().find((b) => b.dataset.size === 'l').textContent.includes('Recommended for you'), 'the recommended size says so');

      // Tab in: the selected size takes focus, with a visible ring.
      before.focus();
      await sendKeys({ press: 'Tab' });
      assertEqual(focused(), 'm', 'Tab lands on the selected size');
      const ring = root.activeElement;
      assert(ring.matches(':focus-visible'), 'keyboard focus is :focus-visible');
      const style = getComputedStyle(ring);
      assert(style.outlineStyle === 'solid' && parseFloat(style.outlineWidth) >= 2, `a visible focus ring (${style.outlineStyle} ${style.outlineWidth})`);

      // Arrows move and select (through setSize); aria-checked and the tab stop follow.
      const press = async (key, size) => {
        await sendKeys({ press: key });
        assertEqual(focused(), size, `${key} moves focus to ${size}`);
        await until(`${key}: ${size} checked`, () => checked().join() === size, 5000);
        assertEqual(stops().join(), size, `${key}: the tab stop follows`);
        assertEqual(focused(), size, `${key}: focus stays on ${size} after the re-render`);
      };
      await press('ArrowRight', 'l');
      await press('ArrowRight', 's'); // wraps
      await press('ArrowLeft', 'l'); // wraps back
      await press('Home', 's');
      await press('End', 'l');
      await press('ArrowUp', 'm');
      await press('ArrowDown', 'l');
      assertEqual(stub.calls.join(), 'l,s,l,s,l,m,l', 'each move selected through setSize');
      // Space on the selected size changes nothing.
      await sendKeys({ press: 'Space' });
      assertEqual(stub.calls.length, 7);
      // One tab stop: Tab leaves the group.
      await sendKeys({ press: 'Tab' });
      assertEqual(document.activeElement, after, 'Tab leaves the group in one step');

      focusRingAndMotion(picker, '<tryon-size-picker>');
      // A page's own transition through ::part() runs, except for a shopper who asks for reduced motion.
      const pageStyle = document.createElement('style');
      pageStyle.textContent = 'tryon-size-picker::part(option) { transition: border-color 2s, box-shadow 2s; }';
      document.head.append(pageStyle);
      try {
        const duration = () => getComputedStyle(radios()[0]).transitionDuration;
        await emulateMedia({ reducedMotion: 'no-preference' });
        assertEqual(duration(), '2s, 2s', 'the page transition applies');
        await emulateMedia({ reducedMotion: 'reduce' });
        assertEqual(duration(), '0s', 'no transition under prefers-reduced-motion: reduce');
      } finally {
        await emulateMedia({ reducedMotion: 'no-preference' });
        pageStyle.remove();
      }
    } finally {
      before.remove();
      picker.remove();
      after.remove();
    }
  });

  it('<tryon-size-picker> in German, with its own text winning over the table, and back to English', async () => {
    await loadMessages('de');
    const wrap = document.createElement('div');
    wrap.lang = 'de';
    const picker = document.createElement('tryon-size-picker');
    wrap.append(picker);
    document.body.append(wrap);
    picker.target = new StubViewer();
    try {
      const root = picker.shadowRoot;
      const label = () => root.querySelector('[part~="recommended-label"]').textContent;
      assertEqual(root.querySelector('[part~="list"]').getAttribute('aria-label'), 'Größen', 'the nearest lang (an ancestor)');
      assertEqual(label(), 'Für Sie empfohlen');
      wrap.lang = 'en';
      await until('English after the ancestor changed', () => label() === 'Recommended for you', 5000);
      picker.lang = 'de';
      assertEqual(label(), 'Für Sie empfohlen', 'its own lang attribute wins');
      picker.recommendedText = 'Unsere Wahl';
      assertEqual(label(), 'Unsere Wahl', 'an explicit text wins over the table');
      picker.lang = 'en';
      assertEqual(label(), 'Unsere Wahl', 'in every language');
      picker.recommendedText = null;
      assertEqual(label(), 'Recommended for you', 'null goes back to the table');
    } finally {
      wrap.remove();
    }
  });

  /** A viewer in `parent` (each test makes its own: a viewer moved in the page starts a new WebGL context). */
  function makeViewer(parent = document.body, lang = null) {
    const viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    if (lang) viewer.lang = lang;
    viewer.style.width = '320px';
    viewer.style.height = '240px';
    parent.append(viewer);
    return viewer;
  }

  it('<tryon-viewer lang="de"> shows its overlays in German, and English again when lang changes', async () => {
    const original = navigator.mediaDevices.getUserMedia;
    navigator.mediaDevices.getUserMedia = () => Promise.reject(new DOMException('Permission denied', 'NotAllowedError'));
    const viewer = makeViewer(document.body, 'de');
    const wrap = document.createElement('section');
    try {
      const root = viewer.shadowRoot;
      const text = (sel, r = root) => r.querySelector(sel).textContent.trim();
      await viewer.start();
      assertEqual(viewer.status, 'camera-denied');
      await until('German texts', () => text('slot[name="hint"]') === 'Schauen Sie direkt in die Kamera', 5000);
      assertEqual(text('.photo-button'), 'Foto auswählen');
      assertEqual(text('slot[name="starting"]'), 'Die Kamera wird gestartet…');
      assert(/verweigert/.test(text('.permission-text')) && /Foto/.test(text('.permission-text')), `German permission text: ${text('.permission-text')}`);
      assert(root.querySelector('.permission-text').getAttribute('role') === 'status', 'the permission text is announced');
      // Back to English: the texts shown follow at once (a MutationObserver on lang).
      viewer.lang = 'en';
      await until('English hint', () => text('slot[name="hint"]') === 'Look straight at the camera', 5000);
      assertEqual(text('.photo-button'), 'Choose a photo');
      assert(/denied/.test(text('.permission-text')), `English permission text: ${text('.permission-text')}`);
      focusRingAndMotion(viewer, '<tryon-viewer>');
      viewer.remove();
      // An ancestor's lang counts when the viewer has none (a region tag takes its language's table).
      wrap.lang = 'de-AT';
      document.body.append(wrap);
      const inner = makeViewer(wrap);
      const r = inner.shadowRoot;
      await until('German from the ancestor', () => text('.photo-button', r) === 'Foto auswählen', 5000);
      // A mount that fails says why in German, the developer's message under it in English.
      const error = await inner.mount({ type: 'glasses', id: 'broken', sizes: [] }).catch((e) => e);
      assertEqual(error.code, 'invalid-spec');
      assert(inner.hasAttribute('mount-failed'), 'mount-failed');
      assert(text('.error-text', r).startsWith('Die Anprobe konnte nicht starten. Die Anprobedaten'), `German error: ${text('.error-text', r)}`);
      assertEqual(r.querySelector('.error-text').getAttribute('role'), 'alert');
      assertEqual(r.querySelector('.error-detail').getAttribute('lang'), 'en');
      assertEqual(text('.error-detail', r), error.message, 'the developer message, in English');
      wrap.lang = 'en';
      await until('English error', () => text('.error-text', r).startsWith('The try-on could not start.'), 5000);
    } finally {
      navigator.mediaDevices.getUserMedia = original;
      viewer.remove();
      wrap.remove();
    }
  });

  it('<tryon-measurement lang="de">: German labels and comma decimals, explicit texts win, English again', async () => {
    await loadMessages('de');
    const stub = new StubViewer();
    stub.measurements = { headCircumference: 575 };
    const tape = document.createElement('tryon-measurement');
    tape.lang = 'de';
    document.body.append(tape);
    tape.target = stub;
    try {
      const root = tape.shadowRoot;
      const text = (part) => root.querySelector(`[part=${part}]`).textContent;
      assertEqual(text('label'), 'Ihr Kopfumfang, mit dem Maßband gemessen');
      assertEqual(text('save'), 'Speichern');
      assertEqual(text('clear'), 'Löschen');
      assertEqual(text('status'), 'Auf diesem Gerät gespeichert: 57,5 cm.');
      // Refused with the range, in German numbers.
      root.querySelector('[part=input]').value = '99';
      root.querySelector('[part=save]').click();
      assertEqual(text('status'), 'Geben Sie einen Wert von 45 cm bis 70 cm ein.');
      tape.unit = 'in';
      root.querySelector('[part=input]').value = '3';
      root.querySelector('[part=save]').click();
      assertEqual(text('status'), 'Geben Sie einen Wert von 17,7 in bis 27,6 in ein.');
      // The refusal follows a language change too.
      tape.lang = 'en';
      assertEqual(text('status'), 'Type a value from 17.7 in to 27.6 in.');
      tape.unit = 'cm';
      assertEqual(text('status'), 'Saved on this device: 57.5 cm.');
      assertEqual(text('label'), 'Your head, tape-measured');
      // Explicit texts win over the table, in any language.
      tape.saveText = 'Keep';
      tape.labelText = 'Head';
      tape.lang = 'de';
      assertEqual(text('save'), 'Keep');
      assertEqual(text('label'), 'Head');
      assertEqual(text('clear'), 'Löschen');
      tape.saveText = null;
      assertEqual(text('save'), 'Speichern');
      focusRingAndMotion(tape, '<tryon-measurement>');
    } finally {
      tape.remove();
    }
  });

  it('<tryon-compare> says why it shows nothing in the nearest language', async () => {
    await loadMessages('de');
    const compare = document.createElement('tryon-compare');
    compare.lang = 'de';
    document.body.append(compare);
    compare.target = new StubViewer(); // no frameState: nothing to compare yet
    try {
      const status = compare.shadowRoot.querySelector('[part=status]');
      await until('German status', () => status.textContent === 'Die Größen werden verglichen, sobald ein Bild angezeigt wird.', 5000);
      assertEqual(status.getAttribute('role'), 'status');
      assertEqual(compare.shadowRoot.querySelector('[part~="list"]').getAttribute('aria-label'), 'Größen im Vergleich');
      compare.lang = 'en';
      assertEqual(status.textContent, 'Sizes are compared once a picture is shown.');
      focusRingAndMotion(compare, '<tryon-compare>');
    } finally {
      compare.remove();
    }
  });

  /** A box in the page standing in for the viewer's calibration layer. */
  function layer(lang) {
    const box = document.createElement('div');
    if (lang) box.lang = lang;
    box.style.cssText = 'position:relative;width:640px;height:480px';
    const container = document.createElement('div');
    container.style.cssText = 'position:absolute;inset:0';
    box.append(container);
    document.body.append(box);
    return { box, container, layout: () => ({ width: 640, height: 480, fit: 'cover', mirror: false }) };
  }

  it('calibrate(): the instructions sit in a polite live region, Cancel and Escape work, German texts', async () => {
    await loadSourceMessages('de');
    const { box, container, layout } = layer('de');
    const abort = new AbortController();
    // prepare() never resolves: the overlay waits for the camera, which is all this test needs.
    const running = runCalibrationFlow({ container, layout, onFrame: () => () => {}, prepare: () => new Promise(() => {}) }, { signal: abort.signal, workerUrl: null }).catch((e) => e);
    try {
      const prompt = container.querySelector('[part="calibration-prompt"]');
      assert(prompt.getAttribute('role') === 'status' && prompt.getAttribute('aria-live') === 'polite', 'the prompt is a polite live region');
      assertEqual(prompt.textContent, 'Halten Sie eine offene Hand mit gespreizten Fingern 25–50 cm vor die Kamera');
      assertEqual(container.querySelector('[part="calibration-status"]').textContent, 'Kamera und Handerkennung werden gestartet…');
      assert(!container.querySelector('[part="calibration-status"]').hasAttribute('aria-live'), 'the per-frame counts are not announced');
      const cancel = container.querySelector('[part="calibration-cancel"]');
      assertEqual(cancel.textContent, 'Abbrechen');
      assertEqual(container.querySelector('[part="calibration-progress"]').getAttribute('aria-label'), 'Fortschritt der Kalibrierung');
      box.lang = 'en';
      // The viewer tells an open overlay to show its texts again (its source controller does on a lang change).
      container.dispatchEvent(new Event('tryon-relabel'));
      assertEqual(prompt.textContent, 'Hold up one open hand, fingers spread, 25-50 cm from the camera');
      assertEqual(cancel.textContent, 'Cancel');
      // Keyboard: the Cancel button is reachable; Escape in the panel cancels.
      cancel.focus();
      assertEqual(document.activeElement, cancel);
      await sendKeys({ press: 'Escape' });
      assertEqual((await running).code, 'aborted');
      assert(!container.querySelector('[part="calibration-panel"]'), 'the overlay is removed');
    } finally {
      abort.abort();
      box.remove();
    }
  });

  it('calibrate({ target: "card" }): the instructions sit in a polite live region, Escape cancels', async () => {
    const { box, container, layout } = layer('de');
    const running = runCardCalibrationFlow({ container, layout, openCVUrl: '/assets/opencv/index.js', prepare: () => new Promise(() => {}), grab: () => null, nextFrame: () => Promise.resolve() }, { target: 'card' }).catch((e) => e);
    try {
      const prompt = container.querySelector('[part="card-calibration-prompt"]');
      assert(prompt.getAttribute('role') === 'status' && prompt.getAttribute('aria-live') === 'polite', 'the prompt is a polite live region');
      assert(/^Halten Sie eine Bank- oder Ausweiskarte 20–35 cm vor die Kamera/.test(prompt.textContent), prompt.textContent);
      const cancel = container.querySelector('[part="card-calibration-cancel"]');
      assertEqual(cancel.textContent, 'Abbrechen');
      cancel.focus();
      await sendKeys({ press: 'Escape' });
      assertEqual((await running).code, 'aborted');
    } finally {
      box.remove();
    }
  });

  it('measureCardScale(): the corner editor works by keyboard, its prompt a live region naming the corner', async () => {
    const { box, container, layout } = layer('de');
    // A face whose forehead is blank: no card is found, so the editor opens (opencv.js loads, nothing else).
    const landmarks = Array.from({ length: 478 }, () => ({ x: 320, y: 260 }));
    Object.assign(landmarks, { 33: { x: 260, y: 260 }, 263: { x: 380, y: 260 }, 10: { x: 320, y: 200 } });
    for (let i = 0; i < 5; i++) {
      landmarks[468 + i] = { x: 290 + [0, 6, 0, -6, 0][i], y: 260 + [0, 0, -6, 0, 6][i] };
      landmarks[473 + i] = { x: 350 + [0, 6, 0, -6, 0][i], y: 260 + [0, 0, -6, 0, 6][i] };
    }
    const face = { landmarks, pose: { rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: { x: 0, y: 0, z: 500 } }, irisRight: { x: -30, y: 0, z: 500 }, irisLeft: { x: 30, y: 0, z: 500 }, score: 1 };
    const image = new ImageData(640, 480);
    image.data.fill(128);
    const frame = { face, intrinsics: { fx: 600, fy: 600, cx: 319.5, cy: 239.5, width: 640, height: 480 } };
    const host = { container, layout, openCVUrl: '/assets/opencv/index.js', snapshot: () => ({ image, frame }) };
    try {
      const editorOpen = () => container.querySelector('[part="card-editor"]');
      const running = runCardFlow(host, {}).catch((e) => e);
      const editor = await until('the corner editor', editorOpen, 60000);
      const prompt = container.querySelector('[part="card-prompt"]');
      assert(prompt.getAttribute('role') === 'status' && prompt.getAttribute('aria-live') === 'polite', 'the prompt is a polite live region');
      assert(/^Keine Karte gefunden/.test(prompt.textContent), `German prompt: ${prompt.textContent}`);
      assert(editor.tabIndex === 0 && document.activeElement === editor, 'the editor takes the focus');
      assert(/Pfeiltasten/.test(editor.getAttribute('aria-label')), 'the editor says how to use it by keyboard');
      assertEqual(container.querySelector('[part="card-confirm"]').textContent, 'Diese Ecken verwenden');
      await sendKeys({ press: '2' });
      assertEqual(prompt.textContent, 'Ecke 2 von 4, oben rechts');
      box.lang = 'en';
      container.dispatchEvent(new Event('tryon-relabel'));
      assertEqual(prompt.textContent, 'Corner 2 of 4, top right');
      await sendKeys({ press: 'Shift+ArrowRight' });
      await sendKeys({ press: 'ArrowDown' });
      await sendKeys({ press: 'Enter' });
      const result = await running;
      // Confirmed (not cancelled): the moved corners of a made-up card give a result or an implausible iris.
      assert(!(result instanceof Error) || result.code === 'scale-failed', `confirmed by Enter (${result?.code ?? 'a result'})`);
      if (!(result instanceof Error)) assert(result.adjusted, 'the keyboard moved a corner');
      assert(!editorOpen(), 'the editor closed');
      // Escape cancels.
      const again = runCardFlow(host, {}).catch((e) => e);
      await until('the corner editor again', editorOpen, 60000);
      await sendKeys({ press: 'Escape' });
      assertEqual((await again).code, 'aborted');
    } finally {
      box.remove();
    }
  });
});
