/**
 * The card measurement behind `measureCardScale()` (card-flow.ts has its types and entry points): the
 * detection on the frozen frame and its verdict, the face scale from the corners, and the corner editor,
 * operable by pointer and keyboard, its texts from the message table (messages.ts). Loaded on first use.
 */
import { TryOnError } from '../core/errors.js';
import type { FaceState, FrameState, HandState } from '../core/frame-state.js';
import { imagePointToView, imageToView, viewPointToImage } from '../math/projection.js';
import type { Intrinsics, Vec2, Vec3 } from '../math/types.js';
import type { FaceScale } from '../calibration/card-scale.js';
import type { CardDetection, CardDetectOptions, CardDetectResult, Rect } from '../calibration/card-detect.js';
import type { HandCardScale } from '../calibration/hand-card-scale.js';
import type { CardFlowHost, CardFrameMeasurement, CardScaleOptions, CardScaleResult, HandScaleResult } from './card-flow.js';
import { formatLength, formatMessage, RELABEL_EVENT, textsFor, type ElementTexts, type MessageKey } from './messages.js';

const HANDLE = 22;

/**
 * Detects the card on one frozen frame and measures the face scale from it: what `measureCardScale()` does
 * before (or instead of) the corner editor. `face` is the tracked face (its landmarks, pose and iris
 * centres give the search region and the expected card distance and orientation).
 */
export async function measureCardOnFrame(
  image: ImageData,
  face: Pick<FaceState, 'landmarks' | 'pose' | 'irisRight' | 'irisLeft'>,
  K: Intrinsics,
  options: { openCVUrl: string; minConfidence?: number; debug?: (message: string) => void },
): Promise<CardFrameMeasurement> {
  const { reasonMessage: _, ...measurement } = await measureFrame(image, face, K, options);
  return measurement;
}

/** A reason of the SDK's own as a message of the table (a detector's reason has none: it is English only). */
interface ReasonMessage {
  key: MessageKey;
  /** The implausible iris diameter, mm (formatted as a length in the shopper's language). */
  irisMm?: number;
}

/** `detectCard`, a detector failure (other than opencv not loading) turned into a miss with its reason. */
async function detect(image: ImageData, options: CardDetectOptions): Promise<CardDetectResult> {
  const { detectCard } = await import('../calibration/card-detect.js');
  try {
    return await detectCard(image, options);
  } catch (error) {
    if (error instanceof TryOnError && error.code === 'asset-load-failed') throw error;
    return { corners: null, confidence: 0 as const, reason: String((error as Error).message ?? error) };
  }
}

/** A found card the detector is not sure of: why, as a message key (edges faint or the outline not card-shaped). */
function unsureDetection(detection: CardDetection, minConfidence = 0.8): MessageKey | null {
  if (detection.confidence >= minConfidence) return null;
  return detection.edgeSupport < 0.9 || detection.edgeResidualPx > 0.3 ? 'card.reason.faint' : 'card.reason.shape';
}

/**
 * The corners to measure with: the detected (or guessed) ones as they are when `autoConfirm` and beyond
 * doubt, else as the shopper leaves them in the editor. Resolves whether a corner was moved.
 */
function confirmCorners(
  host: CardFlowHost, image: ImageData,
  first: { status: 'measured' | 'doubtful' | 'not-found'; reason?: string; reasonMessage?: ReasonMessage; detection: CardDetectResult; corners: Vec2[] },
  options: CardScaleOptions,
): Promise<boolean> {
  // autoConfirm skips the editor only for a measurement beyond doubt; in doubt the shopper checks the corners.
  if (options.autoConfirm && first.status === 'measured') return Promise.resolve(false);
  const note = first.status === 'measured' ? undefined : { text: first.reason, message: first.reasonMessage };
  return editCorners(host, image, first.corners, first.detection.corners ? first.detection.confidence : 0, note, first.status === 'doubtful', options.signal);
}

