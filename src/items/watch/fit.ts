/**
 * The watch's fit: the wrist's breadth, thickness and circumference from the width the camera sees, with
 * their uncertainty, a population prior when there is no measurement, and the strap and case advice. Pure
 * (Node-tested).
 *
 * The wrist model: at the try-on point the wrist's cross-section is an ellipse of breadth B (across, radial
 * to ulnar side: the ellipse's x axis in the watch frame) and thickness T = k B (back to palm: z), with
 * k = WRIST_THICKNESS_PER_BREADTH. The camera sees the ellipse's silhouette width, which depends on the
 * hand's roll (below); the circumference is the ellipse's perimeter (Ramanujan's second approximation).
 * Figures and sources: docs/items/watch.md, "Fit model".
 */
import type { FitVerdict, HandScaleSource, Vec3 } from '../../plugin.js';
import type { WatchSize } from './spec.js';

/**
 * Wrist thickness over breadth (the "wrist ratio" or "wrist index": antero-posterior depth over
 * medio-lateral width, by calipers at the distal wrist crease). Published means of healthy controls:
 * 0.69 (SD 0.04, J Hand Surg Eur 2008, doi:10.1177/1753193408090142), 0.68 (J Hand
 * Surg Br 29:321, PubMed 15234493; SD given as 0.1), 0.694 and 0.703 (Ann Indian Acad Neurol 2019, 22:159,
 * PubMed 31007426), and 0.672 men / 0.690 women among 665 patients with hand or forearm symptoms. 0.70 is
 * an assumption for the watch's place (1-2 cm up the forearm from the crease, where they do not measure).
 */
export const WRIST_THICKNESS_PER_BREADTH = 0.7;
/**
 * One sigma of the ratio between people, with an allowance for the watch's place and for the section not
 * being an exact ellipse: the studies' SD is 0.04; assumed 0.05.
 */
export const WRIST_RATIO_SIGMA = 0.05;
/**
 * Lug-to-lug length (the case's span across the wrist, 12 to 6 o'clock, lug tip to lug tip) per unit of case
 * diameter: an assumption (typical round cases: 40 mm with 47-48 mm lug to lug). The strap's attachments
 * lie this far apart across the top of the wrist.
 */
export const LUG_TO_LUG_PER_DIAMETER = 1.2;
/**
 * A strap's range is nominal (rounded to the millimetre, and the holes are some 6 mm apart): a wrist this
 * far outside it (beyond its one sigma) is still `good`.
 */
export const STRAP_SLACK_MM = 1;

export type Sex = 'male' | 'female';

interface Population {
  /** Wrist circumference, mean and SD, mm: ANSUR II (Gordon et al. 2014, NATICK/TR-15/007, 2012 survey). */
  circumference: number;
  circumferenceSd: number;
  /**
   * Wrist breadth, mm: round figures of the order of the 1988 US Army survey's "wrist breadth" (bony,
   * styloid to styloid, by caliper) as quoted in the project's issue, not checked against the survey tables
   * here; SD assumed at the circumference's coefficient of variation (about 5 %).
   */
  breadth: number;
  breadthSd: number;
}

export const WRIST_POPULATION: Readonly<Record<Sex, Population>> = {
  male: { circumference: 175.9, circumferenceSd: 9.0, breadth: 57, breadthSd: 57 * (9.0 / 175.9) },
  female: { circumference: 154.8, circumferenceSd: 7.8, breadth: 50, breadthSd: 50 * (7.8 / 154.8) },
};

/** Perimeter of an ellipse with semi-axes a and b: Ramanujan's second approximation (its relative error is under 1e-9 for any wrist's shape). */
export function ellipsePerimeter(a: number, b: number): number {
  if (a + b === 0) return 0;
  const h = ((a - b) / (a + b)) ** 2;
  return Math.PI * (a + b) * (1 + (3 * h) / (10 + Math.sqrt(4 - 3 * h)));
}

