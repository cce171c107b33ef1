/**
 * Where a ring sits on a tracked hand (the paper's method), pure: runs in Node on synthetic and recorded
 * hands. All 3D in the OpenCV camera frame (mm, x right, y down, z forward), from `HandState.joints` (they
 * project exactly onto the image landmarks, so the band sits on the finger seen in the video).
 *
 * - Position: on the proximal phalanx of the chosen finger, `position` of the way from the MCP landmark to
 *   the PIP (thumb: MCP to IP), 0.5 by default (RingFit.position): the base of the finger, just distal of the webs.
 * - Axis (the ring's local +y): along the proximal phalanx, MCP to PIP.
 * - Roll: the wrist, index MCP and little-finger MCP (landmarks 0, 5, 17) span the palm plane; its normal,
 *   signed by the hand's handedness, points out of the back of the hand (dorsal). The ring's top (local +z,
 *   where a stone sits) is that dorsal normal made perpendicular to the finger: so the finger's angle to
 *   the palm plane (arccos of the normalised dot product of the phalanx and the normal, `fingerToPalmDeg`)
 *   tilts the band with the finger, and the stone is on the back of the finger whether the palm or the back
 *   faces the camera, for left and right hands. Mirroring the view does not matter: the scene is the
 *   unmirrored camera frame and `handedness` is the subject's own hand.
 * - Curl: the bend at the PIP (thumb: IP) between the proximal phalanx and the next one. A finger curled into
 *   a fist with the palm to the camera hides its own base behind its middle and end (`hiddenByCurl`).
 */
import { HAND, dorsalNormal, pickHand, type Pose, type Vec3 } from '../../plugin.js';
import type { RingFinger } from './spec.js';

/** The landmarks bounding each finger's proximal phalanx: [MCP, PIP] (thumb: [MCP, IP]). */
export const PROXIMAL_PHALANX: Readonly<Record<RingFinger, readonly [number, number]>> = {
  thumb: [HAND.thumbMcp, HAND.thumbIp],
  index: [HAND.indexMcp, HAND.indexPip],
  middle: [HAND.middleMcp, HAND.middlePip],
  ring: [HAND.ringMcp, HAND.ringPip],
  little: [HAND.pinkyMcp, HAND.pinkyPip],
};

/** The joint after each finger's PIP (thumb: after its IP): with PROXIMAL_PHALANX, the bend at the PIP. */
export const AFTER_PIP: Readonly<Record<RingFinger, number>> = {
  thumb: HAND.thumbTip,
  index: HAND.indexDip,
  middle: HAND.middleDip,
  ring: HAND.ringDip,
  little: HAND.pinkyDip,
};

/**
 * A finger bent at the PIP by at least this (degrees) is curled. MediaPipe's joints on the sample photos:
 * the ring finger of open hands (palm, backs) 25-33 degrees; of fists and half-closed hands 74-134
 * (docs/items/ring.md).
 */
export const CURLED_FINGER_DEG = 60;

export interface RingPlacement {
  /** Ring frame to camera: origin at the band's centre, +y along the finger (to the tip), +z its top (dorsal). */
  pose: Pose;
  /** The band's centre (camera mm), the MCP and PIP joints it lies between. */
  centre: Vec3;
  mcp: Vec3;
  pip: Vec3;
  /** |PIP - MCP|, mm. */
  phalanxLength: number;
  /** Unit normal of the palm plane out of the back of the hand (camera frame). */
  dorsal: Vec3;
  /** Angle between the phalanx and the dorsal normal, degrees (90: the finger lies in the palm plane). */
  fingerToPalmDeg: number;
  /** Which side of the hand faces the camera. */
  facing: 'palm' | 'back';
  /** |cos| of the angle between the palm normal and the viewing ray to the ring: 1 face-on, 0 edge-on. */
  faceOn: number;
  /** The finger's bend at the PIP (thumb: IP), degrees: 0 straight. */
  curlDeg: number;
}

/**
 * Whether the band cannot be seen: the finger curled (`CURLED_FINGER_DEG`) with the palm to the camera, so its
 * middle and end lie over its base. Seen from the back of a fist the base of the finger shows, so a ring does.
 */
export function hiddenByCurl(p: Pick<RingPlacement, 'curlDeg' | 'facing'>): boolean {
  return p.curlDeg >= CURLED_FINGER_DEG && p.facing === 'palm';
}

const sub = (a: Vec3, b: Vec3): Vec3 => ({ x: a.x - b.x, y: a.y - b.y, z: a.z - b.z });
const add = (a: Vec3, b: Vec3): Vec3 => ({ x: a.x + b.x, y: a.y + b.y, z: a.z + b.z });
const mul = (a: Vec3, s: number): Vec3 => ({ x: a.x * s, y: a.y * s, z: a.z * s });
const dot = (a: Vec3, b: Vec3): number => a.x * b.x + a.y * b.y + a.z * b.z;
const cross = (a: Vec3, b: Vec3): Vec3 => ({ x: a.y * b.z - a.z * b.y, y: a.z * b.x - a.x * b.z, z: a.x * b.y - a.y * b.x });
const norm = (a: Vec3): number => Math.hypot(a.x, a.y, a.z);
const unit = (a: Vec3): Vec3 => mul(a, 1 / (norm(a) || 1));

export { dorsalNormal, pickHand };

export function placeRing(joints: readonly Vec3[], handedness: 'Left' | 'Right', finger: RingFinger, position: number): RingPlacement {
  const [iMcp, iPip] = PROXIMAL_PHALANX[finger];
  const mcp = joints[iMcp]!;
  const pip = joints[iPip]!;
  const along = sub(pip, mcp);
  const phalanxLength = norm(along);
  const y = unit(along);
  const dorsal = dorsalNormal(joints, handedness);
  const centre = add(mcp, mul(along, position));
  // The top: the dorsal normal without its component along the finger. A finger bent near 90 degrees to the
  // palm leaves little of it; the metacarpal's direction (wrist to MCP) is then the finger's back.
  let top = sub(dorsal, mul(y, dot(dorsal, y)));
  if (norm(top) < 0.35) {
    const meta = sub(mcp, joints[HAND.wrist]!);
    const back = sub(meta, mul(y, dot(meta, y)));
    top = add(top, mul(unit(back), 0.35 - norm(top)));
  }
  const z = unit(top);
  const x = cross(y, z);
  const rotation = [x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z];
  const toCamera = unit(mul(centre, -1));
  const c = dot(dorsal, toCamera);
  const next = unit(sub(joints[AFTER_PIP[finger]]!, pip));
  return {
    pose: { rotation, translation: centre },
    centre, mcp, pip, phalanxLength, dorsal,
    fingerToPalmDeg: (Math.acos(Math.max(-1, Math.min(1, dot(y, dorsal)))) * 180) / Math.PI,
    facing: c >= 0 ? 'back' : 'palm',
    faceOn: Math.abs(c),
    curlDeg: (Math.acos(Math.max(-1, Math.min(1, dot(y, next)))) * 180) / Math.PI,
  };
}
