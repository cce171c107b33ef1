/**
 * The ring item plugin: `import ring from 'truesize-tryon/items/ring'`. Built in: the viewer loads this
 * module lazily when a product with `"type": "ring"` is mounted. docs/items/ring.md has the spec, the size
 * systems and their sources, the placement, the measurement and the limits.
 */
import { Group, Matrix4 } from 'three';
import {
  disposeTree, holdModel, TryOnError, poseToMatrix,
  type FitReport, type FrameState, type HandState, type ItemHost, type ItemInstance, type ItemPlugin, type ItemUpdate, type SizeOption,
} from '../../plugin.js';
import { buildFingerOccluder, buildRing } from './geometry.js';
import { measureFinger, ringAdvice, type FingerMeasure } from './fit.js';
import { PROXIMAL_PHALANX, hiddenByCurl, pickHand, placeRing } from './placement.js';
import { SYSTEM_INFO } from './sizes.js';
import { validateRing, type RingProduct, type RingSize } from './spec.js';
import { webPosition, type FingerWebs } from './webs.js';

export type { RingProduct, RingSize, RingBand, RingStone, RingModel, RingFit, RingFinger, RingHand, BandProfile } from './spec.js';
export { validateRing, MIN_BAND_THICKNESS_MM } from './spec.js';
export * from './sizes.js';
export { placeRing, pickHand, dorsalNormal, hiddenByCurl, CURLED_FINGER_DEG, PROXIMAL_PHALANX } from './placement.js';
export type { RingPlacement } from './placement.js';
export { measureBreadth, pxToMm } from './measure.js';
export type { BreadthMeasure, BreadthOptions } from './measure.js';
export { measureFinger, measureImage, ringAdvice, AVERAGE_FINGER_BREADTH_MM, MIN_FACE_ON } from './fit.js';
export type { FingerMeasure, RingFitAdvice, RingMeasureSource } from './fit.js';
export { bandProfile, buildRing, buildFingerOccluder } from './geometry.js';
export { findWebs, webPosition, WEB_POSITION_RANGE } from './webs.js';
export type { FingerWebs } from './webs.js';

/**
 * The ring's fit measures (`tryon-fit` detail `measures`), mm: the finger's breadth at the ring position,
 * the fitting inner diameter, the selected size's inner diameter, and size minus fitting diameter.
 */
export type RingMeasure = 'fingerBreadth' | 'fittingDiameter' | 'sizeDiameter' | 'sizeMinusFinger';

const UNIT_MM = { m: 1000, cm: 10, mm: 1, in: 25.4 } as const;
/** Share of each frame's web position taken into the band's place (an exponential filter). */
const WEB_SMOOTHING = 0.35;
const FINGER_NAMES = { thumb: 'thumb', index: 'index finger', middle: 'middle finger', ring: 'ring finger', little: 'little finger' } as const;

class RingInstance implements ItemInstance {
  readonly group = new Group();
  private ring: Group | null = null;
  private size: RingSize;
  private model: Group | null = null;
  private readonly occluder = buildFingerOccluder();
  /** The last finger measurement (the occluder's radius follows it). */
  private measured: FingerMeasure | null = null;
  /** The band's place by the webs (smoothed), while the hand stays tracked. */
  private byWebs: { position: number; webs: FingerWebs } | null = null;
  private readonly s = new Matrix4();

  constructor(private readonly product: RingProduct, private readonly host: ItemHost) {
    this.group.name = `tryon-ring-${product.id}`;
    this.group.matrixAutoUpdate = false;
    this.size = product.sizes.find((s) => s.id === product.defaultSize) ?? product.sizes[0]!;
    this.occluder.visible = false;
    // The host's hand occluder stays on: the neighbouring fingers' capsules hide the band where they are in
    // front of it, and the ring finger's own capsule (radius 8.5 mm x the hand's scale, under the adult
    // finger's half-breadth) lies inside the band, so it does not cut the band's front (docs/items/ring.md).
    host.occluders.add(this.occluder);
  }

