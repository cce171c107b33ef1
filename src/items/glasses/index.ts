/**
 * The glasses item plugin: `import glasses from 'truesize-tryon/glasses'`. Built in: the viewer loads this
 * module lazily when a product with `"type": "glasses"` is mounted.
 */
import { Box3, Group, Vector3, type Object3D } from 'three';
import type { ItemContext, ItemInstance, ItemPlugin, ItemUpdate, SizeOption } from '../contract.js';
import { poseToMatrix } from '../pose.js';
import { buildFrame, type GlassesMeshes } from './frame-geometry.js';
import { glassesFitReport, placeGlasses } from './fit.js';
import { sizeDescription, validateGlasses, type GlassesProduct, type GlassesSize } from './spec.js';
import { TryOnError } from '../../core/errors.js';
import type { FrameState } from '../../core/frame-state.js';

export type { GlassesProduct, GlassesSize, GlassesFrameStyle, GlassesModel, GlassesFit, LensShape } from './spec.js';
export { validateGlasses } from './spec.js';
export { placeGlasses, measureFace, glassesFitReport } from './fit.js';
export { buildFrame, lensOutline } from './frame-geometry.js';

function disposeTree(root: Object3D): void {
  root.traverse((o) => {
    const mesh = o as { geometry?: { dispose(): void }; material?: { dispose(): void } | { dispose(): void }[] };
    mesh.geometry?.dispose();
    for (const m of Array.isArray(mesh.material) ? mesh.material : mesh.material ? [mesh.material] : []) m.dispose();
  });
}

/**
 * A glTF frame scaled to a size: the model is centred on its bounding box in x and y with its front at
 * z = 0 (glTF convention: +y up, front towards +z), then scaled so its width equals the size's frameWidth.
 */
function fitModel(scene: Group, product: GlassesProduct, size: GlassesSize): GlassesMeshes {
  const group = new Group();
  const holder = new Group();
  holder.add(scene);
  const box = new Box3().setFromObject(scene);
  const centre = box.getCenter(new Vector3());
  scene.position.set(-centre.x, -centre.y, -box.max.z);
  const scale = size.frameWidth / product.model!.referenceWidth;
  holder.scale.setScalar(scale);
  group.add(holder);
  // A glTF has no temple pivots the SDK knows about: splaying is a no-op.
  return { group, rightTemple: new Group(), leftTemple: new Group(), templeStraight: size.templeLength * 0.72 };
}

class GlassesInstance implements ItemInstance {
  readonly group = new Group();
  private meshes: GlassesMeshes | null = null;
  private size: GlassesSize;
  private model: Group | null = null;

  constructor(private readonly product: GlassesProduct, private readonly context: ItemContext) {
    this.group.name = `tryon-glasses-${product.id}`;
    this.group.matrixAutoUpdate = false;
    this.size = product.sizes[0]!;
  }

  async setSize(sizeId: string): Promise<void> {
    const size = this.product.sizes.find((s) => s.id === sizeId);
    if (!size) throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${this.product.sizes.map((s) => `"${s.id}"`).join(', ')}.`);
    let meshes: GlassesMeshes;
    if (this.product.model) {
      if (!this.model) this.model = await this.context.loadGltf(this.context.resolveAsset(this.product.model.url));
      meshes = fitModel(this.model.clone(true), this.product, size);
    } else {
      meshes = buildFrame(size, this.product.frame);
    }
    if (this.meshes) {
      this.group.remove(this.meshes.group);
      if (!this.product.model) disposeTree(this.meshes.group);
    }
    this.meshes = meshes;
    this.size = size;
    this.group.add(meshes.group);
  }

  update(frame: FrameState): ItemUpdate {
    if (!frame.face || !this.meshes) return { matrix: null };
    const placement = placeGlasses(frame.face, this.size, this.product.fit, this.meshes.templeStraight);
    // Splay opens the temples outwards: a positive yaw swings the wearer's right temple (x < 0, pointing
    // down -z) towards -x, and the left one mirrors it.
    this.meshes.rightTemple.rotation.y = placement.templeSplay;
    this.meshes.leftTemple.rotation.y = -placement.templeSplay;
    const fit = glassesFitReport(frame, this.size);
    const update: ItemUpdate = { matrix: poseToMatrix(placement.pose) };
    if (fit) update.fit = { ...fit };
    return update;
  }

  dispose(): void {
    disposeTree(this.group);
    if (this.model) disposeTree(this.model);
  }
}

const glasses: ItemPlugin<GlassesProduct> = {
  type: 'glasses',
  trackers: ['face'],
  validate: validateGlasses,
  sizes(product): SizeOption[] {
    return product.sizes.map((s) => ({ id: s.id, label: s.label, description: `${sizeDescription(s)} · ${s.frameWidth} mm wide` }));
  },
  create(product, context) {
    return new GlassesInstance(product, context);
  },
};

export default glasses;
