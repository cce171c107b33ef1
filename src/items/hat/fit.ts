/**
 * Where a hat sits on a tracked head, and the head circumference the camera can estimate. Pure: runs in
 * Node on recorded landmarks. Definitions and sources: docs/items/hat.md.
 */
import {
  applyMat3, hatLineLocal, headAnchorLocal, mulMat3, rotationFromRows, rodrigues, transpose3, type FaceState, type HatLine, type Mat3, type Pose, type Vec3,
} from '../../plugin.js';
import type { HatFit } from './spec.js';

/**
 * The head model's hat line (plugin.ts `hatLineLocal()`, canonical-face mm): the plane through the points
 * HAT_LINE_ABOVE_EARS above both ear tops and the forehead anchor just above the brow ridge (tilted
 * front-up about 7 degrees), its centre, in-plane axes, semi-axes and perimeter; and the forehead anchor
 * (`headAnchorLocal('forehead')`), the hat line's front point.
 */
export interface HatLineLocal {
  line: Pick<HatLine, 'centre' | 'normal' | 'axisX' | 'axisZ' | 'perimeter' | 'semiAxes'>;
  front: Vec3;
}

/** Height of the head model's hat line above the ear tops, mm (docs/head-model.md). */
export const HAT_LINE_ABOVE_EARS = 13;

/** The head model's hat line and its front anchor, canonical mm. */
export function headHatLine(): HatLineLocal {
  return { line: hatLineLocal(), front: headAnchorLocal('forehead') };
}

export interface HatPlacement {
  /** Pose of the hat's local frame (origin at the sweatband ellipse's centre on the hat line) in the OpenCV camera frame, mm. */
  pose: Pose;
  /** The hat line's front anchor (forehead) in the camera frame, mm. */
  anchor: Vec3;
}

const add = (a: Vec3, b: Vec3): Vec3 => ({ x: a.x + b.x, y: a.y + b.y, z: a.z + b.z });
const scale = (a: Vec3, s: number): Vec3 => ({ x: a.x * s, y: a.y * s, z: a.z * s });

/**
 * Where the hat sits: its sweatband ellipse centred on the head's hat line (scaled to this head) in the
 * hat-line plane, its axes the plane's (x to the wearer's left, y the plane's normal, z to the front),
 * raised along the normal so that it lies `fit.aboveEars` millimetres above this head's ear tops, and tilted front-up by `fit.tilt` degrees
 * about its left-right axis. All of it follows the head's pose: the tilt and height follow the head.
 */
export function placeHat(face: Pick<FaceState, 'pose' | 'modelScale'>, fit: HatFit, head: HatLineLocal = headHatLine()): HatPlacement {
  const line = head.line;
  const s = face.modelScale;
  const r = face.pose.rotation;
  // The hat frame in the head's (canonical) frame: rows are the hat's axes.
  // (z = x cross y: the front, within 0.1 degrees of line.axisZ.)
  const axes: Mat3 = transpose3(rotationFromRows(line.axisX, line.normal));
  const tilt = rodrigues({ x: (-fit.tilt * Math.PI) / 180, y: 0, z: 0 });
  const rotation = mulMat3(mulMat3(r, axes), tilt);
  // The head model's plane is HAT_LINE_ABOVE_EARS above the ear tops of the canonical head, that times s on
  // this head: the hat goes fit.aboveEars real millimetres above them.
  const lift = fit.aboveEars - HAT_LINE_ABOVE_EARS * s;
  const centre = add(scale(line.centre, s), scale(line.normal, lift));
  const t = face.pose.translation;
  const translation = add(applyMat3(r, centre), t);
  const front = add(scale(head.front, s), scale(line.normal, lift));
  return { pose: { rotation, translation }, anchor: add(applyMat3(r, front), t) };
}

// ---- head circumference ---------------------------------------------------------------------------------

/**
 * ANSUR II (Gordon et al. 2014, NATICK/TR-15/007) head circumference, mm, as quoted in issue 12: men
 * 574 +/- 16, women 561 +/- 19.
 */
export const ANSUR2_HEAD_CIRCUMFERENCE = { male: { mean: 574, sd: 16 }, female: { mean: 561, sd: 19 } } as const;

