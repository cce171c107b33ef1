/**
 * The earrings item plugin (`"type": "earrings"`): studs on the ear lobes, drops and hoops hanging from
 * them, swinging with a physics rig (bones, rigid bodies, 6-DOF spring constraints) in the world the host
 * lends (`host.physics()`, ammo.js, loaded only when a rigged earring is mounted). docs/items/earrings.md.
 */
import { Group, Matrix4, Quaternion, Vector3, type Object3D } from 'three';
import {
  disposeTree, TryOnError, isTryOnError,
  type FrameState, type ItemHost, type ItemInstance, type ItemPlugin, type ItemUpdate, type PhysicsWorld, type SizeOption,
} from '../../plugin.js';
import { earringFrame } from './anchor.js';
import { buildSide, type SideMeshes } from './geometry.js';
import { layoutRig, RigSimulation, type RigFault, type RigLayout } from './rig.js';
import { rigFor, validateEarrings, type EarSide, type EarringDesign, type EarringSize, type EarringsProduct } from './spec.js';

export type {
  AxisLimit, EarSide, EarringDesign, EarringModel, EarringRig, EarringSize, EarringStyle, EarringsProduct, RigBody, RigBodyKind, RigBone, RigConstraint, RigShape,
} from './spec.js';
export { boneOrigins, defaultRig, parseRig, rigFor, validateEarrings } from './spec.js';
export { earringFrame, lobeLocal, piercingCamera } from './anchor.js';
export { layoutRig, RigSimulation } from './rig.js';
export type { RigFault, RigLayout } from './rig.js';

/** Longest the lobe takes to move from one tracked pose to the next, s (a slower tracker: the lobe waits there). */
const MAX_INTERPOLATION = 0.25;

interface Side {
  side: EarSide;
  design: EarringDesign;
  mirrored: boolean;
  layout: RigLayout | null;
  meshes: SideMeshes;
  sim: RigSimulation | null;
  /** The lobe's interpolation between tracker frames: from `from` to `to` over `duration` s of steps. */
  from: Matrix4;
  to: Matrix4;
  current: Matrix4;
  progress: number;
  duration: number;
  /** Whether a lobe pose is known (a face was tracked since the last loss). */
  tracked: boolean;
}

const pa = new Vector3(), pb = new Vector3(), qa = new Quaternion(), qb = new Quaternion(), unit = new Vector3(1, 1, 1), scaleTmp = new Vector3();

function interpolate(from: Matrix4, to: Matrix4, t: number, out: Matrix4): Matrix4 {
  from.decompose(pa, qa, scaleTmp);
  to.decompose(pb, qb, scaleTmp);
  pa.lerp(pb, t);
  qa.slerp(qb, t);
  return out.compose(pa, qa, unit);
}

/** An earring pair or single earring on the tracked face. */
export class EarringsInstance implements ItemInstance {
  readonly group = new Group();
  private sides: Side[] = [];
  private world: PhysicsWorld | null = null;
  private physicsError: TryOnError | null = null;
  /** An error for the host to report, thrown once from `step` (the host emits it as `tryon-error`). */
  private report: TryOnError | null = null;
  private warnedFault = false;
  private lastTime = -Infinity;
  private model: Object3D | null = null;
  private building = 0;
  /** How many times a rig went NaN or ran away and was reset (docs: reported once, by console.warn). */
  faults = 0;

  constructor(private readonly product: EarringsProduct, private readonly host: ItemHost) {
    this.group.name = `tryon-earrings-${product.id}`;
    this.group.matrixAutoUpdate = false;
  }

  /** The physics world the rigs run in, once one was needed and loaded (null for studs or after a failed load). */
  get physicsWorld(): PhysicsWorld | null {
    return this.world;
  }

  /** The rigs being simulated now, per ear (for tests and tools). */
  get rigs(): { side: EarSide; layout: RigLayout; simulated: boolean }[] {
    return this.sides.filter((s) => s.layout).map((s) => ({ side: s.side, layout: s.layout!, simulated: !!s.sim }));
  }