/** `measureCardOnFrame` with the reason as a message too, for the editor to show in the viewer's language. */
async function measureFrame(
  image: ImageData,
  face: Pick<FaceState, 'landmarks' | 'pose' | 'irisRight' | 'irisLeft'>,
  K: Intrinsics,
  options: { openCVUrl: string; minConfidence?: number; debug?: (message: string) => void },
): Promise<CardFrameMeasurement & { reasonMessage?: ReasonMessage }> {
  const [{ foreheadRegion, cardPriorFromFace }, { cardPoseFromCorners, faceScaleFromCard }] = await Promise.all([
    import('../calibration/card-detect.js'),
    import('../calibration/card-scale.js'),
  ]);
  const landmarks = face.landmarks;
  const region = foreheadRegion(landmarks, image.width, image.height);
  const detection = await detect(image, { openCVUrl: options.openCVUrl, intrinsics: K, region, expected: cardPriorFromFace(face), debug: options.debug });
  if (!detection.corners) {
    return {
      status: 'not-found',
      reason: detection.reason,
      detection,
      region,
      scale: null,
      // A card-sized box on the forehead for the shopper to drag.
      corners: [
        { x: region.x + region.width * 0.2, y: region.y + region.height * 0.25 },
        { x: region.x + region.width * 0.8, y: region.y + region.height * 0.25 },
        { x: region.x + region.width * 0.8, y: region.y + region.height * 0.75 },
        { x: region.x + region.width * 0.2, y: region.y + region.height * 0.75 },
      ],
    };
  }
  const corners = detection.corners.map((p) => ({ ...p })) as [Vec2, Vec2, Vec2, Vec2];
  let scale: FaceScale | null = null;
  try {
    scale = faceScaleFromCard(cardPoseFromCorners(corners, K), K, irisOf(landmarks));
  } catch {
    scale = null;
  }
  let reason: string | undefined;
  let reasonMessage: ReasonMessage | undefined;
  const own = (key: MessageKey) => {
    reasonMessage = { key };
    return formatMessage('en', key);
  };
  const unsure = unsureDetection(detection, options.minConfidence);
  if (!scale) reason = own('card.reason.no-pose');
  else if (detection.faceConsistent === false) reason = detection.doubt ?? own('card.reason.not-on-face');
  else if (detection.cardBeyondSide !== undefined) reason = own('card.reason.inside');
  else if (unsure) reason = own(unsure);
  else if (!scale.plausible) {
    const iris = scale.irisDiameterMm;
    reason = formatMessage('en', 'card.reason.iris', { iris: formatLength('en', iris, 'mm', { fixed: true }) });
    reasonMessage = { key: 'card.reason.iris', irisMm: iris };
  }
  return { status: reason ? 'doubtful' : 'measured', reason, ...(reasonMessage ? { reasonMessage } : {}), detection, corners, region, scale };
}

const irisOf = (landmarks: readonly Vec2[]) =>
  [FACE_IRIS(468), FACE_IRIS(473)].map((ids) => ids.map((i) => landmarks[i]!)) as [Vec2[], Vec2[]];

/** `runCardFlow` on the frame taken when it was called (`shot`). */
export async function runCardFlow(host: CardFlowHost, shot: { image: ImageData; frame: FrameState } | null, options: CardScaleOptions): Promise<CardScaleResult> {
  if (!shot || !shot.frame.face) {
    throw new TryOnError('scale-failed', 'No face is tracked: look at the camera and hold the card flat against your forehead, then try again.');
  }
  const { image, frame } = shot;
  const face = frame.face!;
  const K: Intrinsics = frame.intrinsics;
  const first = await measureFrame(image, face, K, { openCVUrl: host.openCVUrl, minConfidence: options.autoConfirmConfidence ?? 0.8 });
  const corners = first.corners;
  const detected = first.detection.corners !== null;
  const adjusted = await confirmCorners(host, image, first, options);
  const { cardPoseFromCorners, faceScaleFromCard } = await import('../calibration/card-scale.js');
  const scale = !adjusted && first.scale ? first.scale : faceScaleFromCard(cardPoseFromCorners(corners, K), K, irisOf(face.landmarks));
  if (!scale.plausible) {
    throw new TryOnError(
      'scale-failed',
      `The corners give an implausible iris of ${scale.irisDiameterMm.toFixed(1)} mm (adult irises are 10.2-13.2 mm), so the card outline is probably not the card's outer edge: measure again and place the four corners on the card's outer corners.`,
    );
  }
  return { ...scale, corners, detectionConfidence: detected ? first.detection.confidence : 0, adjusted, measuredAt: new Date().toISOString() };
}