export interface WristEstimate {
  /** Across the wrist (radial to ulnar side), mm. */
  breadth: number;
  /** Back to palm, mm. */
  thickness: number;
  /** The ellipse's perimeter, mm. */
  circumference: number;
  /** One sigma of the circumference, mm. */
  uncertainty: number;
  /** One sigma of the breadth, mm. */
  breadthUncertainty: number;
  /** `measured` from the camera, the shopper's `tape` measurement, or the population `prior`. */
  source: 'measured' | 'tape' | 'prior';
}

export interface WidthInput {
  /** The wrist's silhouette width at the try-on point, across the arm, mm. */
  apparentWidth: number;
  /** Its one sigma, mm (the hand scale's error and the mask's edges). */
  sigma: number;
  /**
   * |cos| of the angle, in the wrist's cross-section, between the camera's line of sight and the normal of
   * the back of the hand (`rollCosine`): 1 with the back or the palm to the camera (the width seen is the
   * breadth), 0 side on (the width seen is the thickness).
   */
  rollCos: number;
  /** Thickness over breadth (default WRIST_THICKNESS_PER_BREADTH) and its one sigma (default WRIST_RATIO_SIGMA). */
  ratio?: number;
  ratioSigma?: number;
  /**
   * Circumference per ellipse perimeter (default 1: the ellipse). The wrist's section is boxier than an
   * ellipse (docs/items/watch.md, "Limits"); a calibration against tape-measured wrists would set it.
   */
  perimeterScale?: number;
}

/** Breadth over silhouette width for roll |cos| c and ratio k: the ellipse's width across the line of sight is B sqrt(c^2 + k^2 (1 - c^2)). */
function breadthPerWidth(c: number, k: number): number {
  return 1 / Math.sqrt(c * c + k * k * (1 - c * c));
}

/**
 * The wrist from its silhouette width. An ellipse of semi-axes a (breadth) and b (thickness) seen along a
 * direction at angle t from its thickness axis has the silhouette width 2 sqrt(a^2 cos^2 t + b^2 sin^2 t)
 * (orthographic: the wrist is small against its distance; the perspective silhouette is wider by
 * 1 / sqrt(1 - (r / Z)^2), 0.25 % for a 28 mm radius at 40 cm). So B = W / sqrt(c^2 + k^2 (1 - c^2)),
 * T = k B, and the circumference is the perimeter of that ellipse. One sigma: the width's and the ratio's
 * (numerically differentiated) in quadrature.
 */
export function wristFromWidth(input: WidthInput): WristEstimate {
  const { apparentWidth: w, sigma } = input;
  const k = input.ratio ?? WRIST_THICKNESS_PER_BREADTH;
  const sk = input.ratioSigma ?? WRIST_RATIO_SIGMA;
  const scale = input.perimeterScale ?? 1;
  if (!(w > 0) || !Number.isFinite(w)) throw new RangeError(`wristFromWidth: apparentWidth must be a positive number of mm, got ${w}`);
  if (!(sigma >= 0) || !Number.isFinite(sigma)) throw new RangeError(`wristFromWidth: sigma must be a number of mm >= 0, got ${sigma}`);
  if (!Number.isFinite(input.rollCos)) throw new RangeError(`wristFromWidth: rollCos must be a number from 0 to 1, got ${input.rollCos}`);
  if (!(k > 0 && k <= 1.5) || !(sk >= 0)) throw new RangeError(`wristFromWidth: ratio must be in (0, 1.5] and ratioSigma >= 0, got ${k}, ${sk}`);
  const c = Math.min(1, Math.abs(input.rollCos));
  const breadthOf = (kk: number) => w * breadthPerWidth(c, kk);
  const circumferenceOf = (kk: number) => { const b = breadthOf(kk); return scale * ellipsePerimeter(b / 2, (kk * b) / 2); };
  const breadth = breadthOf(k);
  const circumference = circumferenceOf(k);
  const dk = 1e-4;
  const dCdk = (circumferenceOf(k + dk) - circumferenceOf(k - dk)) / (2 * dk);
  const dBdk = (breadthOf(k + dk) - breadthOf(k - dk)) / (2 * dk);
  // C and B are proportional to w: dC/dw = C / w.
  const uncertainty = Math.hypot((circumference / w) * sigma, dCdk * sk);
  const breadthUncertainty = Math.hypot((breadth / w) * sigma, dBdk * sk);
  return { breadth, thickness: k * breadth, circumference, uncertainty, breadthUncertainty, source: 'measured' };
}

