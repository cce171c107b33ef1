/**
 * Which intrinsics and scale are in force, and the flows that measure them: `calibrate()` (hand and card
 * targets), `measureCardScale()`, `clearCalibration()`, the explicit `intrinsics`, the current camera's
 * stored profile (its hand views for a later refinement included), the profile store, the `calibrating`
 * state and `tryon-calibration-change`.
 */
import { assetUrls } from '../../core/assets.js';
import { TryOnError, toTryOnError } from '../../core/errors.js';
import type { TryOnEventDetail } from '../../core/events.js';
import type { FrameState, IntrinsicsSource, ScaleInfo } from '../../core/frame-state.js';
import type { HandView } from '../../calibration/solve-intrinsics.js';
import { isValidIntrinsics, priorIntrinsics, rescaleIntrinsics } from '../../math/camera.js';
import type { Intrinsics } from '../../math/types.js';
import { cameraKey, createProfileStore, toIntrinsics, type CalibrationProfile, type ProfileStore } from '../../storage/index.js';
import { MAX_STORED_HAND_VIEWS } from '../../storage/schema.js';
import { DEFAULT_IRIS_DIAMETER_MM, IRIS_DIAMETER_SD_MM } from '../../tracking/canonical-face.js';
import { runCalibrationFlow, type CalibrateOptions, type CalibrationResult } from '../calibration-flow.js';
import type { CardCalibrateOptions, CardCalibrationResult } from '../card-calibration-flow.js';
import { runCardFlow, runHandCardFlow, type CardFlowHost, type CardScaleOptions, type CardScaleResult, type HandScaleResult } from '../card-flow.js';
import { isVideoUrl } from '../frame-sources.js';
import { readAttribute, reflectState } from './attributes.js';
import type { ViewerContext } from './controller.js';
import type { Session } from '../../session/session.js';

/** Relative error of a card-measured face scale (docs/scale.md). */
const CARD_SCALE_ERROR = 0.01;

type AppliedCalibration = Pick<CalibrationResult, 'fx' | 'fy' | 'cx' | 'cy' | 'width' | 'height' | 'distortion' | 'rms' | 'fxStd' | 'calibratedAt' | 'status'> & { method: string };

export class CalibrationController {
  private explicitIntrinsics: Intrinsics | null = null;
  private profile: CalibrationProfile | null = null;
  private profileKey: string | null = null;
  private store: ProfileStore | null = null;
  private calibrating = false;
  private readonly frameListeners = new Set<(frame: FrameState) => void>();

  constructor(private readonly ctx: ViewerContext) {}

  hostAttributeChanged(): void {
    // storage: the next read or write opens the store on the new backend; the measurements re-read from it.
    this.store = null;
    this.ctx.measurements.hostAttributeChanged();
  }

  /** Every frame the session processed (calibrate() and measureCardScale() listen while they run). */
  frameTracked(frame: FrameState): void {
    for (const listener of this.frameListeners) listener(frame);
  }

  // ---- the intrinsics and scale in force -----------------------------------------------------------

  get intrinsics(): Intrinsics | null {
    return this.explicitIntrinsics ? { ...this.explicitIntrinsics } : null;
  }

  set intrinsics(k: Intrinsics | null) {
    if (k !== null && !isValidIntrinsics(k)) {
      this.ctx.emitError(new TryOnError('invalid-argument', 'intrinsics needs positive fx, fy, width, height and finite cx, cy (pixels).'));
      return;
    }
    this.explicitIntrinsics = k ? { ...k } : null;
    this.changed();
  }

  get intrinsicsSource(): IntrinsicsSource {
    return this.resolveIntrinsics(1, 1).source;
  }

  get activeIntrinsics(): Intrinsics | null {
    const size = this.ctx.source.size();
    return size ? this.resolveIntrinsics(size.width, size.height).intrinsics : null;
  }

  /** A copy of the current camera's stored profile. */
  get calibration(): CalibrationProfile | null {
    return this.profile ? structuredClone(this.profile) : null;
  }

  /** Explicit beats the stored calibration beats the prior; rescaled to the source's resolution. */
  resolveIntrinsics(width: number, height: number): { intrinsics: Intrinsics; source: IntrinsicsSource } {
    const fit = (k: Intrinsics) => (k.width === width && k.height === height ? k : rescaleIntrinsics(k, width, height));
    if (this.explicitIntrinsics) return { intrinsics: fit(this.explicitIntrinsics), source: 'explicit' };
    const stored = this.profile?.intrinsics;
    if (stored) return { intrinsics: fit(toIntrinsics(stored)), source: 'calibrated' };
    return { intrinsics: priorIntrinsics(width, height), source: 'prior' };
  }