const FACE_IRIS = (centre: number) => [centre, centre + 1, centre + 2, centre + 3, centre + 4];

// ---- the hand's scale: the card held flat beside the fingers -------------------------------------------

type TrackedHand = Pick<HandState, 'landmarks' | 'scale'> & { joints: NonNullable<HandState['joints']> };

/** The tracked hand the card is measured against: the one with joints that is largest in the image. */
function handOf(frame: FrameState): TrackedHand | null {
  let best: TrackedHand | null = null, bestArea = 0;
  for (const h of frame.hands) {
    if (!h.joints) continue;
    const xs = h.landmarks.map((p) => p.x), ys = h.landmarks.map((p) => p.y);
    const area = (Math.max(...xs) - Math.min(...xs)) * (Math.max(...ys) - Math.min(...ys));
    if (area > bestArea) { bestArea = area; best = h as TrackedHand; }
  }
  return best;
}

/** Where to look for a card beside the fingers: the hand's landmark box widened by its size on every side. */
function besideHandRegion(landmarks: readonly Vec2[], width: number, height: number): Rect {
  const xs = landmarks.map((p) => p.x), ys = landmarks.map((p) => p.y);
  const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  const m = Math.max(x1 - x0, y1 - y0);
  const left = Math.max(0, Math.floor(x0 - m)), top = Math.max(0, Math.floor(y0 - m));
  return { x: left, y: top, width: Math.min(width, Math.ceil(x1 + m)) - left, height: Math.min(height, Math.ceil(y1 + m)) - top };
}

/** The palm's unit normal (wrist, index MCP, little MCP), pointing away from the camera. */
function palmNormal(joints: readonly Vec3[]): Vec3 {
  const [w, a, b] = [joints[0]!, joints[5]!, joints[17]!];
  const u = { x: a.x - w.x, y: a.y - w.y, z: a.z - w.z }, v = { x: b.x - w.x, y: b.y - w.y, z: b.z - w.z };
  let n = { x: u.y * v.z - u.z * v.y, y: u.z * v.x - u.x * v.z, z: u.x * v.y - u.y * v.x };
  const l = Math.hypot(n.x, n.y, n.z) || 1;
  n = { x: n.x / l, y: n.y / l, z: n.z / l };
  return n.z < 0 ? { x: -n.x, y: -n.y, z: -n.z } : n;
}

interface HandFrameMeasurement {
  status: 'measured' | 'doubtful' | 'not-found';
  reason?: string;
  reasonMessage?: ReasonMessage;
  detection: CardDetectResult;
  corners: [Vec2, Vec2, Vec2, Vec2];
  scale: HandCardScale | null;
}

