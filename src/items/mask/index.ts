/**
 * The face mask item plugin (`truesize-tryon/items/mask`): a cloth or surgical face mask over the nose, mouth
 * and chin, from the nasal bridge below the eyes to under the chin and across the cheeks, fitted to the
 * tracked face mesh and deforming with it (docs/items/mask.md). Built in: loaded lazily when a product with
 * `"type": "mask"` is mounted.
 */
import { BufferAttribute, BufferGeometry, Group, Matrix4, Mesh, type MeshStandardMaterial, type Texture } from 'three';
import {
  TryOnError, canonicalFace, faceTriangles,
  type FitReport, type FrameState, type ItemHost, type ItemInstance, type ItemPlugin, type ItemUpdate, type SizeOption,
} from '../../plugin.js';
import { MaskDeformer } from './deform.js';
import { coveredHalfArc, faceWidthRelativeError, maskFitAdvice, measureFaceWidth, type MaskMeasure } from './fit.js';
import { createMaskMaterial, fabricTexture, loadMaskTexture } from './material.js';
import { maskTopology } from './region.js';
import { CANONICAL_FACE_BREADTH, sizeDescription, validateMask, type MaskProduct, type MaskSize } from './spec.js';

export type { MaskProduct, MaskSize, MaskMaterial, MaskFit, MaskPattern, MaskStandardSize } from './spec.js';
export { validateMask, STANDARD_MASK_WIDTHS, WIDTH_PER_FACE_BREADTH, CANONICAL_FACE_BREADTH, MASK_WIDTH_RANGE, standardSize } from './spec.js';
export { maskTopology, sectionArc, topEdgeY, faceUVs, MASK_TOP_EDGE, CHIN_WRAP_DIRECTION } from './region.js';
export type { MaskTopology, RegionOptions } from './region.js';
export { MaskDeformer, vertexNormals } from './deform.js';
export { measureFaceWidth, faceWidthRelativeError, fittingWidth, coveredHalfArc, maskFitAdvice, yawDeg, MASK_FIT_TOLERANCE, MAX_MEASURE_YAW_DEG, PRIOR_FOCAL_LOG_SD } from './fit.js';
export type { MaskMeasure, MaskFitAdvice } from './fit.js';
export { fabricShade, fabricTexture } from './material.js';

/** Frames of face breadth the cut of the sides follows (a running median: landmarks jitter). */
const BREADTH_WINDOW = 15;
/** The sides are re-cut when the covered half arc moves by more than this (canonical mm). */
const RECUT_STEP = 2;

/** OpenCV camera frame (y down, z forward) to the scene (y up, -z forward): the mask's vertices are camera mm. */
const CAMERA_TO_SCENE = new Matrix4().makeScale(1, -1, -1);

class MaskInstance implements ItemInstance {
  readonly group = new Group();
  private size: MaskSize;
  private readonly mesh: Mesh<BufferGeometry, MeshStandardMaterial>;
  private deformer: MaskDeformer | null = null;
  private readonly breadths: number[] = [];
  private readonly sorted: number[] = [];
  private faceWidth = CANONICAL_FACE_BREADTH;

  constructor(
    private readonly product: MaskProduct,
    private readonly triangles: Uint16Array,
    private readonly texture: Texture,
  ) {
    this.group.name = `tryon-mask-${product.id}`;
    this.group.matrixAutoUpdate = false;
    this.size = product.sizes[0]!;
    this.mesh = new Mesh(new BufferGeometry(), createMaskMaterial(product.material, texture));
    this.mesh.name = 'mask';
    // Its vertices move every frame: no stale bounding sphere culls it.
    this.mesh.frustumCulled = false;
    this.group.add(this.mesh);
  }

  setSize(sizeId: string): Promise<void> {
    const size = this.product.sizes.find((s) => s.id === sizeId);
    if (!size) throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${this.product.sizes.map((s) => `"${s.id}"`).join(', ')}.`);
    this.size = size;
    this.cut(true);
    return Promise.resolve();
  }

  /** (Re)builds the mesh for the size on the face breadth in force, when the covered arc moved enough. */
  private cut(force: boolean): void {
    const halfArc = coveredHalfArc(this.size.width, this.faceWidth);
    if (!force && this.deformer && Math.abs(this.deformer.topology.halfArc - halfArc) <= RECUT_STEP) return;
    const fit = this.product.fit;
    const topology = maskTopology(canonicalFace(), this.triangles, { halfArc, standoff: fit.standoff, chinWrap: fit.chinWrap });
    const deformer = new MaskDeformer(topology);
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(deformer.positions, 3));
    geometry.setAttribute('normal', new BufferAttribute(deformer.normals, 3));
    geometry.setAttribute('uv', new BufferAttribute(topology.uv, 2));
    geometry.setIndex(new BufferAttribute(topology.index, 1));
    this.mesh.geometry.dispose();
    this.mesh.geometry = geometry;
    this.deformer = deformer;
  }

  /** The running median of the face breadth. */
  private observeBreadth(width: number): void {
    this.breadths.push(width);
    if (this.breadths.length > BREADTH_WINDOW) this.breadths.shift();
    this.sorted.length = 0;
    for (const b of this.breadths) this.sorted.push(b);
    this.sorted.sort((x, y) => x - y);
    this.faceWidth = this.sorted[this.sorted.length >> 1]!;
  }

  update(frame: FrameState): ItemUpdate {
    const face = frame.face;
    if (!face) return { matrix: null };
    const width = measureFaceWidth(face, frame.intrinsics);
    if (width !== null && width > 0) {
      this.observeBreadth(width);
      this.cut(false);
    }
    const deformer = this.deformer!;
    deformer.update(face, frame.intrinsics, this.product.fit.standoff);
    const geometry = this.mesh.geometry;
    geometry.attributes.position!.needsUpdate = true;
    geometry.attributes.normal!.needsUpdate = true;
    const update: ItemUpdate = { matrix: CAMERA_TO_SCENE };
    if (width !== null && width > 0) {
      const rel = faceWidthRelativeError(frame, face);
      const advice = maskFitAdvice(this.faceWidth, rel, this.size, this.product.sizes);
      const report: FitReport<MaskMeasure> = {
        fit: advice.fit,
        advice: advice.advice,
        recommendedSize: advice.recommendedSize,
        measures: { faceWidth: width, fittingWidth: width * (advice.fittingWidth / advice.faceWidth), maskWidth: this.size.width, maskMinusFitting: this.size.width - width * (advice.fittingWidth / advice.faceWidth) },
        uncertainty: { faceWidth: width * rel, fittingWidth: advice.uncertainty },
      };
      update.fit = report;
    }
    return update;
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    this.mesh.material.dispose();
    this.texture.dispose();
  }
}

const mask: ItemPlugin<MaskProduct> = {
  type: 'mask',
  validate: validateMask,
  needs: () => ({ face: true }),
  sizes(product): SizeOption[] {
    return product.sizes.map((s) => ({ id: s.id, label: s.label, description: sizeDescription(s) }));
  },
  async create(product: MaskProduct, host: ItemHost) {
    const [triangles, texture] = await Promise.all([
      faceTriangles(),
      product.material.texture ? loadMaskTexture(host.resolveAsset(product.material.texture)) : Promise.resolve(fabricTexture(product.material.pattern)),
    ]);
    // The host sets the size (ItemInstance.setSize) before the first frame.
    return new MaskInstance(product, triangles, texture);
  },
};

export default mask;