  async setSize(sizeId: string): Promise<void> {
    const size = this.product.sizes.find((s) => s.id === sizeId);
    if (!size) throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${this.product.sizes.map((s) => `"${s.id}"`).join(', ')}.`);
    let ring: Group;
    if (this.product.model) {
      if (!this.model) this.model = await this.host.loadGltf(this.host.resolveAsset(this.product.model.url));
      // Its axis is the model's +y, its top +z; its declared inner diameter (model units) becomes the size's (mm).
      ring = holdModel(this.model.clone(true), 'ring', size.innerDiameter / this.product.model.innerDiameter);
    } else {
      ring = buildRing(size.innerDiameter, this.product.band, this.product.stone).group;
    }
    if (this.ring) {
      this.group.remove(this.ring);
      if (!this.product.model) disposeTree(this.ring);
    }
    this.ring = ring;
    this.size = size;
    this.group.add(ring);
  }

  update(frame: FrameState): ItemUpdate {
    const hand = pickHand(frame.hands, this.product.hand);
    if (!hand || !hand.joints || !this.ring) {
      this.occluder.visible = false;
      this.measured = null;
      this.byWebs = null;
      return { matrix: null };
    }
    const [iMcp, iPip] = PROXIMAL_PHALANX[this.product.finger];
    const position = this.positionOn(frame, hand);
    const placement = placeRing(hand.joints, hand.handedness, this.product.finger, position);
    if (hiddenByCurl(placement)) {
      // A fist towards the camera: the finger's own middle and end cover its base (the last measurement stays).
      this.occluder.visible = false;
      return { matrix: null };
    }
    const matrix = poseToMatrix(placement.pose);
    // The breadth is read where the landmarks' `position` puts it (0.45-0.7 of MCP-PIP by default), wherever
    // the webs put the band: sections started at a band against the webs read the finger's edge fading into
    // them (9 % narrow on a rendered palm tilted 25 degrees, 7-13 % off on the backs; docs/items/ring.md).
    const measure = this.product.measure === 'auto' ? measureFinger(frame, hand, placement, this.product.finger, iMcp, iPip, this.product.fit.position) : null;
    if (measure) this.measured = measure;
    // The finger under the band: the measured breadth's radius, never wider than the band's inside (a ring
    // too small for the finger still shows its front); without a measurement, just inside the band.
    const inner = this.size.innerDiameter / 2;
    const radius = this.measured ? Math.min(this.measured.breadth / 2, inner - 0.1) : inner - 0.1;
    const L = placement.phalanxLength;
    this.s.makeScale(radius, L, radius).setPosition(0, (0.5 - position) * L, 0);
    this.occluder.matrix.multiplyMatrices(matrix, this.s);
    this.occluder.matrixWorldNeedsUpdate = true;
    this.occluder.visible = true;
    const update: ItemUpdate = { matrix };
    const m = measure;
    if (m) {
      const a = ringAdvice(m, this.size, this.product.sizes, this.product.sizeSystem, this.product.fit.diameterPerBreadth, FINGER_NAMES[this.product.finger]);
      const report: FitReport<RingMeasure> = {
        fit: a.fit,
        advice: a.advice,
        recommendedSize: a.recommendedSize,
        measures: { fingerBreadth: m.breadth, fittingDiameter: a.fittingDiameter, sizeDiameter: this.size.innerDiameter, sizeMinusFinger: this.size.innerDiameter - a.fittingDiameter },
        uncertainty: { fingerBreadth: m.uncertainty, fittingDiameter: a.fittingUncertainty },
      };
      update.fit = report;
    }
    return update;
  }

  /**
   * Where the band goes along the finger (fraction of MCP-PIP): with `anchor: 'webs'`, against the webs
   * found on this frame's hand image, smoothed over frames (the webs' edges move by a pixel or two from frame
   * to frame); the last such place while none is found; the spec's `position` until one is.
   */
  private positionOn(frame: FrameState, hand: HandState): number {
    const fallback = this.product.fit.position;
    if (this.product.fit.anchor !== 'webs') return fallback;
    const first = placeRing(hand.joints!, hand.handedness, this.product.finger, this.byWebs?.position ?? fallback);
    const found = webPosition(frame, hand, first, this.product.finger, this.product.band.width);
    if (found) {
      const previous = this.byWebs?.position;
      this.byWebs = { position: previous === undefined ? found.position : previous + WEB_SMOOTHING * (found.position - previous), webs: found.webs };
    }
    return this.byWebs?.position ?? fallback;
  }

  /** Where the band sits along the finger now and why (`webs`: found on the image; `landmarks`: the spec's `position`), for scripts and tests. */
  get ringPosition(): { position: number; anchor: 'webs' | 'landmarks'; webs: FingerWebs | null } {
    return this.byWebs ? { position: this.byWebs.position, anchor: 'webs', webs: this.byWebs.webs } : { position: this.product.fit.position, anchor: 'landmarks', webs: null };
  }

  /** The last finger measurement (px and mm), for scripts and tests. */
  get fingerMeasure(): FingerMeasure | null {
    return this.measured;
  }

  dispose(): void {
    this.host.occluders.remove(this.occluder);
    disposeTree(this.occluder);
    if (this.ring) disposeTree(this.ring);
    if (this.model) disposeTree(this.model);
  }
}

const ring: ItemPlugin<RingProduct> = {
  type: 'ring',
  validate(spec, onWarning) {
    const p = validateRing(spec, onWarning);
    if (p.model) {
      const mm = p.model.innerDiameter * UNIT_MM[p.model.units];
      if (mm < 8 || mm > 30) {
        throw new TryOnError('invalid-spec', `Invalid product spec at model.innerDiameter: ${p.model.innerDiameter} ${p.model.units} is ${mm.toFixed(1)} mm, not a ring's inner diameter (8-30 mm); check model.units.`, { path: 'model.innerDiameter' });
      }
    }
    return p;
  },
  // Both hands are tracked when the spec names one, so that the named hand is found with the other in view.
  // The finger is measured on the hand's own grey image (edges of skin against what lies beyond), not on
  // the person mask, whose 256-512 px cells are coarser than a finger's edge (docs/items/ring.md).
  // The hand's grey image serves the finger's breadth and the webs that place the band.
  needs: (product) => ({ hands: product.hand === 'any' ? 1 : 2, ...(product.measure === 'auto' || product.fit.anchor === 'webs' ? { handImages: true } : {}) }),
  sizes(product): SizeOption[] {
    const label = SYSTEM_INFO[product.sizeSystem].label;
    return product.sizes.map((s) => ({ id: s.id, label: s.label, description: `${label} ${String(s.size)} · ${s.innerDiameter.toFixed(2)} mm inside` }));
  },
  create(product, host) {
    return new RingInstance(product, host);
  },
};

export default ring;
