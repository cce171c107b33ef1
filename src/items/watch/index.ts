/**
 * The watch item plugin: `import watch from 'truesize-tryon/items/watch'`. Built in: the viewer loads this
 * module lazily when a product with `"type": "watch"` is mounted. The paper's method: the person mask
 * around the wrist is thinned to a skeleton (skeleton.ts), walked from hand landmark 0 away from the hand
 * to the try-on point, lifted onto the forearm's axis in 3D and turned so that the face is perpendicular
 * to the arm and towards the back of the hand (placement.ts); the mask's width there measures the wrist
 * (fit.ts). docs/items/watch.md has the spec, the method, the fit model and the limits.
 */
import { Group, Matrix4 } from 'three';
import {
  disposeTree, holdModel, TryOnError, pickHand, poseToMatrix,
  type FitReport, type FrameState, type HandState, type ItemHost, type ItemInstance, type ItemPlugin, type ItemUpdate,
  type SegmentationMask, type SizeOption, type Vec2,
} from '../../plugin.js';
import { watchAdvice, wristFromTape, wristFromWidth, wristPrior, type WristEstimate } from './fit.js';
import { buildWatch, buildWristOccluder } from './geometry.js';
import { landmarkPlacement, placeWatch, type WatchPlacement } from './placement.js';
import { binarize, crossSectionWidth, handBaseEnd, pathTangent, pickTryOnPoint, skeletonize, walkSkeleton } from './skeleton.js';
import { validateWatch, type WatchProduct, type WatchSize } from './spec.js';

export type { WatchProduct, WatchSize, WatchCase, WatchStrap, WatchModel, WatchFit, StrapRange, WatchHand, CaseShape, StrapMaterial } from './spec.js';
export { validateWatch, MAX_CASE_DIAMETER_MM, STRAP_RANGE_MM } from './spec.js';
export * from './fit.js';
export * from './placement.js';
export * from './skeleton.js';
export { buildWatch, buildWristOccluder } from './geometry.js';
export type { WatchLayout } from './geometry.js';

/**
 * The watch's fit measures (`tryon-fit` detail `measures`), mm unless named: the wrist's width seen in the
 * mask at the try-on point, its breadth and circumference (measured, tape or the population's), the
 * selected strap's range, the room left at each end, the case diameter over the wrist's breadth (a ratio),
 * the lugs' overhang, and whether the circumference came from a tape (1) or the camera (0).
 */
export type WatchMeasure =
  | 'wristWidth' | 'wristBreadth' | 'wristCircumference' | 'strapMin' | 'strapMax' | 'toTightest' | 'toLoosest'
  | 'caseToBreadth' | 'lugOverhang' | 'tapeMeasured';

/** The skeleton's region of interest is cut to at most this many pixels a side (thinning's cost). */
export const ROI_MAX_PX = 256;
/**
 * The silhouette widths a wrist can have, mm: from a slim wrist side on (its thickness, about 35 mm) to a
 * broad one face on (its breadth, about 70 mm), with room for the mask's edges. Outside them the mask
 * holds more than the wrist (a sleeve, the other arm) or the depth is wrong, and the width is not used.
 */
export const MIN_WRIST_WIDTH_MM = 28;
export const MAX_WRIST_WIDTH_MM = 90;
/** How far up the arm from the first skeleton point past the hand the wrist's narrowest width is looked for, in palm lengths (landmark 0 to 9). */
const BASE_SEARCH_PALMS = 0.8;
/** Per-frame wrist estimates kept for the median (about half a second). */
const WRIST_WINDOW = 15;

/** What one frame's skeleton gives: the try-on point (image px), the arm's direction there, the mask's width. */
export interface SkeletonReading {
  point: Vec2;
  tangent: Vec2;
  placement: WatchPlacement;
  /** The mask's width across the arm at the point, image px (null when an edge was not found). */
  widthPx: number | null;
}

const HALF_TURN_Z = new Matrix4().makeRotationZ(Math.PI);

/**
 * The paper's 2D try-on point on one frame: the mask's region around the wrist (at most ROI_MAX_PX a side,
 * sampled down if larger), thinned, walked from landmark 0; the first skeleton point away from the hand,
 * then on along that branch until it lies `offsetMm` up the forearm in 3D. Null when the mask has no arm
 * there (a sleeve edge, the arm out of the image, a hand over the other arm).
 */