/**
 * The circumference alone from a width seen with the back (or palm) to the camera: `wristFromWidth` with
 * rollCos 1.
 */
export function wristCircumference(widthMm: number, widthSigmaMm: number, rollCos = 1): { circumference: number; uncertainty: number } {
  const w = wristFromWidth({ apparentWidth: widthMm, sigma: widthSigmaMm, rollCos });
  return { circumference: w.circumference, uncertainty: w.uncertainty };
}

/**
 * |cos| of the roll: the angle between the line of sight and the back of the hand's normal, both projected
 * onto the wrist's cross-section (the plane across `arm`). `view`: any vector along the line of sight (the
 * camera to the wrist); `arm`: along the forearm; `dorsal`: the back of the hand's normal. NaN when the
 * line of sight or the normal runs along the arm (no width to read).
 */
export function rollCosine(view: Vec3, arm: Vec3, dorsal: Vec3): number {
  const al = Math.hypot(arm.x, arm.y, arm.z);
  if (!(al > 0)) return NaN;
  const a = { x: arm.x / al, y: arm.y / al, z: arm.z / al };
  const across = (v: Vec3): Vec3 | null => {
    const d = v.x * a.x + v.y * a.y + v.z * a.z;
    const p = { x: v.x - d * a.x, y: v.y - d * a.y, z: v.z - d * a.z };
    const l = Math.hypot(p.x, p.y, p.z);
    const vl = Math.hypot(v.x, v.y, v.z);
    return l > 1e-6 * vl && vl > 0 ? { x: p.x / l, y: p.y / l, z: p.z / l } : null;
  };
  const v = across(view), n = across(dorsal);
  if (!v || !n) return NaN;
  return Math.min(1, Math.abs(v.x * n.x + v.y * n.y + v.z * n.z));
}

/**
 * The fallback when the wrist is not measured: the population's mean wrist (ANSUR II circumference; breadth
 * as in WRIST_POPULATION; thickness = k x breadth), one sigma the population's spread. Sex unknown: an
 * equal mixture of men and women (165.4 +/- 13.5 mm round, 53.5 +/- 4.4 mm across). The circumference is the
 * survey's, not the ellipse's perimeter of the prior breadth (which is 13 % shorter: "Limits").
 */
export function wristPrior(sex?: Sex): WristEstimate {
  const mix = (key: 'circumference' | 'breadth', sd: 'circumferenceSd' | 'breadthSd'): [number, number] => {
    if (sex) return [WRIST_POPULATION[sex][key], WRIST_POPULATION[sex][sd]];
    const m = WRIST_POPULATION.male, f = WRIST_POPULATION.female;
    const mean = (m[key] + f[key]) / 2;
    const variance = (m[sd] ** 2 + f[sd] ** 2) / 2 + ((m[key] - f[key]) / 2) ** 2;
    return [mean, Math.sqrt(variance)];
  };
  const [circumference, uncertainty] = mix('circumference', 'circumferenceSd');
  const [breadth, breadthUncertainty] = mix('breadth', 'breadthSd');
  return { breadth, thickness: WRIST_THICKNESS_PER_BREADTH * breadth, circumference, uncertainty, breadthUncertainty, source: 'prior' };
}

/** One sigma of a tape-measured wrist circumference, mm: an assumption (where on the wrist the tape goes). */
export const WRIST_TAPE_SD_MM = 3;

/**
 * Wrist breadth per circumference in the surveys (57 / 175.9 = 0.324 men, 50 / 154.8 = 0.323 women): the
 * breadth a tape-measured wrist is given when the camera has not measured one.
 */
export const BREADTH_PER_CIRCUMFERENCE = (WRIST_POPULATION.male.breadth / WRIST_POPULATION.male.circumference + WRIST_POPULATION.female.breadth / WRIST_POPULATION.female.circumference) / 2;

