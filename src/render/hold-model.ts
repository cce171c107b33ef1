/**
 * A loaded glTF scene made ready for an item: inside a holder (so the plugin can move and scale it without
 * touching the file's own transforms), centred on its bounding box, scaled uniformly from its own units to
 * millimetres. Shared by the ring and the watch; the hat aligns its opening instead.
 */
import { Box3, Group, Vector3, type Object3D } from 'three';

/**
 * `scene` centred on its bounding box inside a holder named `name`, scaled by `scale`: the product's size in
 * mm over the same size as modelled, in the model's own units (a 40 mm case modelled as 0.04 m: 1000). With
 * `anchor: 'back'` the model's lowest z (its back, say a watch case's) sits at the origin instead of its
 * centre. Moves `scene` (shifts its position), so pass a clone to hold one model twice.
 */
export function holdModel(scene: Object3D, name: string, scale: number, anchor: 'centre' | 'back' = 'centre'): Group {
  const holder = new Group();
  holder.name = name;
  holder.add(scene);
  // The box in the holder's frame (the holder is not in the scene yet: its frame is the world's); the model
  // keeps its own transform, shifted by the box's centre.
  scene.updateMatrixWorld(true);
  const box = new Box3().setFromObject(scene);
  const c = box.getCenter(new Vector3());
  scene.position.sub(new Vector3(c.x, c.y, anchor === 'back' ? box.min.z : c.z));
  holder.scale.setScalar(scale);
  return holder;
}