export function readSkeleton(mask: SegmentationMask, hand: HandState, frame: Pick<FrameState, 'intrinsics' | 'imageSize'>, offsetMm: number): SkeletonReading | null {
  if (!hand.joints) return null;
  const sx = mask.width / frame.imageSize.width;
  const sy = mask.height / frame.imageSize.height;
  // Pixel centres at integers in both (docs/viewer.md): image px u is mask px (u + 0.5) sx - 0.5.
  const toMaskPx = (p: Vec2): Vec2 => ({ x: (p.x + 0.5) * sx - 0.5, y: (p.y + 0.5) * sy - 0.5 });
  const toImagePx = (p: Vec2): Vec2 => ({ x: (p.x + 0.5) / sx - 0.5, y: (p.y + 0.5) / sy - 0.5 });
  const lm = hand.landmarks.map(toMaskPx);
  const w = lm[0]!, m9 = lm[9]!;
  const palm = Math.hypot(m9.x - w.x, m9.y - w.y);
  if (!(palm >= 4)) return null;
  // The region: centred 1.2 palm lengths up the arm from the wrist, 3.2 palm lengths a side (the start
  // lies inside it, the forearm runs out of it).
  const ax = (w.x - m9.x) / palm, ay = (w.y - m9.y) / palm;
  const half = 1.6 * palm;
  const x0 = Math.round(w.x + ax * 1.2 * palm - half), y0 = Math.round(w.y + ay * 1.2 * palm - half);
  const side = Math.round(2 * half);
  const f = Math.min(1, ROI_MAX_PX / side);
  // The ROI as 0/1, sampled down to n x n (at most ROI_MAX_PX), unclipped: outside the mask reads 0.
  const { data: bin, width: n } = binarize(mask, { x: x0, y: y0, width: side, height: side }, 128, f);
  // Thinning works in place: keep the silhouette for the widths along the arm.
  const solid = bin.slice();
  const skel = skeletonize(bin, n, n);
  // Grid pixel i samples mask pixel floor(x0 + (i + 0.5) / f): at f = 1, mask pixel x0 + i.
  const toGrid = (p: Vec2): Vec2 => ({ x: (p.x - x0 + 0.5) * f - 0.5, y: (p.y - y0 + 0.5) * f - 0.5 });
  const toMask = (p: Vec2): Vec2 => ({ x: x0 + (p.x + 0.5) / f - 0.5, y: y0 + (p.y + 0.5) / f - 0.5 });
  const grid = lm.map(toGrid);
  const walk = walkSkeleton({ data: skel, width: n, height: n, x: 0, y: 0 }, grid[0]!, { searchRadius: 0.6 * palm * f, minBranchLength: Math.max(3, 0.15 * palm * f) });
  if (!walk) return null;
  const first = pickTryOnPoint(walk.paths, grid, { minDistance: 0.2 * palm * f });
  if (!first) return null;
  const path = first.path;
  const k = frame.intrinsics;
  // Not on the heel of the hand: the watch goes no nearer the hand than where the silhouette has narrowed to
  // the wrist (`handBaseEnd`), whatever the offset from landmark 0 says.
  const wristStart = handBaseEnd({ data: solid, width: n, height: n }, path, first.index, {
    searchLength: BASE_SEARCH_PALMS * palm * f,
    tangentWindow: Math.max(4, Math.round(0.25 * palm * f)),
    maxHalfWidth: 1.5 * palm * f,
  });
  // On along the branch to the offset, measured in 3D on the lifted axis (the 2D length shrinks when the
  // arm points towards the camera).
  let chosen: SkeletonReading | null = null;
  for (let i = first.index; i < path.length; i++) {
    const t = pathTangent(path, i, Math.max(4, Math.round(0.25 * palm * f)));
    if (!(Math.hypot(t.x, t.y) > 0)) continue;
    const point = toImagePx(toMask(path[i]!));
    const tangent = { x: t.x / sx, y: t.y / sy };
    const tl = Math.hypot(tangent.x, tangent.y);
    tangent.x /= tl;
    tangent.y /= tl;
    const placement = placeWatch(hand.joints, hand.handedness, k, point, tangent);
    chosen = { point, tangent, placement, widthPx: null };
    if (placement.distance >= offsetMm && i >= wristStart) break;
  }
  if (!chosen || chosen.placement.distance < 0.5 * offsetMm) return null;
  // The width across the arm at the point, from the mask's confidences (sub-pixel), in image px; the
  // point then moves to the middle between the edges (the skeleton runs a pixel or two off the centre).
  const section = crossSectionWidth(mask, toMaskPx(chosen.point), { x: chosen.tangent.x * sx, y: chosen.tangent.y * sy }, { threshold: 128, maxHalfWidth: 1.5 * palm });
  if (section) {
    const centre = toImagePx(section.center);
    const across = { x: (section.b.x - section.a.x) / sx, y: (section.b.y - section.a.y) / sy };
    chosen = {
      point: centre,
      tangent: chosen.tangent,
      placement: placeWatch(hand.joints, hand.handedness, k, centre, chosen.tangent),
      widthPx: Math.hypot(across.x, across.y),
    };
  }
  return chosen;
}