/**
 * The shopper's tape measurement (`frame.measurements.wristCircumference`), which wins over the camera's
 * circumference: one sigma WRIST_TAPE_SD_MM. The breadth and thickness are the camera's when `measured` is
 * given, else BREADTH_PER_CIRCUMFERENCE x the circumference and k x that (the breadth's one sigma then
 * assumed 5 %: the spread of breadth among wrists of one circumference is not known here).
 */
export function wristFromTape(circumference: number, measured?: Pick<WristEstimate, 'breadth' | 'thickness' | 'breadthUncertainty'>): WristEstimate {
  if (!(circumference > 0) || !Number.isFinite(circumference)) throw new RangeError(`wristFromTape: the circumference must be a positive number of mm, got ${circumference}`);
  const breadth = measured?.breadth ?? BREADTH_PER_CIRCUMFERENCE * circumference;
  return {
    breadth,
    thickness: measured?.thickness ?? WRIST_THICKNESS_PER_BREADTH * breadth,
    circumference,
    uncertainty: WRIST_TAPE_SD_MM,
    breadthUncertainty: measured?.breadthUncertainty ?? 0.05 * breadth,
    source: 'tape',
  };
}

/** The wrist as `watchAdvice` reads it: an estimate, and for a measurement where its scale came from. */
export type WristForAdvice = Pick<WristEstimate, 'circumference' | 'uncertainty' | 'breadth' | 'source'> & { scaleSource?: HandScaleSource };

export interface WatchFitAdvice {
  /**
   * The selected strap against the wrist: `small` (too short: the wrist is above its range by more than
   * one sigma plus STRAP_SLACK_MM), `large` (too long: below its range by as much), else `good`.
   */
  fit: FitVerdict;
  /** The size to suggest: of the sizes whose range holds the circumference, the one whose centre is nearest; if none holds it, the nearest range (ties: the larger). */
  recommendedSize: string;
  /** Whether the circumference (its point estimate) lies in the selected strap's range. */
  fits: boolean;
  /** Circumference minus the strap's min, mm: how far the strap's tightest setting is below the wrist (negative: the wrist is smaller than the strap's smallest). */
  toTightest: number;
  /** The strap's max minus the circumference, mm: room left at its loosest setting (negative: the strap does not close). */
  toLoosest: number;
  /** The size's case diameter over the wrist's breadth. */
  caseToBreadth: number;
  /** The case's lug-to-lug length, mm: LUG_TO_LUG_PER_DIAMETER x the diameter (square cases too). */
  lugToLug: number;
  /** Lug to lug minus the wrist's breadth, mm: positive when the lugs overhang the wrist's sides (half of it each side). */
  lugOverhang: number;
  advice: string;
}

const mm0 = (v: number) => v.toFixed(0);

/** The nearest size to a circumference: in range with the nearest centre, else the range nearest outside (ties: the larger). */
function nearestSize(c: number, sizes: readonly WatchSize[]): WatchSize {
  const score = (s: WatchSize): [number, number] => {
    const inside = c >= s.strap.min && c <= s.strap.max;
    const outside = c < s.strap.min ? s.strap.min - c : c > s.strap.max ? c - s.strap.max : 0;
    return [inside ? 0 : 1, inside ? Math.abs((s.strap.min + s.strap.max) / 2 - c) : outside];
  };
  const centre = (s: WatchSize) => (s.strap.min + s.strap.max) / 2;
  let best = sizes[0]!;
  let bs = score(best);
  for (const s of sizes.slice(1)) {
    const sc = score(s);
    const better = sc[0] < bs[0] || (sc[0] === bs[0] && (sc[1] < bs[1] - 1e-9 || (Math.abs(sc[1] - bs[1]) <= 1e-9 && centre(s) > centre(best))));
    if (better) {
      best = s;
      bs = sc;
    }
  }
  return best;
}

/**
 * The strap and case verdict for the selected size. The strap: whether the wrist's circumference lies in
 * its range, how far from each end, and `small` / `large` only when it is out of range by more than one sigma
 * plus STRAP_SLACK_MM. The case: its diameter against the wrist's breadth, and its lug-to-lug length
 * (LUG_TO_LUG_PER_DIAMETER x diameter) against the breadth. The case is the size's (`size.caseDiameter`,
 * which the validator sets to `case.diameter` unless the size overrides it).
 */
