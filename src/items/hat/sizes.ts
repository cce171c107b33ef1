/**
 * Hat size systems and their head circumferences. Pure: no three, no DOM.
 *
 * - US fitted sizes are the head's circumference in inches divided by pi, in eighths: US 7 1/8 is a head of
 *   7.125 x pi = 22.38 in = 568.6 mm (hat tables print 22 3/8 in, 56.8 cm). One eighth is pi / 8 in = 10.0 mm
 *   of circumference, so a fitted size fits heads within half a step (+/- 5 mm) of its own.
 * - UK fitted sizes run one eighth smaller for the same head: UK 7 is US 7 1/8.
 * - Letter sizes cover two whole centimetres of head each (S 54-55, M 56-57, L 58-59, XL 60-61 cm, heads
 *   measured to the nearest centimetre): S fits heads from 535 to 555 mm and is made at 545 mm.
 * - `cm`: the head circumference in centimetres (57 is a 570 mm head), fits +/- 5 mm.
 * - A size may also give `circumference` in millimetres directly (the SDK's own unit), fits +/- 5 mm.
 */

export type SizeSystem = 'us' | 'uk' | 'letter' | 'cm';
export const SIZE_SYSTEMS: readonly SizeSystem[] = ['us', 'uk', 'letter', 'cm'];

/** Plausible head circumferences (mm): 45-70 cm. Anything outside is a typo (inches for cm, mm for cm). */
export const HEAD_CIRCUMFERENCE_RANGE = { min: 450, max: 700 } as const;

export const MM_PER_INCH = 25.4;
/** Circumference of one eighth of a fitted size, mm (pi / 8 inches: 9.97 mm). */
export const FITTED_STEP_MM = (Math.PI / 8) * MM_PER_INCH;

/** Letter sizes: the whole-centimetre head sizes each covers (issue 12's table). */
export const LETTER_SIZES: Readonly<Record<string, { fromCm: number; toCm: number }>> = {
  S: { fromCm: 54, toCm: 55 },
  M: { fromCm: 56, toCm: 57 },
  L: { fromCm: 58, toCm: 59 },
  XL: { fromCm: 60, toCm: 61 },
};

/** A size resolved to millimetres: the hat's sweatband circumference and the heads it fits. */
export interface ResolvedSize {
  /** The circumference the hat is made at (its sweatband's inner circumference), mm. */
  circumference: number;
  /** Heads it fits, mm (inclusive). */
  min: number;
  max: number;
}

/**
 * Parses a fitted size written as a number (7.125), a mixed fraction ("7 1/8", "7-1/8", "7 ⅛") or a
 * plain fraction-less number string ("7"). Returns null when the text is not a number of eighths.
 */
export function parseFitted(value: unknown): number | null {
  let n: number;
  if (typeof value === 'number') n = value;
  else if (typeof value === 'string') {
    const vulgar: Record<string, string> = { '⅛': '1/8', '¼': '1/4', '⅜': '3/8', '½': '1/2', '⅝': '5/8', '¾': '3/4', '⅞': '7/8' };
    const s = value.trim().replace(/[⅛¼⅜½⅝¾⅞]/g, (c) => ` ${vulgar[c]}`).replace(/\s+/g, ' ').trim();
    const m = /^(\d+)(?:[ -](\d)\/(\d))?$/.exec(s) ?? /^(\d+(?:\.\d+)?)$/.exec(s);
    if (!m) return null;
    n = Number(m[1]) + (m[2] ? Number(m[2]) / Number(m[3]) : 0);
  } else return null;
  if (!Number.isFinite(n)) return null;
  // Fitted sizes come in eighths.
  return Math.abs(n * 8 - Math.round(n * 8)) < 1e-6 ? n : null;
}

/** "7 1/8" for 7.125: how hat makers print a fitted size. */
export function formatFitted(n: number): string {
  const whole = Math.floor(n + 1e-9);
  let eighths = Math.round((n - whole) * 8);
  if (eighths === 0) return String(whole);
  let den = 8;
  while (eighths % 2 === 0) { eighths /= 2; den /= 2; }
  return `${whole} ${eighths}/${den}`;
}

/** Head circumference (mm) of a US fitted size: pi x size inches. */
export function usToMm(us: number): number {
  return Math.PI * us * MM_PER_INCH;
}

/** Head circumference (mm) of a UK fitted size: the US size one eighth larger. */
export function ukToMm(uk: number): number {
  return usToMm(uk + 1 / 8);
}

/** The US fitted size (in eighths) nearest to a head circumference, mm. */
export function mmToUs(mm: number): number {
  return Math.round((mm / (Math.PI * MM_PER_INCH)) * 8) / 8;
}

/** The UK fitted size nearest to a head circumference, mm. */
export function mmToUk(mm: number): number {
  return mmToUs(mm) - 1 / 8;
}

/** The letter size whose range holds a head circumference (mm), or null outside S-XL. */
export function mmToLetter(mm: number): string | null {
  for (const [letter, r] of Object.entries(LETTER_SIZES)) {
    if (mm >= r.fromCm * 10 - 5 && mm < r.toCm * 10 + 5) return letter;
  }
  return null;
}

/**
 * A size in a system resolved to millimetres, or a string saying what is wrong with the value (the
 * caller turns it into an invalid-spec at the right JSON path).
 */
export function resolveSize(system: SizeSystem, value: unknown): ResolvedSize | string {
  const half = FITTED_STEP_MM / 2;
  switch (system) {
    case 'us':
    case 'uk': {
      const n = parseFitted(value);
      if (n === null) return `expected a fitted size in eighths such as "7 1/8" or 7.125, got ${JSON.stringify(value)}`;
      const c = system === 'us' ? usToMm(n) : ukToMm(n);
      return { circumference: c, min: c - half, max: c + half };
    }
    case 'letter': {
      const key = typeof value === 'string' ? value.trim().toUpperCase() : '';
      const r = LETTER_SIZES[key];
      if (!r) return `expected one of ${Object.keys(LETTER_SIZES).map((k) => `"${k}"`).join(', ')}, got ${JSON.stringify(value)}`;
      const min = r.fromCm * 10 - 5;
      const max = r.toCm * 10 + 5;
      return { circumference: (min + max) / 2, min, max };
    }
    case 'cm': {
      if (typeof value !== 'number' || !Number.isFinite(value)) return `expected a head circumference in centimetres, got ${JSON.stringify(value)}`;
      const c = value * 10;
      return { circumference: c, min: c - 5, max: c + 5 };
    }
  }
}