/** The adult population (equal mix of men and women): mean 567.5 mm, SD 18.7 mm (within-sex variance plus the sex difference). */
export const POPULATION_HEAD = (() => {
  const m = ANSUR2_HEAD_CIRCUMFERENCE.male, f = ANSUR2_HEAD_CIRCUMFERENCE.female;
  const mean = (m.mean + f.mean) / 2;
  const sd = Math.sqrt((m.sd ** 2 + f.sd ** 2) / 2 + ((m.mean - f.mean) / 2) ** 2);
  return { mean, sd };
})();

/**
 * RMSE of head circumference predicted from frontal face measures (bizygomatic breadth, interpupillary
 * distance), mm (issue 12: about 14 mm; head breadth plus head length would give about 6 mm, but the
 * camera sees neither the back nor the length of the head).
 */
export const FRONTAL_PREDICTION_RMSE = 14;

/** The correlation between face size and head circumference that RMSE implies: sqrt(1 - (14 / 18.7)^2) = 0.66. */
export const FACE_HEAD_CORRELATION = Math.sqrt(1 - (FRONTAL_PREDICTION_RMSE / POPULATION_HEAD.sd) ** 2);

/**
 * Relative spread of adult face breadth (bizygomatic), one sigma: ANSUR II means 142.6 (men) and
 * 133.8 mm (women); a within-sex SD of about 5.5 mm (4 %, typical of face breadths) pooled with the
 * 8.8 mm sex difference gives 7.0 mm, 5.1 % of the 138.2 mm mean. (The within-sex SD is an assumed
 * figure, see docs/items/hat.md.)
 */
export const FACE_SIZE_CV = Math.sqrt(5.5 ** 2 + ((142.6 - 133.8) / 2) ** 2) / 138.2;

/**
 * The face scale (FaceState.modelScale) of an average adult face: MediaPipe's canonical face measured with
 * the average iris (11.7 mm) over the canonical model's (12 mm).
 */
export const AVERAGE_MODEL_SCALE = 11.7 / 12;

/** One-sigma error of a tape-measured head circumference, mm (tape placement at the hat line). */
export const TAPE_SD_MM = 5;

export interface HeadCircumferenceEstimate {
  /** Head circumference at the hat line, mm. */
  circumference: number;
  /** One sigma, mm. */
  sd: number;
  /** Where it comes from: the shopper's tape measure or the camera (face size and the population). */
  source: 'tape' | 'camera';
  /**
   * The fitted, scaled head model's hat-line perimeter, mm (the canonical head's 587.5 mm times the face
   * scale): what the circumference would be if heads grew exactly with faces.
   */
  scaledHead: number;
}

/**
 * The shopper's head circumference. A typed tape measure wins (TAPE_SD_MM). Otherwise the camera's
 * estimate: the face's size relative to an average adult's, x = modelScale / AVERAGE_MODEL_SCALE, seen
 * through the metric scale's own relative error `scaleError` (the iris ruler: about 4 %), and the
 * population's joint normal of face size and head circumference (correlation FACE_HEAD_CORRELATION):
 *
 *   C = mean + rho sd_C cv_face / (cv_face^2 + e^2) (x - 1)
 *   sd^2 = sd_C^2 - (rho sd_C cv_face)^2 / (cv_face^2 + e^2)
 *
 * With a perfect ruler (e = 0) the spread is the 14 mm of frontal prediction; with the iris ruler
 * (e = 0.043) 16 mm: the camera narrows the population's 18.7 mm only a little, and says so.
 */
export function estimateHeadCircumference(face: Pick<FaceState, 'modelScale'>, scaleError: number, line: Pick<HatLine, 'perimeter'> = hatLineLocal(), typed?: number): HeadCircumferenceEstimate {
  const scaledHead = line.perimeter * face.modelScale;
  if (typed !== undefined) return { circumference: typed, sd: TAPE_SD_MM, source: 'tape', scaledHead };
  const x = face.modelScale / AVERAGE_MODEL_SCALE;
  const { mean, sd } = POPULATION_HEAD;
  const cov = FACE_HEAD_CORRELATION * sd * FACE_SIZE_CV;
  const varX = FACE_SIZE_CV ** 2 + Math.max(0, scaleError) ** 2;
  return { circumference: mean + (cov / varX) * (x - 1), sd: Math.sqrt(sd * sd - (cov * cov) / varX), source: 'camera', scaledHead };
}
