/**
 * <tryon-viewer>: the camera (or a photo or clip) with the product drawn over it at true size.
 *
 *   <tryon-viewer asset-base="/tryon-assets/"></tryon-viewer>
 *   viewer.mount({ type: 'glasses', id: 'aviator', sizes: [...] });
 *
 * The element itself: lifecycle, public API and events, delegating to the controllers in viewer/
 * (listed in viewer/controller.ts); its attribute properties come from one table (viewer/attributes.ts).
 * See docs/viewer.md for every option, event, error code, part and custom property.
 */
import type { TryOnEventMap, TryOnFitDetail, TrackingState } from '../core/events.js';
import type { FrameState, HandScaleInfo, IntrinsicsSource, ShopperMeasurements } from '../core/frame-state.js';
import type { MountOptions, Session } from '../session/session.js';
import type { ProductBase, SizeOption } from '../items/contract.js';
import type { ObjectFit } from '../math/projection.js';
import type { Intrinsics } from '../math/types.js';
import type { Stage } from '../render/stage.js';
import type { CalibrationProfile } from '../storage/index.js';
import type { LightNormalization } from '../tracking/protocol.js';
import type { CalibrateOptions, CalibrationResult } from './calibration-flow.js';
import type { CardCalibrateOptions, CardCalibrationResult } from './card-calibration-flow.js';
import type { CardScaleOptions, CardScaleResult, HandScaleResult } from './card-flow.js';
import { OBSERVED_ATTRIBUTES, attributeOwner, defineAttributeProperties, type MirrorOption, type ViewerStatus } from './viewer/attributes.js';
import { createViewerContext, createViewerSession, type ViewerContext } from './viewer/controller.js';
import type { MeasurementsChange } from './viewer/measurements-controller.js';
import type { SnapshotOptions } from './viewer/snapshot.js';
import { TEMPLATE } from './viewer/template.js';

export type { ViewerStatus } from './viewer/attributes.js';
export type { MeasurementsChange } from './viewer/measurements-controller.js';
export type { SnapshotOptions } from './viewer/snapshot.js';

/** Base class that exists where HTMLElement does not (server-side rendering imports this module). */
const ElementBase = (globalThis.HTMLElement ?? class {}) as typeof HTMLElement;