const median = (a: readonly number[]): number => {
  const s = [...a].sort((x, y) => x - y);
  const h = s.length >> 1;
  return s.length % 2 ? s[h]! : (s[h - 1]! + s[h]!) / 2;
};

class WatchInstance implements ItemInstance {
  readonly group = new Group();
  private watch: Group | null = null;
  private model: Group | null = null;
  private size: WatchSize;
  /** The wrist the watch's strap was built for (rebuilt when the measurement moves by more than 2 mm). */
  private builtFor: { breadth: number; thickness: number } | null = null;
  private readonly occluder = buildWristOccluder();
  private readonly estimates: WristEstimate[] = [];
  private readonly widths: number[] = [];
  private readonly s = new Matrix4();
  /** The tracked hand the estimates are of: another hand (or a new photo's) starts them afresh. */
  private handId: number | null = null;
  /** The last frame's reading (for scripts and tests). */
  last: { placement: WatchPlacement; reading: SkeletonReading | null; wrist: WristEstimate } | null = null;

  constructor(private readonly product: WatchProduct, private readonly host: ItemHost) {
    this.group.name = `tryon-watch-${product.id}`;
    this.group.matrixAutoUpdate = false;
    this.size = product.sizes.find((s) => s.id === product.defaultSize) ?? product.sizes[0]!;
    this.occluder.visible = false;
    host.occluders.add(this.occluder);
  }

