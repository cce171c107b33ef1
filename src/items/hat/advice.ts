/**
 * The hat's size advice: which size fits a head of circumference C +/- sd, how tight or loose, and how
 * sure. Pure. Definitions: docs/items/hat.md, "Fit report".
 */
import type { FitVerdict } from '../../plugin.js';
import type { HeadCircumferenceEstimate } from './fit.js';
import type { HatSize } from './spec.js';

export interface HatAdvice {
  /** 'small' (the hat is surely too small for the head), 'large', or 'good' (fits, or cannot tell). */
  fit: FitVerdict;
  advice: string;
  /** The selected size unless it surely does not fit; then the size most likely to fit. */
  recommendedSize: string;
  /** The size most likely to fit (highest probability), whatever the verdict. */
  likeliestSize: string;
  /** Selected size's circumference minus the head's, mm: + loose, - tight. */
  ease: number;
  /** Probability (0-1) that the head lies in the selected size's range. */
  fitProbability: number;
  /** The same for the likeliest size. */
  likeliestProbability: number;
}

/** Standard normal CDF (Abramowitz-Stegun 7.1.26 erf, error < 1.5e-7). */
export function normalCdf(z: number): number {
  const x = Math.abs(z) / Math.SQRT2;
  const t = 1 / (1 + 0.3275911 * x);
  const erf = 1 - t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429)))) * Math.exp(-x * x);
  return z >= 0 ? (1 + erf) / 2 : (1 - erf) / 2;
}

/** Probability that a head N(c, sd) lies in a size's range. */
export function fitProbability(size: HatSize, c: number, sd: number): number {
  const s = Math.max(1e-6, sd);
  return Math.max(0, normalCdf((size.fits.max - c) / s) - normalCdf((size.fits.min - c) / s));
}

const cm = (mm: number) => `${(mm / 10).toFixed(1)} cm`;
const pct = (p: number) => `${Math.round(p * 100)} %`;

/**
 * The verdict: 'small' only when the head exceeds the size's range by more than one sigma, 'large' only
 * when it falls short of it by more than one sigma; a difference the measurement cannot resolve gives
 * 'good' (with the probability and the likeliest size in the sentence).
 */
export function hatAdvice(head: HeadCircumferenceEstimate, size: HatSize, sizes: readonly HatSize[]): HatAdvice {
  const c = head.circumference;
  const sd = head.sd;
  const fit: FitVerdict = c - size.fits.max > sd ? 'small' : size.fits.min - c > sd ? 'large' : 'good';
  const all = sizes.some((s) => s.id === size.id) ? sizes : [...sizes, size];
  let likeliest = size;
  let best = fitProbability(size, c, sd);
  for (const s of all) {
    const p = fitProbability(s, c, sd);
    if (p > best + 1e-9 || (Math.abs(p - best) <= 1e-9 && Math.abs(s.circumference - c) < Math.abs(likeliest.circumference - c))) {
      likeliest = s;
      best = p;
    }
  }
  const p = fitProbability(size, c, sd);
  const ease = size.circumference - c;
  const n = Math.round(Math.abs(ease));
  const feel = n < 1 ? 'a close fit' : `about ${n} mm ${ease > 0 ? 'loose' : 'tight'}`;
  const headText = head.source === 'tape'
    ? `Your head: ${cm(c)} (tape measure).`
    : `Your head measures about ${cm(c)} ± ${cm(sd)} from the camera (it sees the face, not the back of the head).`;
  let advice: string;
  if (fit === 'good') {
    advice = `${headText} ${size.label} (${cm(size.circumference)}) would be ${feel}; ${pct(p)} sure it is your size.`;
    if (likeliest.id !== size.id) advice += ` Most likely your size: ${likeliest.label} (${pct(best)}).`;
  } else {
    advice = `${headText} ${size.label} (${cm(size.circumference)}) is ${feel}: ${fit === 'small' ? 'too small' : 'too large'}; try ${likeliest.label} (${pct(best)} sure).`;
  }
  if (head.source === 'camera') advice += ' Measure round your head just above the ears with a tape to be sure.';
  return { fit, advice, recommendedSize: fit === 'good' ? size.id : likeliest.id, likeliestSize: likeliest.id, ease, fitProbability: p, likeliestProbability: best };
}