/**
 * Shows the camera, a photo or a clip with the mounted product drawn over it at true physical size.
 *
 * @tag tryon-viewer
 * @attr src - Image or video URL to try on instead of the camera (photo mode).
 * @attr asset-base - Folder with models/, mediapipe/wasm/ and opencv/ (docs/self-hosting.md).
 * @attr mirror - auto (default: mirror the live user-facing camera), true or false.
 * @attr facing - user (default) or environment.
 * @attr fit - cover (default) or contain: how the image fills the element.
 * @attr worker-url - URL of tracking-worker.js (default: beside the SDK module).
 * @attr light-normalization - auto (default), on or off.
 * @attr hand-occlusion - on (default) or off: the shopper's hands hide the items they cover (a face item then has one hand tracked too, which costs the hand landmarker's time per frame).
 * @attr storage - Calibration storage: auto (default), indexeddb, localstorage or memory.
 * @attr lang - The language of the texts the shopper sees (en, de, or one added with registerMessages); default the nearest ancestor's lang, else English (docs/i18n.md).
 * @attr status - Reflected: idle, starting, running, camera-denied, camera-unavailable, error.
 * @attr tracking - Reflected: idle, searching, tracking, lost.
 * @attr source - Reflected: camera, image or video.
 * @attr mirrored - Reflected: present when the view is mirrored.
 * @attr calibrating - Reflected: present while calibrate(), measureCardScale() or measureHandScale() runs.
 * @attr mount-failed - Reflected: present when mount() failed and no product is shown; the error overlay says why.
 * @prop {'auto' | 'true' | 'false'} mirror - 'auto' (default: mirror the live user-facing camera only), 'true' or 'false'.
 * @fires tryon-ready - The source runs and its first frame was tracked. Detail: TryOnReadyDetail.
 * @fires tryon-size-change - A product was mounted or its size changed. Detail: {productId, from, to}.
 * @fires tryon-tracking-change - Face tracking state changed. Detail: {state, reason?}.
 * @fires tryon-fit - Fit measurements (mm), at most four times a second. Detail: TryOnFitDetail.
 * @fires tryon-calibration-change - The intrinsics or scale in force changed. Detail: TryOnCalibrationChangeDetail.
 * @fires tryon-error - A TryOnError was reported. Detail: {code, message, path?, url?}.
 * @fires tryon-photo-tracked - A still photo (src an image) has been tracked on all its frames; frameState and fitReport are final for it. Detail: TryOnPhotoTrackedDetail {src, width, height, frames, faceFound, tracking, intrinsicsSource}.
 * @fires tryon-measurements-change - The shopper's tape measurements changed (set, cleared, or read from the device). Detail: TryOnMeasurementsChangeDetail {headCircumference?, wristCircumference?, stored}.
 * @fires tryon-warning - Something to fix that did not stop the try-on, e.g. an unknown (misspelt) spec field. Detail: TryOnWarningDetail {code, message, productId?, path?, suggestion?}.
 * @slot - Extra content over the view (for example your own buttons).
 * @slot hint - Shown while no face is tracked. Default: "Look straight at the camera".
 * @slot starting - Shown while the camera starts.
 * @slot permission - Shown when the camera is denied or unavailable. Default: a photo-mode file picker.
 * @slot error - Shown on a fatal error (no WebGL).
 * @csspart layer - The layer holding video, image and canvas (the media is flipped in a mirrored view).
 * @csspart video - The camera or clip.
 * @csspart image - The photo in photo mode.
 * @csspart canvas - The WebGL canvas.
 * @csspart hint - The no-face hint bubble.
 * @csspart starting - The starting overlay.
 * @csspart permission - The camera-denied overlay.
 * @csspart photo-button - The default "Choose a photo" button.
 * @csspart error - The fatal-error overlay.
 * @csspart error-detail - The error's own (English) message under the overlay's sentence.
 * @csspart calibration - The layer the calibration and card overlays are drawn in.
 * @csspart calibration-hand - calibrate(): the tracked hand drawing.
 * @csspart calibration-panel - calibrate(): the instructions panel (its children: calibration-prompt, calibration-tilts, calibration-progress, calibration-status, calibration-cancel).
 * @csspart card-editor - measureCardScale() and measureHandScale(): the frozen frame with draggable corners.
 * @csspart card-panel - measureCardScale() and measureHandScale(): the panel (card-prompt, card-confirm, card-cancel).
 * @cssprop --tryon-aspect-ratio - Element aspect ratio (default 4 / 3).
 * @cssprop --tryon-background - Background behind the media (default #111).
 * @cssprop --tryon-foreground - Text colour of overlays (default #fff).
 * @cssprop --tryon-font - Font of overlays.
 * @cssprop --tryon-overlay-background - Overlay backdrop.
 * @cssprop --tryon-hint-background - Hint bubble background.
 * @cssprop --tryon-accent - Button background.
 * @cssprop --tryon-button-foreground - Button text colour.
 * @cssprop --tryon-radius - Corner radius of buttons.
 */
export class TryOnViewer extends ElementBase {
  static get observedAttributes(): string[] {
    return [...OBSERVED_ATTRIBUTES];
  }

  // The attribute properties, generated from the table after the class and declared here for their
  // types and docs (`mirror`, whose setter takes a boolean too, in the interface after the class).
  /** An image or video URL to try on instead of the camera (photo mode). */
  declare src: string | null;
  /** Folder with models, wasm and opencv (docs/self-hosting.md). Default: the official hosts. */
  declare assetBase: string | null;
  /** Which camera to open: 'user' (front, default) or 'environment'. */
  declare facing: 'user' | 'environment';
  /** How the image fills the element: 'cover' (default) or 'contain'. */
  declare fit: ObjectFit;
  /** 'auto' (default: brighten dim frames before tracking), 'on' or 'off'. */
  declare lightNormalization: LightNormalization;
  /** 'on' (default: the shopper's hands hide the items they cover) or 'off'. */
  declare handOcclusion: 'on' | 'off';
  /** Lifecycle: idle, starting, running, camera-denied, camera-unavailable, error (reflected). */
  declare readonly status: ViewerStatus;
  /** Face tracking: idle, searching, tracking, lost (reflected). */
  declare readonly tracking: TrackingState;