  resolveScale(): { irisDiameterMm: number; info: ScaleInfo } {
    // Metric lengths at the face scale with the iris diameter: a measured one (card: about 1 %) beats the
    // population prior (11.7 +/- 0.5 mm, 4.3 %).
    const face = this.profile?.faceScale;
    if (face?.irisDiameterMm) {
      const card = face.source === 'card';
      return { irisDiameterMm: face.irisDiameterMm, info: { source: card ? 'card' : 'profile', expectedError: card ? CARD_SCALE_ERROR : IRIS_DIAMETER_SD_MM / DEFAULT_IRIS_DIAMETER_MM } };
    }
    return { irisDiameterMm: DEFAULT_IRIS_DIAMETER_MM, info: { source: 'iris', expectedError: IRIS_DIAMETER_SD_MM / DEFAULT_IRIS_DIAMETER_MM } };
  }

  /** `tryon-calibration-change` with the intrinsics and scale in force for the current source. */
  emitChange(): void {
    const size = this.ctx.source.size() ?? { width: 640, height: 480 };
    const { intrinsics, source } = this.resolveIntrinsics(size.width, size.height);
    const scale = this.resolveScale().info;
    const detail: TryOnEventDetail<'tryon-calibration-change'> = {
      intrinsicsSource: source, fx: intrinsics.fx, fy: intrinsics.fy, cx: intrinsics.cx, cy: intrinsics.cy,
      width: intrinsics.width, height: intrinsics.height, scaleSource: scale.source, scaleExpectedError: scale.expectedError,
    };
    const stored = this.profile?.intrinsics;
    if (source === 'calibrated' && stored) {
      detail.fxStd = stored.fxStd;
      detail.relativeStd = stored.fxStd / stored.fx;
    }
    this.ctx.emit('tryon-calibration-change', detail);
  }

  /** The intrinsics in force changed: lay the stage out again, re-track a still, tell the page. */
  private changed(): void {
    this.ctx.layout.relayout();
    this.ctx.source.refresh();
    this.emitChange();
  }

  // ---- profiles --------------------------------------------------------------------------------------

  /** The viewer's profile store (the `storage` attribute's backend), shared with the measurements. */
  profileStore(): ProfileStore {
    this.store ??= createProfileStore({
      backend: readAttribute(this.ctx.host, 'storage'),
      onWarning: (w) => console.warn(`[tryon-viewer] ${w.message}`),
    });
    return this.store;
  }

  /** The camera started: reads its stored profile (keyed by device, label and resolution). */
  async loadCameraProfile(stream: MediaStream, width: number, height: number): Promise<void> {
    const settings = stream.getVideoTracks()[0]?.getSettings() ?? {};
    const label = stream.getVideoTracks()[0]?.label ?? '';
    try {
      this.profileKey = cameraKey({ deviceId: settings.deviceId ?? '', label, width, height });
      this.profile = await this.profileStore().get(this.profileKey);
    } catch (error) {
      this.profile = null;
      this.emitError(toTryOnError(error, 'storage-failed', 'Could not read the stored calibration; using the default camera model'));
    }
    this.emitChange();
  }

  /** A photo or a clip: no camera, so no stored profile applies (and nothing is stored). */
  forgetCamera(): void {
    this.profile = null;
    this.profileKey = null;
  }

  async clearCalibration(): Promise<void> {
    if (this.profileKey) await this.profileStore().delete(this.profileKey);
    this.profile = null;
    this.changed();
  }

  // ---- calibrate() -----------------------------------------------------------------------------------

