/**
 * Ring size systems: each maps a size label to the ring's inner diameter (mm) and back. Pure. Sources and
 * the published points the tests check are in docs/items/ring.md.
 *
 * - `us` (US and Canada): inner diameter = 11.63 + 0.8128 x size mm (0.032 in per size; US 6 = 16.51 mm).
 *   Quarter sizes; 0 to 16.
 * - `eu` (ISO 8653, continental Europe): the size is the inner circumference in mm. 38 to 76, half sizes.
 * - `uk` (UK, Ireland, Australia, New Zealand): letters A to Z with half sizes (`M½`, `M 1/2`, `M.5`), then
 *   Z+1 to Z+6. A is 37.8 mm of inner circumference (12.04 mm diameter, US ½) as in the conversion chart of
 *   Wikipedia's "Ring size" article; each letter is half a US size, pi x 0.4064 = 1.277 mm of circumference.
 * - `jp` (Japan; also China, India): inner diameter = 13 + (size - 1) / 3 mm (size 1 is 13 mm inner
 *   DIAMETER, one third of a millimetre per size: Rowlett, "How Many? A Dictionary of Units", ring size:
 *   d = (n + 38) / 3). Whole sizes, 1 to 30.
 */
export type RingSizeSystem = 'us' | 'eu' | 'uk' | 'jp';

export const RING_SIZE_SYSTEMS: readonly RingSizeSystem[] = ['us', 'eu', 'uk', 'jp'];

export const US_ORIGIN_MM = 11.63;
export const US_STEP_MM = 0.8128;
export const UK_A_CIRCUMFERENCE_MM = 37.8;
export const UK_STEP_CIRCUMFERENCE_MM = Math.PI * (US_STEP_MM / 2);
export const JP_ORIGIN_MM = 13;
export const JP_STEP_MM = 1 / 3;

interface SystemInfo {
  label: string;
  /** The size as a number on the system's own scale (UK: A = 0, B = 1, ... Z = 25, Z+1 = 26). */
  range: readonly [number, number];
  /** The finest step the system uses. */
  step: number;
}

export const SYSTEM_INFO: Readonly<Record<RingSizeSystem, SystemInfo>> = {
  us: { label: 'US', range: [0, 16], step: 0.25 },
  eu: { label: 'EU', range: [38, 76], step: 0.5 },
  uk: { label: 'UK', range: [0, 31], step: 0.5 },
  jp: { label: 'JP', range: [1, 30], step: 1 },
};

const UK_LETTERS = 'ABCDEFGHIJKLMNOPQRSTUVWXYZ';

/**
 * A UK letter size to its index (A = 0, A½ = 0.5, ... Z = 25, Z+1 = 26); NaN when it is not one.
 * Accepts `M`, `M½`, `M1/2`, `M 1/2`, `M.5`, lower case, and `Z+1` to `Z+6`.
 */
export function ukIndex(label: string): number {
  const s = label.trim().toUpperCase().replace(/\s+/g, '');
  const plus = /^Z\+(\d+(?:\.5|½|1\/2)?)$/.exec(s);
  if (plus) {
    const n = parseFloat(plus[1]!.replace('½', '.5').replace('1/2', '.5'));
    return 25 + n;
  }
  const m = /^([A-Z])(½|1\/2|\.5)?$/.exec(s);
  if (!m) return NaN;
  return UK_LETTERS.indexOf(m[1]!) + (m[2] ? 0.5 : 0);
}

/** A UK index back to its label (`M½`, `Z+2`). */
export function ukLabel(index: number): string {
  const half = index % 1 !== 0;
  if (index > 25) return `Z+${Math.floor(index - 25)}${half ? '½' : ''}`;
  return `${UK_LETTERS[Math.floor(index)]}${half ? '½' : ''}`;
}

/** The size's position on its system's numeric scale (UK letters through ukIndex); NaN when unreadable. */
export function sizeIndex(system: RingSizeSystem, size: number | string): number {
  if (system === 'uk') return typeof size === 'string' ? ukIndex(size) : NaN;
  const n = typeof size === 'number' ? size : Number(size.trim().replace('½', '.5'));
  return Number.isFinite(n) ? n : NaN;
}

/** Inner diameter (mm) of a size given as its index on the system's scale. */
export function innerDiameterOfIndex(system: RingSizeSystem, index: number): number {
  switch (system) {
    case 'us': return US_ORIGIN_MM + US_STEP_MM * index;
    case 'eu': return index / Math.PI;
    case 'uk': return (UK_A_CIRCUMFERENCE_MM + UK_STEP_CIRCUMFERENCE_MM * index) / Math.PI;
    case 'jp': return JP_ORIGIN_MM + JP_STEP_MM * (index - 1);
  }
}

/** The index (continuous) on the system's scale of an inner diameter (mm). */
export function indexOfInnerDiameter(system: RingSizeSystem, diameterMm: number): number {
  switch (system) {
    case 'us': return (diameterMm - US_ORIGIN_MM) / US_STEP_MM;
    case 'eu': return diameterMm * Math.PI;
    case 'uk': return (diameterMm * Math.PI - UK_A_CIRCUMFERENCE_MM) / UK_STEP_CIRCUMFERENCE_MM;
    case 'jp': return (diameterMm - JP_ORIGIN_MM) / JP_STEP_MM + 1;
  }
}

/** Inner diameter (mm) of a size label (`6`, `6.5`, `52`, `M½`, `13`); NaN when unreadable. */
export function innerDiameter(system: RingSizeSystem, size: number | string): number {
  const i = sizeIndex(system, size);
  return Number.isFinite(i) ? innerDiameterOfIndex(system, i) : NaN;
}

/** Inner circumference (mm) of a size. */
export function innerCircumference(system: RingSizeSystem, size: number | string): number {
  return Math.PI * innerDiameter(system, size);
}

/** The nearest size label of the system (on its finest step) to an inner diameter: `6.25`, `52.5`, `M½`, `13`. */
export function nearestSizeLabel(system: RingSizeSystem, diameterMm: number): string {
  const info = SYSTEM_INFO[system];
  const raw = indexOfInnerDiameter(system, diameterMm);
  const i = Math.min(info.range[1], Math.max(info.range[0], Math.round(raw / info.step) * info.step));
  return system === 'uk' ? ukLabel(i) : String(i);
}

/** Why a size is not in its system (undefined when it is). */
export function sizeProblem(system: RingSizeSystem, size: number | string): string | undefined {
  const info = SYSTEM_INFO[system];
  const i = sizeIndex(system, size);
  const shown = typeof size === 'string' ? `"${size}"` : String(size);
  if (!Number.isFinite(i)) {
    return system === 'uk'
      ? `${shown} is not a UK/Australia letter size (A to Z with half sizes such as "M½", then "Z+1" to "Z+6")`
      : `${shown} is not a number on the ${info.label} scale`;
  }
  const [lo, hi] = info.range;
  const range = system === 'uk' ? `${ukLabel(lo)} to ${ukLabel(hi)}` : `${lo} to ${hi}`;
  if (i < lo || i > hi) return `${shown} is outside the ${info.label} ring sizes (${range})`;
  if (Math.abs(i / info.step - Math.round(i / info.step)) > 1e-9) {
    return `${shown} is not a ${info.label} size: the finest step is ${system === 'uk' ? 'half a letter' : info.step}`;
  }
  return undefined;
}