  async setSize(sizeId: string): Promise<void> {
    const size = this.product.sizes.find((s) => s.id === sizeId);
    if (!size) throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${this.product.sizes.map((s) => `"${s.id}"`).join(', ')}.`);
    const token = ++this.building;
    const worn: EarSide[] = this.product.wear === 'pair' ? ['left', 'right'] : [this.product.wear];
    const plans = worn.map((side) => {
      const design = side === 'left' ? this.product.left : this.product.right;
      const mirrored = side === 'right' && !this.product.rightGiven;
      const rig = rigFor(design, size);
      const k = rig?.length ? size.dropLength / rig.length : 1;
      return { side, design, mirrored, layout: rig ? layoutRig(rig, side, k, mirrored) : null };
    });
    const needsModel = plans.some((p) => p.design.model);
    if (needsModel && !this.model) {
      const url = plans.find((p) => p.design.model)!.design.model!.url;
      this.model = await this.host.loadGltf(this.host.resolveAsset(url));
    }
    const simulated = plans.some((p) => p.layout?.bodies.some((b) => b.kind !== 'bone'));
    if (simulated && !this.world && !this.physicsError) {
      try {
        this.world = await this.host.physics();
      } catch (error) {
        // The earrings still show, hanging still; the host hears of it once (step throws it).
        this.physicsError = isTryOnError(error) && error.code === 'asset-load-failed' ? error
          : new TryOnError('asset-load-failed', `The physics engine for the earrings "${this.product.id}" could not load: they hang still.`, { cause: error });
        this.report = this.physicsError;
        console.warn(`truesize-tryon: earrings "${this.product.id}" hang still: the physics engine did not load (${this.physicsError.message})`);
      }
    }
    if (token !== this.building) return; // a later setSize superseded this one
    const previous = this.sides;
    this.clearSides();
    this.sides = plans.map((p) => {
      const meshes = buildSide(p.side, size, p.design, p.layout, p.mirrored, p.design.model && this.model ? this.model.clone(true) : null);
      this.group.add(meshes.root);
      const old = previous.find((s) => s.side === p.side);
      const s: Side = {
        ...p, meshes, sim: null,
        from: new Matrix4(), to: new Matrix4(), current: new Matrix4(), progress: 0, duration: 0, tracked: false,
      };
      if (old?.tracked) {
        // A new size on a tracked face: the new rig starts in its rest pose at the lobe.
        s.from.copy(old.to); s.to.copy(old.to); s.current.copy(old.to); s.tracked = true;
        this.start(s, old.to);
      }
      return s;
    });
  }

  /** Builds the side's rig at `lobe` (when it has simulated bodies and the engine loaded) and poses its bones at rest. */
  private start(s: Side, lobe: Matrix4): void {
    if (s.layout && this.world && s.layout.bodies.some((b) => b.kind !== 'bone')) {
      if (s.sim) s.sim.reset(lobe);
      else s.sim = new RigSimulation(this.world, s.layout, lobe);
      this.apply(s, s.sim.bonePoses);
    } else {
      this.pose(s, lobe);
    }
  }

  /** Rigid placement at `lobe`: every bone at its rest origin in the earring frame (studs, still rigs). */
  private pose(s: Side, lobe: Matrix4): void {
    if (!s.layout) {
      const g = s.meshes.bones[0]!;
      g.matrix.copy(lobe);
      g.matrixWorldNeedsUpdate = true;
      return;
    }
    s.layout.bones.forEach((b, i) => {
      const g = s.meshes.bones[i]!;
      g.matrix.copy(lobe).multiply(new Matrix4().makeTranslation(b.origin.x, b.origin.y, b.origin.z));
      g.matrixWorldNeedsUpdate = true;
    });
  }

  private apply(s: Side, poses: readonly Matrix4[]): void {
    poses.forEach((m, i) => {
      const g = s.meshes.bones[i]!;
      g.matrix.copy(m);
      g.matrixWorldNeedsUpdate = true;
    });
  }

  update(frame: FrameState): ItemUpdate {
    const face = frame.face;
    if (!face) {
      for (const s of this.sides) s.tracked = false;
      return { matrix: null };
    }
    const dt = (frame.time - this.lastTime) / 1000;
    this.lastTime = frame.time;
    for (const s of this.sides) {
      const lobe = earringFrame(face, s.side, this.product.piercing, s.to.clone());
      if (!s.tracked) {
        // Found (again): the earring starts in its rest pose along the head, no whip from where it was lost.
        s.from.copy(lobe); s.to.copy(lobe); s.current.copy(lobe);
        s.progress = 0; s.duration = 0; s.tracked = true;
        this.start(s, lobe);
        continue;
      }
      s.from.copy(s.current);
      s.to.copy(lobe);
      s.progress = 0;
      s.duration = Math.min(MAX_INTERPOLATION, Math.max(this.host.fixedStep, Number.isFinite(dt) && dt > 0 ? dt : this.host.fixedStep));
      if (!s.sim) this.pose(s, lobe);
    }
    return { matrix: new Matrix4() };
  }

  step(dt: number): void {
    const running = this.sides.filter((s) => s.sim && s.tracked);
    if (running.length && this.world) {
      for (const s of running) {
        s.progress += dt;
        const t = s.duration > 0 ? Math.min(1, s.progress / s.duration) : 1;
        interpolate(s.from, s.to, t, s.current);
        s.sim!.drive(s.current);
      }
      this.world.step(dt);
      for (const s of running) {
        const fault = s.sim!.read();
        if (fault) this.fault(s, fault);
        else this.apply(s, s.sim!.bonePoses);
      }
    }
    if (this.report) {
      const error = this.report;
      this.report = null;
      throw error;
    }
  }

  /** A rig that went NaN or ran away: rebuilt in its rest pose at the lobe, reported once (console.warn). */
  private fault(s: Side, fault: RigFault): void {
    this.faults++;
    s.sim!.reset(s.current);
    this.apply(s, s.sim!.bonePoses);
    if (!this.warnedFault) {
      this.warnedFault = true;
      console.warn(`truesize-tryon: the ${s.side} earring of "${this.product.id}" ${fault === 'nan' ? 'went NaN' : 'ran away from the ear lobe'} in the physics step and was reset to its rest pose (check the rig's masses, limits and springs; reported once).`);
    }
  }

  private clearSides(): void {
    for (const s of this.sides) {
      s.sim?.destroy();
      this.group.remove(s.meshes.root);
      // A glTF clone shares geometry and materials with the loaded model: those go with the model in dispose().
      if (!s.design.model) disposeTree(s.meshes.root);
    }
    this.sides = [];
  }

  dispose(): void {
    this.building++;
    this.clearSides();
    if (this.model) disposeTree(this.model);
    this.model = null;
    this.world = null;
  }
}

function sizeText(s: EarringSize): string {
  return `${s.dropLength} mm drop · ${s.width} mm wide`;
}

const earrings: ItemPlugin<EarringsProduct> = {
  type: 'earrings',
  validate: validateEarrings,
  // The lobes are found on the image: the head model's lobe misses real ones by 7-18 mm.
  needs: () => ({ face: true, earLobes: true }),
  sizes(product): SizeOption[] {
    return product.sizes.map((s) => ({ id: s.id, label: s.label, description: sizeText(s) }));
  },
  create(product, host) {
    return new EarringsInstance(product, host);
  },
};

export default earrings;