  async calibrate(options: CalibrateOptions | CardCalibrateOptions): Promise<CalibrationResult | CardCalibrationResult> {
    if (options.target === 'card') return this.calibrateWithCard(options);
    const { source } = this.ctx;
    const session = this.ctx.requireSession();
    this.beginCalibrating({ needsMotion: true });
    try {
      // The overlay appears at once (runCalibrationFlow draws it synchronously); the camera, the hand
      // tracker and its model load behind it (prepare).
      const outcome = await runCalibrationFlow(
        {
          container: this.container(),
          onFrame: (listener) => {
            this.frameListeners.add(listener);
            return () => this.frameListeners.delete(listener);
          },
          layout: () => this.ctx.layout.viewLayout(),
          prepare: async () => {
            await source.ensureRunning('Calibration needs a camera, and none could be started.');
            session.requestTrackers('hand', true);
            // Grey hand crops travel with the landmarks while calibrating: the solver follows the landmarks on them.
            session.setHandCrops(true);
            await session.ensureTrackers(['hand']);
          },
          storedViews: () => this.storedHandViews(),
        },
        options,
      );
      await this.applyCalibration(outcome.result, options.store !== false, outcome.views);
      return outcome.result;
    } catch (error) {
      const e = toTryOnError(error, 'calibration-degenerate', 'Calibration failed');
      if (e.code !== 'aborted') this.emitError(e);
      throw e;
    } finally {
      this.endCalibrating();
      session.requestTrackers('hand', false);
      session.setHandCrops(false);
      // The hand task stops unless a mounted item (or hand occlusion) still needs it.
      session.ensureTrackers().catch(() => {});
    }
  }

  /**
   * Marks a calibrate() or measureCardScale() as running (one at a time). Calibration needs motion, so a
   * still photo cannot serve it (`needsMotion`); the card measurement works on a photo too.
   */
  private beginCalibrating({ needsMotion }: { needsMotion: boolean }): void {
    if (this.calibrating) throw new TryOnError('invalid-argument', 'A calibration or card measurement is already running.');
    const src = readAttribute(this.ctx.host, 'src');
    if (needsMotion && src && !isVideoUrl(src)) {
      const e = new TryOnError('invalid-argument', 'Calibration needs the live camera or a video: remove the src attribute (photo mode) first.');
      this.emitError(e);
      throw e;
    }
    this.calibrating = true;
    reflectState(this.ctx.host, 'calibrating', true);
  }

  private endCalibrating(): void {
    this.calibrating = false;
    reflectState(this.ctx.host, 'calibrating', false);
  }

  /** The layer the calibration and card overlays are drawn in. */
  private container(): HTMLElement {
    return this.ctx.root.querySelector<HTMLElement>('.calibration')!;
  }

  /**
   * `calibrate({ target: 'card' })`: the shopper tilts an ID-1 card towards the camera; Zhang's method on
   * the detected card corners (card-calibration-flow.ts). Stored like the hand calibration, method 'card'.
   */
  private async calibrateWithCard(options: CardCalibrateOptions): Promise<CardCalibrationResult> {
    const { root, source } = this.ctx;
    this.ctx.requireSession();
    this.beginCalibrating({ needsMotion: true });
    const canvas = document.createElement('canvas');
    let lastTime = -1;
    try {
      // The card flow's overlay loads with it: only shoppers who ask for the card's precision download it.
      const { runCardCalibrationFlow } = await import('../card-calibration-flow.js');
      const result = await runCardCalibrationFlow(
        {
          container: this.container(),
          layout: () => this.ctx.layout.viewLayout(),
          openCVUrl: assetUrls(readAttribute(this.ctx.host, 'asset-base'), document.baseURI).opencv,
          prepare: () => source.ensureRunning('Calibration needs a camera, and none could be started.'),
          grab: () => {
            const video = root.querySelector('video');
            const size = source.size();
            if (!video || !size || video.readyState < 2) return null;
            const time = video.currentTime;
            // The same frame twice tells nothing new (and would look perfectly still).
            if (time === lastTime) return null;
            lastTime = time;
            canvas.width = size.width;
            canvas.height = size.height;
            const ctx = canvas.getContext('2d', { willReadFrequently: true })!;
            ctx.drawImage(video, 0, 0, size.width, size.height);
            return { image: ctx.getImageData(0, 0, size.width, size.height), time: performance.now() / 1000 };
          },
          nextFrame: () => new Promise<void>((resolve) => {
            const video = root.querySelector('video') as (HTMLVideoElement & { requestVideoFrameCallback?: (cb: () => void) => number }) | null;
            // A paused video fires no frame callback: never wait longer than 100 ms.
            if (video?.requestVideoFrameCallback) video.requestVideoFrameCallback(() => resolve());
            setTimeout(resolve, video?.requestVideoFrameCallback ? 100 : 33);
          }),
        },
        options,
      );
      await this.applyCalibration({ ...result, method: 'card' }, options.store !== false);
      return result;
    } catch (error) {
      const e = toTryOnError(error, 'calibration-degenerate', 'Card calibration failed');
      if (e.code !== 'aborted') this.emitError(e);
      throw e;
    } finally {
      this.endCalibrating();
    }
  }

