/**
 * The shopper's measurements: the tape measurements (head and wrist circumference) typed in on the page (the
 * <tryon-measurement> element or `viewer.setMeasurements()`) and the hand's size measured with a card
 * (`measureHandScale()`, whose flow the calibration controller runs). Kept on the device in the profile
 * store under its shopper key, read back when the viewer connects, and handed to the session each frame:
 * the tape measurements to the items (which prefer them to the camera's estimates), the hand's size to
 * the hand tracker (every hand's metric scale). `tryon-measurements-change` tells the page.
 */
import { TryOnError, toTryOnError } from '../../core/errors.js';
import type { HandScaleInfo, ShopperMeasurements } from '../../core/frame-state.js';
import { MEASUREMENT_RANGES, SHOPPER_KEY, type StoredHandScale, type StoredMeasurements } from '../../storage/index.js';
import type { ViewerContext } from './controller.js';
import { WORLD_PALM_MM } from '../../tracking/hand/world-size.js';

/** `viewer.setMeasurements()`'s argument: mm per measure; null clears it, left out keeps it. */
export interface MeasurementsChange {
  headCircumference?: number | null;
  wristCircumference?: number | null;
}

function fromStored(m: StoredMeasurements | null): ShopperMeasurements {
  return {
    ...(m?.headCircumferenceMm !== undefined ? { headCircumference: m.headCircumferenceMm } : {}),
    ...(m?.wristCircumferenceMm !== undefined ? { wristCircumference: m.wristCircumferenceMm } : {}),
  };
}

/**
 * A hand scale stored before the world hand was brought to one size (no `worldPalmMm`) was relative to the
 * world hand of the view it was measured in: on the palm views of the sample photos that lies within 8 %
 * of the average palm (397-463 mm against 430), so its error widens by 8 % (docs/hands.md).
 */
export const LEGACY_HAND_SCALE_ERROR = 0.08;

/** The hand scale the tracker takes from a stored one: rebased onto today's average palm, or widened when it has no basis. */
export function handScaleFromStored(s: StoredHandScale): HandScaleInfo {
  if (s.worldPalmMm === undefined) return { source: 'card', factor: s.factor, expectedError: Math.hypot(s.expectedError, LEGACY_HAND_SCALE_ERROR) };
  return { source: 'card', factor: (s.factor * s.worldPalmMm) / WORLD_PALM_MM, expectedError: s.expectedError };
}

export class MeasurementsController {
  private current: ShopperMeasurements = {};
  private hand: HandScaleInfo | null = null;
  private loading: Promise<void> | null = null;
  /** Set once the page changed them (the tape measurements, the hand scale): a slower read from storage then does not overwrite them. */
  private changedHere = false;
  private handChangedHere = false;

  constructor(private readonly ctx: ViewerContext) {}

  /** What the items see this frame. */
  get measurements(): ShopperMeasurements {
    return this.current;
  }

  /** The shopper's card-measured hand size, or null (the hand tracker then uses the average-hand prior). */
  get handScale(): HandScaleInfo | null {
    return this.hand;
  }

  /** Reads the stored measurements once per connection (storage failures leave none, with a warning). */
  hostConnected(): Promise<void> {
    this.loading ??= (async () => {
      try {
        // One read of the shopper's record: the tape measurements and the hand scale live in it together.
        const record = await this.ctx.calibration.profileStore().get(SHOPPER_KEY);
        const stored = record?.measurements ?? null, hand = record?.handScale ?? null;
        const tape = !this.changedHere && stored, card = !this.handChangedHere && hand;
        if (!tape && !card) return;
        if (tape) this.current = fromStored(stored);
        if (card) this.hand = handScaleFromStored(card);
        this.changed(true);
      } catch (error) {
        this.ctx.emitError(toTryOnError(error, 'storage-failed', 'Could not read the stored measurements'));
      }
    })();
    return this.loading;
  }

  hostDisconnected(): void {
    this.loading = null;
    this.changedHere = false;
    this.handChangedHere = false;
  }

  /** The storage attribute changed: read from the new backend. */
  hostAttributeChanged(): void {
    this.loading = null;
    void this.hostConnected();
  }

  /**
   * Validates and applies a change, then stores it. Rejects with `invalid-argument` (nothing changes) for
   * a value out of range. When storage fails the change still applies for this page, `tryon-error`
   * reports `storage-failed`, and the event says `stored: false`.
   */
  async set(change: MeasurementsChange): Promise<ShopperMeasurements> {
    if (typeof change !== 'object' || change === null) {
      throw new TryOnError('invalid-argument', 'setMeasurements() takes an object such as { headCircumference: 572 } (mm).');
    }
    const names = [['headCircumference', 'headCircumferenceMm'], ['wristCircumference', 'wristCircumferenceMm']] as const;
    for (const [name, storedName] of names) {
      const v = change[name];
      const [lo, hi] = MEASUREMENT_RANGES[storedName];
      if (v !== undefined && v !== null && (typeof v !== 'number' || !Number.isFinite(v) || v < lo || v > hi)) {
        throw new TryOnError('invalid-argument', `${name} must be a number of millimetres in ${lo}..${hi} (got ${JSON.stringify(v)}).`);
      }
    }
    const stored = {
      ...(change.headCircumference !== undefined ? { headCircumferenceMm: change.headCircumference } : {}),
      ...(change.wristCircumference !== undefined ? { wristCircumferenceMm: change.wristCircumference } : {}),
    };
    const store = this.ctx.calibration.profileStore();
    let saved = true;
    let next: ShopperMeasurements;
    try {
      next = fromStored(await store.setMeasurements(stored));
    } catch (error) {
      const e = toTryOnError(error, 'storage-failed', 'Could not store the measurements');
      // Storage refused: apply in memory for this page (the values were checked above).
      next = { ...this.current };
      for (const [key, value] of Object.entries(change) as [keyof ShopperMeasurements, number | null | undefined][]) {
        if (value === null) delete (next as Record<string, number>)[key];
        else if (typeof value === 'number') (next as Record<string, number>)[key] = value;
      }
      saved = false;
      this.ctx.emitError(e);
    }
    this.changedHere = true;
    this.current = next;
    this.changed(saved);
    return { ...next };
  }

  /**
   * Applies a hand size measured with the card (or clears it with null) and stores it unless `store` is
   * false. When storage fails it still applies for this page, `tryon-error` reports `storage-failed` and the
   * event says `stored: false`.
   */
  async setHandScale(scale: Pick<StoredHandScale, 'factor' | 'expectedError' | 'measuredAt'> | null, store = true): Promise<void> {
    let saved = store;
    if (store) {
      try {
        await this.ctx.calibration.profileStore().setHandScale(scale ? { ...scale, worldPalmMm: WORLD_PALM_MM } : null);
      } catch (error) {
        saved = false;
        this.ctx.emitError(toTryOnError(error, 'storage-failed', 'Could not store the hand size on this device; it applies until the page closes'));
      }
    }
    this.handChangedHere = true;
    this.hand = scale ? { source: 'card', factor: scale.factor, expectedError: scale.expectedError } : null;
    this.changed(saved);
  }

  private changed(stored: boolean): void {
    const hand = this.hand ? { handScale: { factor: this.hand.factor, expectedError: this.hand.expectedError, source: 'card' as const } } : {};
    this.ctx.emit('tryon-measurements-change', { ...this.current, ...hand, stored });
    // A still photo is tracked once: track it again so its fit report uses the new measurements.
    this.ctx.source.refresh();
  }
}