/** Detects the card beside the tracked hand on one frozen frame and measures the hand's scale from it. */
async function measureHandFrame(image: ImageData, hand: TrackedHand, K: Intrinsics, options: { openCVUrl: string; minConfidence?: number }): Promise<HandFrameMeasurement> {
  const { MAX_CARD_PALM_ANGLE_DEG } = await import('../calibration/hand-card-scale.js');
  const region = besideHandRegion(hand.landmarks, image.width, image.height);
  const knuckles = [5, 9, 13, 17].map((i) => hand.joints[i]!.z);
  const normal = palmNormal(hand.joints);
  // The card lies at the knuckles' depth for the true hand size, which may be 0.6-1.45 of the factor in force.
  const expected = { depthMm: knuckles.reduce((a, z) => a + z, 0) / knuckles.length, normal, depthRatio: 1.6, maxTiltDeg: MAX_CARD_PALM_ANGLE_DEG };
  const detection = await detect(image, { openCVUrl: options.openCVUrl, intrinsics: K, region, expected });
  if (!detection.corners) {
    // A card-sized box beside the index finger for the shopper to drag: the knuckles' spread, beyond the hand.
    const a = hand.landmarks[5]!, b = hand.landmarks[17]!;
    const s = Math.hypot(a.x - b.x, a.y - b.y);
    const cx = Math.min(image.width - s, Math.max(s, a.x + (a.x - b.x) * 1.2)), cy = a.y;
    return {
      status: 'not-found', reason: detection.reason, detection, scale: null,
      corners: [{ x: cx - s * 0.6, y: cy - s }, { x: cx + s * 0.6, y: cy - s }, { x: cx + s * 0.6, y: cy + s }, { x: cx - s * 0.6, y: cy + s }],
    };
  }
  const corners = detection.corners.map((p) => ({ ...p })) as [Vec2, Vec2, Vec2, Vec2];
  const scale = await handScaleAt(corners, hand, K);
  let reasonMessage: ReasonMessage | undefined;
  const own = (key: MessageKey) => {
    reasonMessage = { key };
    return formatMessage('en', key);
  };
  let reason: string | undefined;
  const unsure = unsureDetection(detection, options.minConfidence);
  if (!scale) reason = own('card.reason.no-pose');
  else if (detection.faceConsistent === false) reason = own('card.reason.not-by-hand');
  else if (unsure) reason = own(unsure);
  else if (!scale.plausible) reason = own(scale.cardPalmAngleDeg > MAX_CARD_PALM_ANGLE_DEG ? 'card.reason.hand-tilt' : 'card.reason.hand-size');
  return { status: reason ? 'doubtful' : 'measured', reason, ...(reasonMessage ? { reasonMessage } : {}), detection, corners, scale };
}

/** The hand's scale from four corners, or null when the card's pose or the knuckles' rays do not solve. */
async function handScaleAt(corners: Vec2[], hand: TrackedHand, K: Intrinsics): Promise<HandCardScale | null> {
  const [{ cardPoseFromCorners }, { handScaleFromCard }] = await Promise.all([import('../calibration/card-scale.js'), import('../calibration/hand-card-scale.js')]);
  try {
    return handScaleFromCard(cardPoseFromCorners(corners, K), { joints: hand.joints, landmarks: hand.landmarks, factorInForce: hand.scale.factor, palmNormal: palmNormal(hand.joints) }, K);
  } catch {
    return null;
  }
}

/** `runHandCardFlow` on the frame taken when it was called (`shot`). */
export async function runHandCardFlow(host: CardFlowHost, shot: { image: ImageData; frame: FrameState } | null, options: CardScaleOptions): Promise<HandScaleResult> {
  const hand = shot ? handOf(shot.frame) : null;
  if (!shot || !hand) {
    throw new TryOnError('scale-failed', 'No hand is tracked: hold your open hand to the camera with the card flat beside your fingers, then try again.');
  }
  const { image, frame } = shot;
  const K: Intrinsics = frame.intrinsics;
  const first = await measureHandFrame(image, hand, K, { openCVUrl: host.openCVUrl, minConfidence: options.autoConfirmConfidence ?? 0.8 });
  const corners = first.corners;
  const detected = first.detection.corners !== null;
  const adjusted = await confirmCorners(host, image, first, options);
  const scale = !adjusted && first.scale ? first.scale : await handScaleAt(corners, hand, K);
  if (!scale) throw new TryOnError('scale-failed', 'These corners do not give a card pose: measure again and place the four corners on the card\'s outer corners.');
  if (!scale.plausible) throw new TryOnError('scale-failed', `The card cannot be used: ${scale.doubt}. Measure again.`);
  return {
    factor: scale.factor, expectedError: scale.expectedError, cardPalmAngleDeg: scale.cardPalmAngleDeg,
    corners, detectionConfidence: detected ? first.detection.confidence : 0, adjusted, measuredAt: new Date().toISOString(),
  };
}

