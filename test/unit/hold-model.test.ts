/**
 * glTF models held at their product's size: the shared `holdModel` (centre or back anchor, uniform scale from
 * the model's units to mm), and the ring's and the watch's glTF paths through their plugins with a loader that
 * hands back a model built here in metres (a 0.04 m watch case, a ring of 0.01651 m inner diameter).
 */
import { describe, expect, it } from '@jest/globals';
import { Box3, BoxGeometry, CylinderGeometry, Group, Mesh, MeshBasicMaterial, TorusGeometry, Vector3 } from 'three';
import { holdModel } from '../../src/render/hold-model.js';
import ringPlugin from '../../src/items/ring/index.js';
import watchPlugin from '../../src/items/watch/index.js';
import type { ItemHost } from '../../src/items/contract.js';

const size = (o: Parameters<Box3['setFromObject']>[0]) => new Box3().setFromObject(o).getSize(new Vector3());

function hostWith(model: Group): ItemHost {
  return {
    signal: new AbortController().signal,
    resolveAsset: (u: string) => u,
    loadGltf: async () => model,
    occluders: { head: { enabled: false }, hands: { enabled: false }, add() {}, remove() {} },
    physics: async () => { throw new Error('no physics'); },
    fixedStep: 1 / 60,
  } as unknown as ItemHost;
}

describe('holdModel', () => {
  it('centres the model on its bounding box and scales it from its units to mm', () => {
    const mesh = new Mesh(new BoxGeometry(0.04, 0.02, 0.01), new MeshBasicMaterial());
    mesh.position.set(1, 2, 3);
    const held = holdModel(mesh, 'thing', 1000);
    held.updateMatrixWorld(true);
    const box = new Box3().setFromObject(held);
    expect(held.name).toBe('thing');
    expect(box.getSize(new Vector3()).toArray().map((v) => +v.toFixed(4))).toEqual([40, 20, 10]);
    expect(box.getCenter(new Vector3()).toArray().map((v) => Math.abs(+v.toFixed(4)))).toEqual([0, 0, 0]);
  });
  it("with anchor 'back' puts the model's lowest z at the origin", () => {
    const held = holdModel(new Mesh(new BoxGeometry(0.04, 0.02, 0.01), new MeshBasicMaterial()), 'watch', 1000, 'back');
    held.updateMatrixWorld(true);
    const box = new Box3().setFromObject(held);
    expect(box.min.z).toBeCloseTo(0, 5);
    expect(box.max.z).toBeCloseTo(10, 5);
  });
});

describe('glTF items at their size (a model in metres)', () => {
  it('a watch modelled 0.04 m across is drawn at each size\'s case diameter in mm', async () => {
    const model = new Group();
    model.add(new Mesh(new CylinderGeometry(0.02, 0.02, 0.01, 48).rotateX(Math.PI / 2), new MeshBasicMaterial()));
    const product = watchPlugin.validate({
      type: 'watch', id: 'w', units: 'mm',
      sizes: [{ id: '36', strap: { min: 140, max: 180 }, caseDiameter: 36 }, { id: '42', strap: { min: 150, max: 200 }, caseDiameter: 42 }],
      case: { diameter: 40 }, model: { url: 'watch.glb', units: 'm', caseDiameter: 0.04 },
    }, () => {});
    const instance = await watchPlugin.create(product, hostWith(model));
    for (const [id, mm] of [['36', 36], ['42', 42]] as const) {
      await instance.setSize(id);
      const held = instance.group.getObjectByName('watch')!;
      held.updateMatrixWorld(true);
      const s = size(held);
      expect(s.x).toBeCloseTo(mm, 3);
      expect(s.y).toBeCloseTo(mm, 3);
    }
    instance.dispose();
  });
  it('a ring of 0.01651 m inner diameter is drawn at each size\'s inner diameter in mm', async () => {
    const model = new Group();
    // A torus: inner diameter 2 (R - r) = 0.01651 m with a 0.0008 m tube, its axis along y as the spec says.
    const r = 0.0008, R = 0.01651 / 2 + r;
    model.add(new Mesh(new TorusGeometry(R, r, 12, 64).rotateX(Math.PI / 2), new MeshBasicMaterial()));
    const product = ringPlugin.validate({
      type: 'ring', id: 'r', sizes: [{ id: 'us-6', size: 6 }, { id: 'us-9', size: 9 }],
      model: { url: 'ring.glb', units: 'm', innerDiameter: 0.01651 },
    }, () => {});
    const instance = await ringPlugin.create(product, hostWith(model));
    for (const [id, inner] of [['us-6', 11.63 + 0.8128 * 6], ['us-9', 11.63 + 0.8128 * 9]] as const) {
      await instance.setSize(id);
      const held = instance.group.getObjectByName('ring')!;
      held.updateMatrixWorld(true);
      // Outer diameter over inner diameter is the model's: the whole band scales with the size.
      expect(size(held).x).toBeCloseTo((inner * (0.01651 + 4 * r)) / 0.01651, 2);
    }
    instance.dispose();
  });
});