  private session: Session | null = null;
  private readonly ctx: ViewerContext;

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.innerHTML = TEMPLATE;
    this.ctx = createViewerContext(this, root, () => this.session);
  }

  /**
   * A live MediaStream to use instead of opening the camera (for example one your page opened with a chosen
   * deviceId, or a canvas stream). Takes precedence over the camera; `src` still wins over it.
   */
  get srcObject(): MediaStream | null { return this.ctx.source.srcObject; }
  set srcObject(stream: MediaStream | null) { this.ctx.source.srcObject = stream; }

  /**
   * Explicit camera intrinsics (pixels of the source image; rescaled if the source has another size of
   * the same aspect). Takes precedence over a stored calibration and the prior. `null` to clear.
   */
  get intrinsics(): Intrinsics | null { return this.ctx.calibration.intrinsics; }
  set intrinsics(k: Intrinsics | null) { this.ctx.calibration.intrinsics = k; }

  /** Where the intrinsics in force come from: 'explicit', 'calibrated' or 'prior'. */
  get intrinsicsSource(): IntrinsicsSource { return this.ctx.calibration.intrinsicsSource; }
  /** The intrinsics in force for the current source (null before the first frame). */
  get activeIntrinsics(): Intrinsics | null { return this.ctx.calibration.activeIntrinsics; }
  /** The stored calibration profile for the current camera, if any. */
  get calibration(): CalibrationProfile | null { return this.ctx.calibration.calibration; }
  /** The (first) mounted product as validated (null when none). */
  get product(): ProductBase | null { return this.ctx.products.product; }
  /** Every mounted product, in mounting order (several with `mount(spec, { add: true })`). */
  get products(): ProductBase[] { return this.ctx.products.products; }
  /** Sizes of the (first) mounted product, in display order. */
  get sizes(): SizeOption[] { return this.ctx.products.sizes(); }
  /** The (first) mounted product's selected size id. */
  get size(): string | null { return this.ctx.products.size(); }
  /** The latest fit measurements of the (first) mounted product (also sent as `tryon-fit`). */
  get fitReport(): TryOnFitDetail | null { return this.ctx.products.fitReport(); }
  /** Sizes of a mounted product by id (the first product without an id). */
  sizesOf(productId?: string): SizeOption[] { return this.ctx.products.sizes(productId); }
  /** The selected size of a mounted product by id (null when it is not mounted). */
  sizeOf(productId?: string): string | null { return this.ctx.products.size(productId); }
  /** The latest fit report of a mounted product by id. */
  fitReportOf(productId?: string): TryOnFitDetail | null { return this.ctx.products.fitReport(productId); }
  /**
   * The shopper's tape measurements in force, mm (`headCircumference`, `wristCircumference`; each absent
   * until given). Kept on this device and read back when the viewer connects; items prefer them to the
   * camera's estimates.
   */
  get measurements(): ShopperMeasurements { return { ...this.ctx.measurements.measurements }; }

  /**
   * Sets or clears (null) the shopper's tape measurements, mm, stores them on the device and emits
   * `tryon-measurements-change`; a measure left out is kept. Rejects with `invalid-argument` for a value
   * out of range (head 450-700 mm, wrist 100-260 mm). When storage fails the change still applies for this
   * page and `tryon-error` says `storage-failed`.
   */
  setMeasurements(change: MeasurementsChange): Promise<ShopperMeasurements> { return this.ctx.measurements.set(change); }

  /**
   * The shopper's hand size over an average adult hand, measured with a card (`measureHandScale()`) and
   * kept on this device, or null: every tracked hand then has the average-hand prior's scale (7 %).
   */
  get handScale(): HandScaleInfo | null {
    const h = this.ctx.measurements.handScale;
    return h ? { ...h } : null;
  }

  /** Forgets the shopper's card-measured hand size (hands go back to the average-hand prior); emits `tryon-measurements-change`. */
  clearHandScale(): Promise<void> { return this.ctx.measurements.setHandScale(null); }

  /** The last frame state the item saw (read-only; for integrations and debugging). */
  get frameState(): FrameState | null { return this.session?.lastFrame ?? null; }
  /** Advanced: the three.js scene, camera and renderer, for integrators adding their own objects (mm, camera frame). */
  get stage(): Stage | null { return this.ctx.layout.stage; }

  /**
   * Draws the stage on the next display frame. A still photo is drawn only when its scene changes (and at
   * least twice a second), not 60 times a second: a page that changes its own objects under `stage.root`
   * on a photo calls this to show the change at once. The camera and videos are drawn every frame anyway.
   */
  requestRender(): void { this.session?.requestRender(); }

  // ---- lifecycle ----------------------------------------------------------------------------------

  connectedCallback(): void {
    const { layout, source } = this.ctx;
    if (!this.session) {
      const stage = layout.createStage();
      if (!stage) return; // no WebGL: the error overlay says so
      // The session draws into the stage that the layout controller created and owns.
      this.session = createViewerSession(this.ctx, stage);
      this.ctx.products.syncOptions(this.session);
    }
    layout.hostConnected();
    this.session.start();
    source.hostConnected();
    void this.ctx.measurements.hostConnected();
  }

  disconnectedCallback(): void {
    // Leaving the page: stop the camera and free GPU memory. Reconnecting builds everything again.
    const { layout, source } = this.ctx;
    source.stopStream();
    layout.hostDisconnected();
    this.session?.dispose();
    this.session = null;
    layout.disposeStage();
    source.hostDisconnected();
    this.ctx.measurements.hostDisconnected();
  }

  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (old === value || !this.isConnected) return;
    const owner = attributeOwner(name);
    if (owner) this.ctx[owner].hostAttributeChanged();
  }

  // ---- public API ----------------------------------------------------------------------------------

  /**
   * Shows a product, in place of the mounted ones, or beside them with `{ add: true }` (glasses and
   * earrings, a ring and a watch; a product id already mounted is replaced). Resolves once its meshes are
   * built and tracking runs; rejects with a TryOnError (`invalid-spec` with the JSON path,
   * `asset-load-failed`, `aborted`) and keeps what was mounted. Starts the camera unless `src` is set.
   */
  mount(productSpec: unknown, options?: MountOptions): Promise<void> { return this.ctx.products.mount(productSpec, options); }

  /** Switches a mounted product (the first one without `productId`) to another size; emits `tryon-size-change`. */
  setSize(sizeId: string, productId?: string): Promise<void> { return this.ctx.products.setSize(sizeId, productId); }

  /** Removes one product by id, or every product (the camera keeps running). */
  unmount(productId?: string): void { this.ctx.products.unmount(productId); }

  /** Starts the camera (or the `src` media) without mounting a product. */
  start(): Promise<void> { return this.ctx.source.start(); }

  /** Stops the camera; the product stays mounted. */
  stop(): void { this.ctx.source.stop(); }

  /**
   * Measures the camera's intrinsics while the shopper waves an open hand (an overlay guides them, shown at
   * once). Resolves with the solution once fx's standard deviation is at or below 7 % (`targetRelativeStd`),
   * or with the best solve when more views stop helping (`status: 'plateau'`) or at the time limit
   * (`'time-limit'`, only if it beats the prior); starts from this camera's stored views (`refine`), stores
   * the result and its views for this camera and emits `tryon-calibration-change`. Rejects with
   * `calibration-timeout` (no solve better than the prior; says why),
   * `calibration-degenerate`, `aborted` (cancelled) or `invalid-argument` (a still photo cannot calibrate).
   */
  async calibrate(options: CardCalibrateOptions): Promise<CardCalibrationResult>;
  async calibrate(options?: CalibrateOptions): Promise<CalibrationResult>;
  async calibrate(options: CalibrateOptions | CardCalibrateOptions = {}): Promise<CalibrationResult | CardCalibrationResult> {
    return this.ctx.calibration.calibrate(options);
  }

  /**
   * Measures the shopper's face scale with an ID-1 card held flat against the forehead: detects the card
   * in the current frame, lets the shopper drag its corners where detection is unsure, and stores the
   * iris diameter and pupillary distance in millimetres (`scaleSource` becomes 'card'). Works with or
   * without a mounted product ("measure my PD" pages: `start()` then `measureCardScale()`): it starts the
   * camera or `src` if nothing runs yet, tracks the face for the measurement and waits up to 10 s for one.
   * Rejects with `scale-failed` (no face, or no usable card), `camera-unavailable`, `aborted` or
   * `asset-load-failed` (opencv, face model).
   */
  async measureCardScale(options: CardScaleOptions = {}): Promise<CardScaleResult> {
    return this.ctx.calibration.measureCardScale(options);
  }

  /**
   * Measures the shopper's hand size with an ID-1 card held flat beside the fingers of an open hand (in the
   * plane of the palm, touching the index finger's side): detects the card in the current frame beside the
   * tracked hand (the corner editor opens unless `autoConfirm` and the detection is beyond doubt), sets
   * every hand's metric scale from it (`HandState.scale.source` 'card', about 2 % instead of the prior's
   * 7 %: rings and watches are sized with it) and stores it with the shopper's measurements on this
   * device (not per camera: the measurement does not depend on the focal length), unless `store: false`.
   * Emits `tryon-measurements-change`. Starts the camera or `src` if nothing runs, tracks hands for the
   * measurement and waits up to 10 s for one. Rejects with `scale-failed` (no hand, no usable card, a card
   * tilted against the hand or giving an impossible hand size), `camera-unavailable`, `aborted` or
   * `asset-load-failed` (opencv, hand model).
   */
  async measureHandScale(options: CardScaleOptions = {}): Promise<HandScaleResult> {
    return this.ctx.calibration.measureHandScale(options);
  }

  /**
   * The composed picture, the source frame with the products drawn over it, at the source's own
   * resolution, as a PNG (default) or JPEG Blob made on the device (for sharing, or sizes side by side:
   * `{ size }` draws a product in another size without changing the view). Mirrored as the view is,
   * unless `mirror` says otherwise. Rejects with `invalid-argument` (nothing shown yet, a bad option),
   * `not-mounted`, `unknown-size` or `webgl-unavailable` (context lost).
   */
  snapshot(options?: SnapshotOptions): Promise<Blob> {
    // Loaded on the first snapshot: most pages never take one.
    return import('./viewer/snapshot.js').then((m) => m.takeSnapshot(this.ctx, options));
  }

  /**
   * Freezes the camera's current frame as a photo (photo mode on a blob URL in `src`; nothing is
   * uploaded; the camera stops), so sizes can be switched and compared on a still. Mirrored as the view
   * showed it. Remove `src` to go back to the camera. Rejects with `invalid-argument` when nothing runs or a
   * photo is shown already.
   */
  capturePhoto(): Promise<void> { return this.ctx.source.capturePhoto(); }

  /** Forgets the stored calibration of the current camera (the prior is used again). */
  async clearCalibration(): Promise<void> {
    return this.ctx.calibration.clearCalibration();
  }

  // Typed listeners: viewer.addEventListener('tryon-fit', (e) => e.detail.faceWidth).
  declare addEventListener: <K extends keyof (TryOnEventMap & HTMLElementEventMap)>(
    type: K, listener: (this: TryOnViewer, ev: (TryOnEventMap & HTMLElementEventMap)[K]) => unknown, options?: boolean | AddEventListenerOptions,
  ) => void;
}

export interface TryOnViewer {
  /** 'auto' (default: mirror the live user-facing camera only), 'true' or 'false'. */
  get mirror(): MirrorOption;
  set mirror(v: MirrorOption | boolean);
}

// src, assetBase, mirror, facing, fit, lightNormalization, status and tracking, from the one table; the
// type parameter checks each declaration above against its row.
defineAttributeProperties(TryOnViewer.prototype);