  /** The stored hand views of this camera at the current resolution, for `calibrate()` to refine. */
  private storedHandViews(): HandView[] {
    const stored = this.profile?.handViews;
    const size = this.ctx.source.size();
    if (!stored || (size && (size.width !== stored.width || size.height !== stored.height))) return [];
    return stored.views.map((v) => ({
      landmarks: Array.from({ length: 21 }, (_, i) => ({ x: v.landmarks[2 * i]!, y: v.landmarks[2 * i + 1]! })),
      worldLandmarks: Array.from({ length: 21 }, (_, i) => ({ x: v.world[3 * i]!, y: v.world[3 * i + 1]!, z: v.world[3 * i + 2]! })),
    }));
  }

  private async applyCalibration(result: AppliedCalibration, store: boolean, views: readonly HandView[] = []): Promise<void> {
    const round = (x: number, d: number) => Math.round(x * d) / d;
    const profile: CalibrationProfile = {
      ...(this.profile ?? {}),
      intrinsics: {
        fx: result.fx, fy: result.fy, cx: result.cx, cy: result.cy, width: result.width, height: result.height,
        distortion: result.distortion, rms: result.rms, fxStd: result.fxStd, method: result.method, calibratedAt: result.calibratedAt,
        status: result.status,
      },
    };
    // The views (landmarks only: 0.01 px, 0.1 mm) so a later calibrate() on this camera can refine.
    const kept = views.slice(-MAX_STORED_HAND_VIEWS);
    if (kept.length) {
      profile.handViews = {
        width: result.width,
        height: result.height,
        views: kept.map((v) => ({
          landmarks: v.landmarks.flatMap((p) => [round(p.x, 100), round(p.y, 100)]),
          world: v.worldLandmarks.flatMap((p) => [round(p.x, 1e4), round(p.y, 1e4), round(p.z, 1e4)]),
        })),
      };
    } else delete profile.handViews;
    if (store && this.profileKey) {
      try {
        await this.profileStore().put(this.profileKey, profile);
      } catch (error) {
        // Keep using the new calibration for this session even if it could not be stored.
        this.emitError(toTryOnError(error, 'storage-failed', 'The calibration could not be stored on this device; it applies until the page closes'));
      }
    }
    this.profile = profile;
    this.changed();
  }

  // ---- measureCardScale() ----------------------------------------------------------------------------

  async measureCardScale(options: CardScaleOptions): Promise<CardScaleResult> {
    const { source } = this.ctx;
    const session = this.ctx.requireSession();
    this.beginCalibrating({ needsMotion: false });
    // Nothing tracks the face without a mounted face item: ask for it while measuring.
    session.requestTrackers('face', true);
    try {
      await source.ensureRunning('The card measurement needs a camera or a photo, and none could be started.');
      await session.ensureTrackers(['face']);
      if (!session.lastFrame?.face) {
        source.refresh();
        await this.waitForFace(10000, options.signal);
      }
      const result = await runCardFlow(this.cardFlowHost(session), options);
      const profile: CalibrationProfile = {
        ...(this.profile ?? {}),
        faceScale: { irisDiameterMm: result.irisDiameterMm, pupillaryDistanceMm: result.pupillaryDistanceMm, source: 'card', measuredAt: result.measuredAt },
      };
      if (options.store !== false && this.profileKey) {
        await this.profileStore().put(this.profileKey, profile).catch((error: unknown) =>
          this.emitError(toTryOnError(error, 'storage-failed', 'The card measurement could not be stored on this device; it applies until the page closes')));
      }
      this.profile = profile;
      // The scale changed, not the intrinsics: the face's measured scale starts again, no relayout.
      session.resetFace();
      source.refresh();
      this.emitChange();
      return result;
    } catch (error) {
      const e = toTryOnError(error, 'scale-failed', 'The card could not be measured');
      // A cancel is the shopper's choice, not an error: the promise says so, no tryon-error.
      if (e.code !== 'aborted') this.emitError(e);
      throw e;
    } finally {
      this.endCalibrating();
      session.requestTrackers('face', false);
      session.ensureTrackers().catch(() => {});
    }
  }