  async setSize(sizeId: string): Promise<void> {
    const size = this.product.sizes.find((s) => s.id === sizeId);
    if (!size) throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${this.product.sizes.map((s) => `"${s.id}"`).join(', ')}.`);
    if (this.product.model && !this.model) this.model = await this.host.loadGltf(this.host.resolveAsset(this.product.model.url));
    this.size = size;
    this.rebuild(this.builtFor ?? wristPrior());
  }

  /** Builds the watch for the size and a wrist: the parametric one hugs the wrist's ellipse. */
  private rebuild(wrist: { breadth: number; thickness: number }): void {
    const next = this.model
      // Centred on the wrist with its case back (lowest z) on it; its modelled case diameter (in the model's
      // units) becomes the size's (mm). The units only validate the spec.
      ? holdModel(this.model.clone(true), 'watch', this.size.caseDiameter / this.product.model!.caseDiameter, 'back')
      : buildWatch({ ...this.product.case, diameter: this.size.caseDiameter }, this.product.strap, wrist);
    if (this.watch) {
      this.group.remove(this.watch);
      if (!this.model) disposeTree(this.watch);
    }
    this.watch = next;
    this.builtFor = { breadth: wrist.breadth, thickness: wrist.thickness };
    this.group.add(next);
  }

  private wrist(frame: FrameState, placement: WatchPlacement, reading: SkeletonReading | null, hand: HandState): WristEstimate {
    const tape = frame.measurements?.wristCircumference;
    if (tape !== undefined) return wristFromTape(tape);
    if (reading?.widthPx && placement.centre.z > 0) {
      const k = frame.intrinsics;
      const width = (reading.widthPx * placement.centre.z) / k.fx;
      // The hand's metric scale sets the depth (so the mm); the mask's edges add about a pixel each.
      const edge = (Math.SQRT2 * placement.centre.z) / k.fx * (frame.imageSize.width / (frame.segmentation?.width ?? frame.imageSize.width));
      const sigma = Math.hypot(width * hand.scale.expectedError, edge);
      // A width no wrist has (a sleeve in the mask, the other arm crossing, a wrong depth) is not used.
      if (width >= MIN_WRIST_WIDTH_MM && width <= MAX_WRIST_WIDTH_MM && Number.isFinite(placement.rollCos)) {
        this.widths.push(width);
        this.estimates.push(wristFromWidth({ apparentWidth: width, sigma, rollCos: placement.rollCos }));
        if (this.estimates.length > WRIST_WINDOW) {
          this.estimates.shift();
          this.widths.shift();
        }
      }
    }
    if (!this.estimates.length) return wristPrior();
    const e = this.estimates;
    return {
      breadth: median(e.map((x) => x.breadth)),
      thickness: median(e.map((x) => x.thickness)),
      circumference: median(e.map((x) => x.circumference)),
      uncertainty: median(e.map((x) => x.uncertainty)),
      breadthUncertainty: median(e.map((x) => x.breadthUncertainty)),
      source: 'measured',
    };
  }

  update(frame: FrameState): ItemUpdate {
    const hand = pickHand(frame.hands, this.product.hand);
    if (!hand || !hand.joints || !this.watch) {
      this.occluder.visible = false;
      this.last = null;
      return { matrix: null };
    }
    if (hand.id !== this.handId) {
      this.handId = hand.id;
      this.estimates.length = 0;
      this.widths.length = 0;
    }
    const reading = frame.segmentation ? readSkeleton(frame.segmentation, hand, frame, this.product.fit.offset) : null;
    const placement = reading?.placement ?? landmarkPlacement(hand.joints, hand.handedness, this.product.fit.offset);
    const wrist = this.wrist(frame, placement, reading, hand);
    this.last = { placement, reading, wrist };
    if (!this.model && this.builtFor && Math.abs(wrist.breadth - this.builtFor.breadth) > 2) this.rebuild(wrist);
    // A watch reads upright to its wearer: on the right wrist the crown (3 o'clock, the model's +y) points
    // to the elbow, so the watch turns half a turn about its face's normal.
    const matrix = poseToMatrix(placement.pose);
    if (hand.handedness === 'Right') matrix.multiply(HALF_TURN_Z);
    // The wrist under the strap, just inside the strap's inner surface: it hides the strap's far side.
    const built = this.builtFor ?? wrist;
    this.s.makeScale(built.breadth / 2 - 0.6, this.product.case.lugWidth + 40, built.thickness / 2 - 0.6);
    this.occluder.matrix.multiplyMatrices(matrix, this.s);
    this.occluder.matrixWorldNeedsUpdate = true;
    this.occluder.visible = true;
    const tape = frame.measurements?.wristCircumference !== undefined;
    const a = watchAdvice({ ...wrist, ...(tape ? {} : { scaleSource: hand.scale.source }) }, this.size, this.product.sizes);
    // wristWidth is absent while the mask gives no width (a tape, the landmarks alone).
    const fit: FitReport<Exclude<WatchMeasure, 'wristWidth'>> | FitReport<WatchMeasure> = {
      fit: a.fit,
      advice: a.advice,
      recommendedSize: a.recommendedSize,
      measures: {
        ...(this.widths.length && !tape ? { wristWidth: median(this.widths) } : {}),
        wristBreadth: wrist.breadth,
        wristCircumference: wrist.circumference,
        strapMin: this.size.strap.min,
        strapMax: this.size.strap.max,
        toTightest: a.toTightest,
        toLoosest: a.toLoosest,
        caseToBreadth: a.caseToBreadth,
        lugOverhang: a.lugOverhang,
        tapeMeasured: tape ? 1 : 0,
      },
      uncertainty: { wristCircumference: wrist.uncertainty, wristBreadth: wrist.breadthUncertainty },
    };
    return { matrix, fit };
  }

  dispose(): void {
    this.host.occluders.remove(this.occluder);
    disposeTree(this.occluder);
    if (this.watch && !this.model) disposeTree(this.watch);
    if (this.model) disposeTree(this.model);
  }
}

const watch: ItemPlugin<WatchProduct> = {
  type: 'watch',
  validate: (spec, onWarning) => validateWatch(spec, onWarning),
  // Both hands are tracked when the spec names one, so that the named wrist is found with the other in
  // view. The mask is optional: without it the watch is placed from the landmarks alone.
  needs: (product) => ({ hands: product.hand === 'any' ? 1 : 2, segmentation: true, optional: ['segmentation'] }),
  sizes(product): SizeOption[] {
    return product.sizes.map((s) => ({ id: s.id, label: s.label, description: `${s.caseDiameter} mm case · wrists ${s.strap.min}-${s.strap.max} mm round` }));
  },
  create(product, host) {
    return new WatchInstance(product, host);
  },
};

export default watch;
