/**
 * The mounted product, through the session: mount() / setSize() / unmount() as thin delegations to it,
 * the `mount-failed` state and its overlay, the latest fit report, and the product events
 * (`tryon-size-change`, `tryon-fit`, `tryon-warning`), and restarting the trackers when their options
 * change. Several items will come through the session.
 */
import { resolveProductAsset } from '../../core/assets.js';
import { toTryOnError, type TryOnError } from '../../core/errors.js';
import type { TryOnFitDetail, TryOnWarningDetail } from '../../core/events.js';
import type { ProductBase, SizeOption } from '../../items/contract.js';
import type { SpecWarning } from '../../items/spec-validation.js';
import { reflectState } from './attributes.js';
import type { ViewerContext } from './controller.js';

/** Warnings already written to the console (each once per page, however many viewers or mounts). */
const warnedOnce = new Set<string>();

export class ProductController {
  private lastFit: TryOnFitDetail | null = null;

  constructor(private readonly ctx: ViewerContext) {}

  /** asset-base, worker-url or light-normalization changed: a mounted product's trackers restart with them. */
  hostAttributeChanged(): void {
    const session = this.ctx.session;
    if (session?.product) void session.ensureTrackers([]).catch((e: unknown) => this.ctx.emitError(toTryOnError(e, 'asset-load-failed', 'Could not restart tracking')));
  }

  get product(): ProductBase | null {
    return this.ctx.session?.product ?? null;
  }

  get sizes(): SizeOption[] {
    return this.ctx.session?.sizes ?? [];
  }

  get size(): string | null {
    return this.ctx.session?.sizeId ?? null;
  }

  get fitReport(): TryOnFitDetail | null {
    return this.lastFit ? { ...this.lastFit } : null;
  }

  async mount(productSpec: unknown): Promise<void> {
    const { ctx } = this;
    const session = ctx.requireSession();
    const previous = session.sizeId;
    const hadProduct = session.product;
    try {
      ctx.source.startIfIdle();
      await session.mount(productSpec, (p) => resolveProductAsset(p, document.baseURI));
    } catch (error) {
      const e = toTryOnError(error, 'invalid-spec', 'Could not mount the product');
      // Nothing left to try on (no previous product kept): say so on the viewer itself, so a page whose
      // script does not catch the rejection still leaves the shopper a message, not a bare camera.
      if (!session.product && e.code !== 'aborted') this.showMountError(e);
      ctx.emitError(e);
      throw e;
    }
    this.showMountError(null);
    ctx.source.refresh();
    const product = session.product!;
    ctx.emit('tryon-size-change', { productId: product.id, from: hadProduct && hadProduct.id === product.id ? previous : null, to: session.sizeId! });
  }

  async setSize(sizeId: string): Promise<void> {
    const session = this.ctx.requireSession();
    try {
      const change = await session.setSize(sizeId);
      this.ctx.source.refresh();
      this.ctx.emit('tryon-size-change', change);
    } catch (error) {
      const e = toTryOnError(error, 'invalid-argument', 'Could not change the size');
      this.ctx.emitError(e);
      throw e;
    }
  }

  unmount(): void {
    this.ctx.session?.unmount();
    this.lastFit = null;
  }

  /** The session's smoothed fit measurements (at most four times a second). */
  fitMeasured(detail: TryOnFitDetail): void {
    this.lastFit = detail;
    this.ctx.emit('tryon-fit', detail);
  }

  /** A spec field the item ignores: a `tryon-warning` every time; the console hears of each (code, product, path) once per page. */
  specWarning(warning: SpecWarning, productId: string): void {
    const detail: TryOnWarningDetail = { code: warning.code, message: warning.message, productId, path: warning.path, ...(warning.suggestion ? { suggestion: warning.suggestion } : {}) };
    const key = `${detail.code} ${detail.productId ?? ''} ${detail.path ?? ''}`;
    if (!warnedOnce.has(key)) {
      warnedOnce.add(key);
      console.warn(`TrueSize Try-On: ${detail.message}${detail.productId ? ` (product "${detail.productId}")` : ''}`);
    }
    this.ctx.emit('tryon-warning', detail);
  }

  /** The `mount-failed` state: the error overlay with the reason, until a later mount succeeds. */
  private showMountError(error: TryOnError | null): void {
    reflectState(this.ctx.host, 'mount-failed', !!error);
    if (!error) return;
    const text = this.ctx.root.querySelector('.error-text');
    if (text) text.textContent = `The try-on could not start. ${error.message}`;
  }
}
