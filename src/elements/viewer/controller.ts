/**
 * What the viewer's controllers share: the element and its shadow root, the session, each other and the
 * events, and the wiring of the session's hooks to them. Controllers in the spirit of Lit's reactive
 * controllers: each owns one concern's state; the element delegates its public API to them and calls
 * their `hostConnected` / `hostDisconnected` hooks in a fixed order (the camera stops before the session
 * goes, the stage is freed after it) and `hostAttributeChanged` on the owner the attribute table names.
 *
 *   attributes.ts             the table of attributes (generated properties, reflection)
 *   layout-controller.ts      the Stage (the only code in elements/ that touches it), view layout, mirroring
 *   source-controller.ts      camera / image / video / srcObject, permissions, start/stop, status
 *   calibration-controller.ts calibrate(), measureCardScale(), measureHandScale(), profiles, the intrinsics and scale in force
 *   product-controller.ts     mount() / setSize() / unmount() through the session, fit report, mount-failed
 *   measurements-controller.ts the shopper's tape measurements and card-measured hand size: stored on the device, handed to the session
 */
import { assetUrls } from '../../core/assets.js';
import { TryOnError } from '../../core/errors.js';
import type { TryOnEventDetail, TryOnEventName } from '../../core/events.js';
import { Session } from '../../session/session.js';
import type { Stage } from '../../render/stage.js';
import { readAttribute, reflectState } from './attributes.js';
import { CalibrationController } from './calibration-controller.js';
import { LayoutController } from './layout-controller.js';
import { MeasurementsController } from './measurements-controller.js';
import { ProductController } from './product-controller.js';
import { SourceController } from './source-controller.js';

export interface ViewerContext {
  /** The <tryon-viewer> element: its attributes (read through attributes.ts), box and style. */
  readonly host: HTMLElement;
  readonly root: ShadowRoot;
  /** The session while connected (null before, after a failed start and after disconnecting). */
  readonly session: Session | null;
  /** The session, or `not-mounted` when the element is not connected. */
  requireSession(): Session;
  readonly layout: LayoutController;
  readonly source: SourceController;
  readonly calibration: CalibrationController;
  readonly products: ProductController;
  readonly measurements: MeasurementsController;
  /** Dispatches a bubbling, composed `tryon-*` CustomEvent on the element. */
  emit<K extends TryOnEventName>(name: K, detail: TryOnEventDetail<K>): void;
  emitError(error: TryOnError): void;
}

/**
 * The context and controllers of one viewer element (built in its constructor, after the shadow DOM).
 * `session` reads the element's current session; events are dispatched on the element.
 */
export function createViewerContext(host: HTMLElement, root: ShadowRoot, session: () => Session | null): ViewerContext {
  const emit: ViewerContext['emit'] = (name, detail) => {
    host.dispatchEvent(new CustomEvent(name, { detail, bubbles: true, composed: true }));
  };
  const context = {
    host,
    root,
    get session() {
      return session();
    },
    requireSession() {
      const current = session();
      if (!current) throw new TryOnError('not-mounted', '<tryon-viewer> must be connected to the document first.');
      return current;
    },
    emit,
    emitError: (error: TryOnError) => emit('tryon-error', error.toJSON()),
  } as { -readonly [K in keyof ViewerContext]: ViewerContext[K] };
  context.layout = new LayoutController(context);
  context.source = new SourceController(context);
  context.calibration = new CalibrationController(context);
  context.products = new ProductController(context);
  context.measurements = new MeasurementsController(context);
  return context;
}

/** The viewer's session over the stage the layout controller created, its hooks routed to the controllers. */
export function createViewerSession(ctx: ViewerContext, stage: Stage): Session {
  const { host, calibration, source, products, emit } = ctx;
  return new Session(stage, () => trackerOptions(host), {
    onTracking: (state, reason) => {
      reflectState(host, 'tracking', state);
      emit('tryon-tracking-change', reason ? { state, reason } : { state });
    },
    onFit: (detail) => {
      source.frameArrived();
      products.fitMeasured(detail);
    },
    onError: (error) => ctx.emitError(error),
    intrinsicsFor: (w, h) => calibration.resolveIntrinsics(w, h),
    scale: () => {
      const hand = ctx.measurements.handScale;
      return { ...calibration.resolveScale(), ...(hand ? { hand } : {}) };
    },
    onFrame: (frame) => {
      source.frameArrived();
      calibration.frameTracked(frame);
      source.frameTracked(frame);
    },
    onWarning: (warning, productId) => products.specWarning(warning, productId),
    onTrackerUnavailable: (kind, error) => products.trackerUnavailable(kind, error),
    // ammo.js downloads only when an item asks for physics, its wasm from the asset base.
    createPhysicsWorld: () => import('../../physics/load.js').then((m) => m.createAmmoWorld({ assetBase: readAttribute(host, 'asset-base'), pageUrl: document.baseURI })),
    headModelUrl: () => assetUrls(readAttribute(host, 'asset-base'), document.baseURI).headModel,
    measurements: () => ctx.measurements.measurements,
  });
}

/** The tracker's options, read when the tracker (re)starts. */
function trackerOptions(host: HTMLElement) {
  const urls = assetUrls(readAttribute(host, 'asset-base'), document.baseURI);
  return {
    workerUrl: readAttribute(host, 'worker-url') ?? new URL('./tracking-worker.js', import.meta.url).href,
    wasmBase: urls.wasmBase,
    faceModelUrl: urls.faceModel,
    handModelUrl: urls.handModel,
    segmentationModelUrl: urls.segmentationModelUrl,
    poseModelUrl: urls.poseModelUrl,
    lightNormalization: readAttribute(host, 'light-normalization'),
  };
}