export function watchAdvice(wrist: WristForAdvice, size: WatchSize, sizes: readonly WatchSize[]): WatchFitAdvice {
  const c = wrist.circumference;
  const sigma = wrist.uncertainty;
  const { min, max } = size.strap;
  const toTightest = c - min;
  const toLoosest = max - c;
  const tolerance = sigma + STRAP_SLACK_MM;
  const fit: FitVerdict = toLoosest < -tolerance ? 'small' : toTightest < -tolerance ? 'large' : 'good';
  const best = nearestSize(c, sizes);
  const diameter = size.caseDiameter;
  const lugToLug = LUG_TO_LUG_PER_DIAMETER * diameter;
  const lugOverhang = lugToLug - wrist.breadth;
  const caseToBreadth = diameter / wrist.breadth;

  const how = wrist.source === 'prior' ? null
    : wrist.source === 'tape' ? 'your tape measurement'
      : wrist.scaleSource === 'card' ? 'measured with the card'
        : wrist.scaleSource === 'profile' ? 'from your saved hand size'
          : 'estimated from an average hand size; hold a card beside your fingers to measure it';
  const who = wrist.source === 'prior' ? 'No wrist measurement yet: an average adult wrist is' : 'Your wrist is';
  const round = `${who} about ${mm0(c)} ± ${mm0(sigma)} mm round${how ? ` (${how})` : ''}.`;
  const strapName = `The ${size.label} strap (${mm0(min)}-${mm0(max)} mm wrists)`;
  let verdict: string;
  if (fit === 'good') {
    // Within the tolerance but beyond the strap's range: say by how much, not "near" (it is past the end).
    const past = (by: number, end: 'tightest' | 'loosest', how: 'looser' | 'tighter') =>
      Math.round(by) >= 1 ? `at its ${end} setting, about ${mm0(by)} mm ${how} than the wrist (within the measurement's ± ${mm0(sigma)} mm)` : `at its ${end} setting`;
    const where = toTightest < 0 ? past(-toTightest, 'tightest', 'looser')
      : toLoosest < 0 ? past(-toLoosest, 'loosest', 'tighter')
        : toTightest < sigma && toTightest <= toLoosest ? 'near its tightest setting'
          : toLoosest < sigma ? 'near its loosest setting'
            : `${mm0(toTightest)} mm above its tightest setting and ${mm0(toLoosest)} mm below its loosest`;
    verdict = `${strapName} should fit, ${where}${best.id !== size.id && (toTightest < sigma || toLoosest < sigma) ? `; ${best.label} fits with more room` : ''}.`;
  } else if (fit === 'small') {
    verdict = best.id !== size.id ? `${strapName} looks too short for your wrist; try ${best.label}.` : `${strapName} looks too short for your wrist, and it is the longest offered.`;
  } else {
    verdict = best.id !== size.id ? `${strapName} looks too long: loose even at its tightest; try ${best.label}.` : `${strapName} looks too long: loose even at its tightest, and it is the shortest offered.`;
  }
  const whose = wrist.source === 'prior' ? "an average wrist's" : 'your wrist\'s';
  const overhang = lugOverhang > 0
    ? `its lugs (about ${mm0(lugToLug)} mm tip to tip) overhang the wrist by about ${(lugOverhang / 2).toFixed(0)} mm each side`
    : `its lugs (about ${mm0(lugToLug)} mm tip to tip) sit within the wrist's width`;
  const caseLine = `The ${mm0(diameter)} mm case is ${caseToBreadth.toFixed(2)} × ${whose} ${mm0(wrist.breadth)} mm breadth; ${overhang}.`;
  return {
    fit, recommendedSize: best.id, fits: toTightest >= 0 && toLoosest >= 0, toTightest, toLoosest,
    caseToBreadth, lugToLug, lugOverhang, advice: `${round} ${verdict} ${caseLine}`,
  };
}