/** Why the editor opened: the reason in English (the detector's or the SDK's own) and, for the SDK's own, its message. */
interface EditorNote {
  text: string | undefined;
  message: ReasonMessage | undefined;
}

/** A reason in the shopper's language: the SDK's own from the table; a detector's (English only) in English only. */
function reasonText(note: EditorNote | undefined, texts: ElementTexts): string | undefined {
  const m = note?.message;
  if (m) return texts.t(m.key, m.irisMm !== undefined ? { iris: texts.length(m.irisMm, 'mm', { fixed: true }) } : undefined);
  return texts.lang.split('-')[0] === 'en' ? note?.text : undefined;
}

const POSITIONS = ['top-left', 'top-right', 'bottom-right', 'bottom-left'] as const;

/**
 * Shows the frozen frame with the quad; resolves (adjusted?) on confirm, rejects on cancel. The corners
 * move with the pointer, or with the keyboard: the editor canvas takes focus, keys 1 to 4 choose a corner
 * (announced through the prompt's live region), arrow keys move it by 1 px (Shift: 10 px), Enter confirms,
 * Escape cancels.
 */
function editCorners(
  host: CardFlowHost, image: ImageData, corners: Vec2[], confidence: number, note: EditorNote | undefined, doubtful: boolean, signal?: AbortSignal,
): Promise<boolean> {
  const doc = host.container.ownerDocument;
  const layout = host.layout();
  const map = imageToView(image.width, image.height, layout);
  const canvas = doc.createElement('canvas');
  canvas.setAttribute('part', 'card-editor');
  canvas.tabIndex = 0;
  canvas.setAttribute('role', 'application');
  canvas.style.cssText = 'position:absolute;inset:0;width:100%;height:100%;touch-action:none;cursor:crosshair';
  const dpr = globalThis.devicePixelRatio || 1;
  canvas.width = Math.round(layout.width * dpr);
  canvas.height = Math.round(layout.height * dpr);
  const panel = doc.createElement('div');
  panel.setAttribute('part', 'card-panel');
  panel.style.cssText = 'position:absolute;left:0;right:0;bottom:0;padding:0.8em 1em;background:var(--tryon-overlay-background,rgba(0,0,0,.72));display:flex;gap:0.6em;align-items:center;flex-wrap:wrap';
  panel.innerHTML = `<span part="card-prompt" role="status" aria-live="polite"></span><button type="button" part="card-confirm"></button><button type="button" part="card-cancel"></button>`;
  const promptEl = panel.querySelector('span')!;
  const confirm = panel.querySelector<HTMLButtonElement>('[part="card-confirm"]')!;
  const cancel = panel.querySelector<HTMLButtonElement>('[part="card-cancel"]')!;
  host.container.replaceChildren(canvas, panel);
  /** The corner the keyboard moves (-1 until one is chosen; the prompt then names it). */
  let active = -1;
  /** A corner's place as the shopper sees it (the view may be mirrored). */
  const position = (i: number) => {
    const v = corners.map((c) => imagePointToView(map, c));
    const cx = v.reduce((a, p) => a + p.x, 0) / 4;
    const cy = v.reduce((a, p) => a + p.y, 0) / 4;
    const p = v[i]!;
    return p.y < cy ? (p.x < cx ? POSITIONS[0] : POSITIONS[1]) : (p.x < cx ? POSITIONS[3] : POSITIONS[2]);
  };
  const render = () => {
    const texts = textsFor(host.container);
    const reason = reasonText(note, texts);
    const text = active >= 0
      ? texts.t('card.corner', { n: active + 1, position: texts.t(`card.position.${position(active)}`) })
      : doubtful
      ? texts.t('card.check', { reason: reason ?? texts.t('card.reason.unsure') })
      : confidence > 0
      ? texts.t('card.found', { percent: Math.round(confidence * 100) })
      : reason
      ? texts.t('card.notFoundBecause', { reason: reason.replace(/[.\s]+$/, '') })
      : texts.t('card.notFound');
    if (promptEl.textContent !== text) promptEl.textContent = text;
    canvas.setAttribute('aria-label', texts.t('card.editor'));
    confirm.textContent = texts.t('card.confirm');
    cancel.textContent = texts.t('common.cancel');
  };
  render();
  host.container.addEventListener(RELABEL_EVENT, render);
  const frame = doc.createElement('canvas');
  frame.width = image.width;
  frame.height = image.height;
  frame.getContext('2d')!.putImageData(image, 0, 0);
  const ctx = canvas.getContext('2d')!;
  let adjusted = false;
  let dragging = -1;
  const draw = () => {
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, layout.width, layout.height);
    ctx.save();
    if (map.mirror) { ctx.translate(layout.width, 0); ctx.scale(-1, 1); }
    ctx.drawImage(frame, map.offsetX, map.offsetY, image.width * map.scaleX, image.height * map.scaleY);
    ctx.restore();
    const v = corners.map((p) => imagePointToView(map, p));
    ctx.strokeStyle = '#3ddc84';
    ctx.lineWidth = 2;
    ctx.beginPath();
    v.forEach((p, i) => (i ? ctx.lineTo(p.x, p.y) : ctx.moveTo(p.x, p.y)));
    ctx.closePath();
    ctx.stroke();
    v.forEach((p, i) => {
      ctx.beginPath();
      ctx.arc(p.x, p.y, HANDLE / 2, 0, Math.PI * 2);
      if (i === active) {
        // The corner the keyboard moves: filled.
        ctx.fillStyle = 'rgba(61, 220, 132, 0.45)';
        ctx.fill();
      }
      ctx.stroke();
    });
  };
  const local = (e: PointerEvent) => {
    const r = canvas.getBoundingClientRect();
    return { x: ((e.clientX - r.left) / r.width) * layout.width, y: ((e.clientY - r.top) / r.height) * layout.height };
  };
  canvas.addEventListener('pointerdown', (e) => {
    const p = local(e);
    const v = corners.map((c) => imagePointToView(map, c));
    let best = -1, bestD = HANDLE * 1.5;
    v.forEach((c, i) => { const d = Math.hypot(c.x - p.x, c.y - p.y); if (d < bestD) { bestD = d; best = i; } });
    dragging = best;
    if (best >= 0) canvas.setPointerCapture?.(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (dragging < 0) return;
    corners[dragging] = viewPointToImage(map, local(e));
    adjusted = true;
    draw();
  });
  const up = () => { dragging = -1; };
  canvas.addEventListener('pointerup', up);
  canvas.addEventListener('pointercancel', up);
  const STEPS: Record<string, [number, number]> = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] };
  canvas.addEventListener('keydown', (e) => {
    if (e.key >= '1' && e.key <= '4') {
      active = Number(e.key) - 1;
      render();
      draw();
    } else if (STEPS[e.key]) {
      if (active < 0) active = 0;
      const [dx, dy] = STEPS[e.key]!;
      const step = e.shiftKey ? 10 : 1;
      const v = imagePointToView(map, corners[active]!);
      corners[active] = viewPointToImage(map, { x: v.x + dx * step, y: v.y + dy * step });
      adjusted = true;
      render();
      draw();
    } else if (e.key === 'Enter') confirm.click();
    else if (e.key === 'Escape') cancel.click();
    else return;
    e.preventDefault();
  });
  panel.addEventListener('keydown', (e) => {
    if (e.key === 'Escape') cancel.click();
  });
  draw();
  canvas.focus({ preventScroll: true });
  return new Promise<boolean>((resolve, reject) => {
    const done = (error: TryOnError | null) => {
      signal?.removeEventListener('abort', onAbort);
      host.container.removeEventListener(RELABEL_EVENT, render);
      host.container.replaceChildren();
      if (error) reject(error);
      else resolve(adjusted);
    };
    const onAbort = () => done(new TryOnError('aborted', 'The card measurement was cancelled.'));
    signal?.addEventListener('abort', onAbort);
    confirm.addEventListener('click', () => done(null));
    cancel.addEventListener('click', onAbort);
  });
}
