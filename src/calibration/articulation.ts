/**
 * Kinematic model of how an open hand flexes from frame to frame while it is waved, for the bundle
 * adjustment's noise model.
 *
 * A finger bends at its joints: a few degrees of flex at the MCP, PIP and DIP joints and of splay at the
 * MCP move its PIP, DIP and tip together, each along a rotation about its joint. Treating every landmark as
 * independently displaced (the simpler model) misreads such a coherent bend as evidence about the camera and
 * biases the focal length; the solver instead gives each finger's distal points a joint covariance: the
 * columns of `basis` are the displacements (mm, hand frame) of one joint rotating by its standard deviation.
 * The palm points (wrist, thumb CMC, MCPs) are singletons with no joint term.
 */
import { crossArray, normalizeArray } from '../math/linalg.js';
import type { V3 } from '../math/types.js';
import { FINGER_CHAINS } from './hand-geometry.js';

export interface ArticulationGroup {
  /** Landmark indices in the group (1 or 3). */
  points: readonly number[];
  /** Joint displacement basis, row-major (3 * points.length) x m, mm in the hand frame; m may be 0. */
  basis: Float64Array;
  m: number;
}

/** Per-frame joint variability of a held open hand, degrees (std). */
export const JOINT_STD_DEG = {
  mcpFlex: 3,
  mcpSplay: 2,
  pipFlex: 3,
  dipFlex: 4,
  thumbCmc: 3,
  thumbMcp: 3,
  thumbIp: 4,
} as const;

const DEG = Math.PI / 180;

function point(shape: ArrayLike<number>, i: number): V3 {
  return [shape[i * 3]!, shape[i * 3 + 1]!, shape[i * 3 + 2]!];
}

/** Unit flex axis of the bone a -> b: perpendicular to the bone and to the palm normal. */
function flexAxis(shape: ArrayLike<number>, a: number, b: number, normal: V3): V3 {
  const pa = point(shape, a);
  const pb = point(shape, b);
  const axis = crossArray([pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]], normal);
  return Math.hypot(axis[0], axis[1], axis[2]) > 1e-9 ? normalizeArray(axis) : [1, 0, 0];
}

/**
 * The articulation groups for a hand shape (63 numbers, mm, hand frame with z along the palm normal, as the
 * solver's canonical shape). `scale` multiplies every joint std.
 */
export function articulationGroups(shape: ArrayLike<number>, scale = 1): ArticulationGroup[] {
  const normal: V3 = [0, 0, 1];
  const groups: ArticulationGroup[] = [];
  const single = (i: number) => groups.push({ points: [i], basis: new Float64Array(0), m: 0 });
  // A chain of three distal points moved by rotations (joint index, axis, std in radians).
  const chain = (points: readonly number[], joints: { at: number; axis: V3; std: number }[]) => {
    const m = joints.length;
    const basis = new Float64Array(3 * points.length * m);
    joints.forEach((j, c) => {
      const pj = point(shape, j.at);
      points.forEach((p, r) => {
        // Only points distal to the joint move: in these chains, a point is distal when its index is larger.
        if (p <= j.at) return;
        const d = point(shape, p);
        const v = crossArray(j.axis, [d[0] - pj[0], d[1] - pj[1], d[2] - pj[2]]);
        for (let k = 0; k < 3; k++) basis[(3 * r + k) * m + c] = v[k]! * j.std * scale;
      });
    });
    groups.push({ points, basis, m });
  };
  single(0);
  single(1);
  chain(
    [2, 3, 4],
    [
      { at: 1, axis: normal, std: JOINT_STD_DEG.thumbCmc * DEG },
      { at: 1, axis: flexAxis(shape, 1, 2, normal), std: JOINT_STD_DEG.thumbCmc * DEG },
      { at: 2, axis: flexAxis(shape, 2, 3, normal), std: JOINT_STD_DEG.thumbMcp * DEG },
      { at: 3, axis: flexAxis(shape, 3, 4, normal), std: JOINT_STD_DEG.thumbIp * DEG },
    ],
  );
  for (const [mcp, pip, dip, tip] of FINGER_CHAINS) {
    single(mcp);
    chain(
      [pip, dip, tip],
      [
        { at: mcp, axis: flexAxis(shape, mcp, pip, normal), std: JOINT_STD_DEG.mcpFlex * DEG },
        { at: mcp, axis: normal, std: JOINT_STD_DEG.mcpSplay * DEG },
        { at: pip, axis: flexAxis(shape, pip, dip, normal), std: JOINT_STD_DEG.pipFlex * DEG },
        { at: dip, axis: flexAxis(shape, dip, tip, normal), std: JOINT_STD_DEG.dipFlex * DEG },
      ],
    );
  }
  return groups;
}