  /** The card flows' host: the overlay layer, a frozen frame of the source with its tracked state, the layout. */
  private cardFlowHost(session: Session): CardFlowHost {
    const { host, root, source } = this.ctx;
    return {
      container: this.container(),
      snapshot: () => {
        const frame = session.lastFrame;
        const media = readAttribute(host, 'source') === 'image' ? root.querySelector('img')! : root.querySelector('video')!;
        const size = source.size();
        if (!frame || !size) return null;
        const canvas = document.createElement('canvas');
        canvas.width = size.width;
        canvas.height = size.height;
        const ctx = canvas.getContext('2d', { willReadFrequently: true })!;
        ctx.drawImage(media, 0, 0, size.width, size.height);
        return { image: ctx.getImageData(0, 0, size.width, size.height), frame };
      },
      layout: () => this.ctx.layout.viewLayout(),
      openCVUrl: assetUrls(readAttribute(host, 'asset-base'), document.baseURI).opencv,
    };
  }

  // ---- measureHandScale() ----------------------------------------------------------------------------

  /**
   * The shopper holds an ID-1 card flat beside the fingers of an open hand: the card's plane gives the
   * knuckles' true depth, hence the hand's size over the average hand (src/calibration/hand-card-scale.ts).
   * Stored with the shopper's measurements (a hand's size does not depend on the camera) unless
   * `store: false`; every hand item then uses it (`HandState.scale.source` 'card').
   */
  async measureHandScale(options: CardScaleOptions): Promise<HandScaleResult> {
    const { source } = this.ctx;
    const session = this.ctx.requireSession();
    this.beginCalibrating({ needsMotion: false });
    // Nothing tracks hands without a hand item: ask for them while measuring.
    session.requestTrackers('hand', true);
    try {
      await source.ensureRunning('The hand measurement needs a camera or a photo, and none could be started.');
      await session.ensureTrackers(['hand']);
      if (!session.lastFrame?.hands.some((h) => h.joints)) {
        source.refresh();
        await this.waitFor((f) => f.hands.some((h) => h.joints), 10000, options.signal,
          'No hand is tracked: hold your open hand to the camera with the card flat beside your fingers, then try again.');
      }
      const result = await runHandCardFlow(this.cardFlowHost(session), options);
      await this.ctx.measurements.setHandScale({ factor: result.factor, expectedError: result.expectedError, measuredAt: result.measuredAt }, options.store !== false);
      source.refresh();
      return result;
    } catch (error) {
      const e = toTryOnError(error, 'scale-failed', 'The hand could not be measured with the card');
      if (e.code !== 'aborted') this.emitError(e);
      throw e;
    } finally {
      this.endCalibrating();
      session.requestTrackers('hand', false);
      session.ensureTrackers().catch(() => {});
    }
  }

  /** Resolves on the first tracked frame with a face; rejects with `scale-failed` after `ms`, `aborted` on the signal. */
  private waitForFace(ms: number, signal?: AbortSignal): Promise<void> {
    return this.waitFor((frame) => !!frame.face, ms, signal, 'No face is tracked: look at the camera and hold the card flat against your forehead, then try again.');
  }

  /** Resolves on the first tracked frame that passes `test`; rejects with `scale-failed` (`why`) after `ms`, `aborted` on the signal. */
  private waitFor(test: (frame: FrameState) => boolean, ms: number, signal: AbortSignal | undefined, why: string): Promise<void> {
    return new Promise<void>((resolve, reject) => {
      const finish = (error: TryOnError | null) => {
        clearTimeout(timer);
        this.frameListeners.delete(listener);
        signal?.removeEventListener('abort', onAbort);
        if (error) reject(error);
        else resolve();
      };
      const listener = (frame: FrameState) => {
        if (test(frame)) finish(null);
      };
      const onAbort = () => finish(new TryOnError('aborted', 'The card measurement was cancelled.'));
      const timer = setTimeout(() => finish(new TryOnError('scale-failed', why)), ms);
      if (signal?.aborted) return onAbort();
      signal?.addEventListener('abort', onAbort);
      this.frameListeners.add(listener);
    });
  }

  private emitError(error: TryOnError): void {
    this.ctx.emitError(error);
  }
}
